//! Where a report comes from: the program's version, the git commit of its
//! source tree when that tree is still there, the date and the command line.

use std::path::Path;
use std::process::Command;
use std::time::{SystemTime, UNIX_EPOCH};

/// What produced a report.
#[derive(Debug, Clone, PartialEq)]
pub struct Provenance {
    /// `hydroservo` version.
    pub version: String,
    /// Commit of the source tree the binary was built from, with a note
    /// when that tree has uncommitted changes; `None` when unknown.
    pub commit: Option<String>,
    /// UTC date and time of the run.
    pub date: String,
    /// The command line, shell-quoted.
    pub command: String,
}

impl Provenance {
    /// Collects the provenance of this process.
    pub fn collect() -> Self {
        let secs = SystemTime::now().duration_since(UNIX_EPOCH).map_or(0, |d| d.as_secs());
        Provenance {
            version: env!("CARGO_PKG_VERSION").to_string(),
            commit: git_commit(Path::new(env!("CARGO_MANIFEST_DIR"))),
            date: utc_date(secs),
            command: std::env::args().map(|a| shell_quote(&a)).collect::<Vec<_>>().join(" "),
        }
    }
}

/// The source tree's commit, read at run time: the binary carries no build
/// script, so a tree that has moved on since the build shows its new commit.
fn git_commit(dir: &Path) -> Option<String> {
    if !dir.exists() {
        return None;
    }
    let out = Command::new("git").arg("-C").arg(dir).args(["rev-parse", "HEAD"]).output().ok()?;
    if !out.status.success() {
        return None;
    }
    let hash = String::from_utf8(out.stdout).ok()?.trim().to_string();
    let dirty = Command::new("git")
        .arg("-C")
        .arg(dir)
        .args(["status", "--porcelain", "--untracked-files=no"])
        .output()
        .ok()
        .is_some_and(|o| o.status.success() && !o.stdout.is_empty());
    Some(if dirty { format!("{hash} (with uncommitted changes)") } else { hash })
}

/// `secs` since the Unix epoch as `YYYY-MM-DD HH:MM:SS UTC` (Howard
/// Hinnant's days-to-civil algorithm).
pub fn utc_date(secs: u64) -> String {
    let days = (secs / 86_400) as i64;
    let rem = secs % 86_400;
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!("{y:04}-{m:02}-{d:02} {:02}:{:02}:{:02} UTC", rem / 3600, rem % 3600 / 60, rem % 60)
}

fn shell_quote(a: &str) -> String {
    if !a.is_empty() && a.chars().all(|c| c.is_ascii_alphanumeric() || "-_./=:,+".contains(c)) {
        a.to_string()
    } else {
        format!("'{}'", a.replace('\'', "'\\''"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dates() {
        assert_eq!(utc_date(0), "1970-01-01 00:00:00 UTC");
        assert_eq!(utc_date(951_782_400), "2000-02-29 00:00:00 UTC");
        assert_eq!(utc_date(1_700_000_000), "2023-11-14 22:13:20 UTC");
    }

    #[test]
    fn quoting() {
        assert_eq!(shell_quote("--out"), "--out");
        assert_eq!(shell_quote("my dir"), "'my dir'");
        assert_eq!(shell_quote("it's"), "'it'\\''s'");
    }
}
