//! Long runs and interrupted runs: `trajectory.csv` is streamed as the
//! samples are simulated, so memory does not grow with the duration; an
//! interrupted or failed write leaves no partial file and no half-new
//! output set.

mod common;

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use common::*;

/// A single-axis closed loop at 5 kHz for `duration` seconds.
fn long_run(duration: f64, record_every: usize) -> String {
    format!(
        "name = \"long\"\nduration = {duration:?}\nsample_rate = 5000.0\nrecord_every = {record_every}\n\
         [plant]\nkind = \"actuator\"\n[hss1.control]\nkind = \"flsc\"\n"
    )
}

/// Runs the binary to the end and returns its exit code and peak resident
/// memory [bytes], read by `wait4` for that one child.
#[allow(clippy::zombie_processes)] // reaped by wait4, not by `Child::wait`
fn run_measuring_memory(dir: &Path, args: &[&str]) -> (i32, u64) {
    let child = Command::new(env!("CARGO_BIN_EXE_hydroservo"))
        .current_dir(dir)
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let mut status = 0;
    // SAFETY: plain libc call on our own child, with valid pointers.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    let pid = unsafe { libc::wait4(child.id() as libc::pid_t, &mut status, 0, &mut usage) };
    assert_eq!(pid, child.id() as libc::pid_t);
    assert!(libc::WIFEXITED(status), "the run ended by a signal: {status}");
    // ru_maxrss is in kilobytes on Linux.
    (libc::WEXITSTATUS(status), usage.ru_maxrss as u64 * 1024)
}

#[test]
fn a_300_s_run_at_5_khz_streams_in_constant_memory() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("long.toml"), long_run(300.0, 1)).unwrap();
    let (code, peak) = run_measuring_memory(dir.path(), &["run", "long.toml", "--out", "o"]);
    assert_eq!(code, 0);
    // 1.5 million rows: the trajectory alone would be some 850 MB in memory.
    let csv = dir.path().join("o/trajectory.csv");
    let bytes = std::fs::metadata(&csv).unwrap().len();
    assert!(bytes > 200_000_000, "{bytes} bytes of CSV");
    assert!(peak < 50 << 20, "peak resident memory {} MB", peak >> 20);
    let metrics: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("o/metrics.json")).unwrap()).unwrap();
    assert_eq!(metrics["samples"], 1_500_001);
    assert_eq!(metrics["rows"], 1_500_001);
    // The last row is the end of the run.
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(text.lines().count(), 1_500_002);
    assert!(text.lines().last().unwrap().starts_with("300.0,"), "{}", text.lines().last().unwrap());
}

#[test]
fn record_every_thins_the_rows_but_not_the_metrics() {
    let dir = tempfile::tempdir().unwrap();
    for (name, every) in [("all", 1), ("thin", 7)] {
        std::fs::write(dir.path().join(format!("{name}.toml")), long_run(1.0, every)).unwrap();
        let o = hydroservo_in(dir.path(), &["run", &format!("{name}.toml"), "--out", name, "--quiet"]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let (head_all, all) = read_csv(&dir.path().join("all/trajectory.csv"));
    let (head_thin, thin) = read_csv(&dir.path().join("thin/trajectory.csv"));
    assert_eq!(head_all, head_thin);
    // Samples 0, 7, ..., 4998 and the last, 5000: ceil(5001 / 7) + 1 rows.
    assert_eq!(all.len(), 5001);
    assert_eq!(thin.len(), 715 + 1);
    for (k, row) in thin.iter().enumerate() {
        let sample = if k == 715 { 5000 } else { 7 * k };
        assert_eq!(row, &all[sample], "row {k} is sample {sample}");
    }
    // The metrics saw every sample: the same numbers, bit for bit.
    let metrics = |name: &str| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(dir.path().join(name).join("metrics.json")).unwrap()).unwrap()
    };
    let (m_all, m_thin) = (metrics("all"), metrics("thin"));
    assert_eq!(m_all["windows"], m_thin["windows"]);
    assert_eq!((m_thin["samples"].as_u64(), m_thin["rows"].as_u64()), (Some(5001), Some(716)));
    assert_eq!(m_thin["record_every"], 7);
    // Out of range: named, with the allowed range.
    std::fs::write(dir.path().join("zero.toml"), long_run(1.0, 0)).unwrap();
    let o = hydroservo_in(dir.path(), &["run", "zero.toml", "--out", "z"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("record_every = 0: must be a whole number of samples in [1, 5000]"), "{}", stderr(&o));
}

/// Names in `dir` that are partial files.
fn partial_files(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| n.contains(".partial-") || n.contains(".old-"))
        .collect()
}

fn interrupt_with(signal: &str, expected_code: i32) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("long.toml"), long_run(300.0, 1)).unwrap();
    let out = dir.path().join("o");
    let mut child = Command::new(env!("CARGO_BIN_EXE_hydroservo"))
        .current_dir(dir.path())
        .args(["run", "long.toml", "--out", "o"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // Wait until the trajectory is being written.
    let partial = out.join(format!(".trajectory.csv.partial-{}", child.id()));
    let start = Instant::now();
    while std::fs::metadata(&partial).map_or(0, |m| m.len()) < 1_000_000 {
        assert!(start.elapsed() < Duration::from_secs(60), "no partial file appeared");
        std::thread::sleep(Duration::from_millis(20));
    }
    let killed = Command::new("kill").args([signal, &child.id().to_string()]).status().unwrap();
    assert!(killed.success());
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(expected_code), "{signal}: {status:?}");
    assert_eq!(partial_files(&out), Vec::<String>::new(), "{signal} left partial files");
    assert!(!out.join("trajectory.csv").exists() && !out.join("metrics.json").exists());
}

#[test]
fn sigint_removes_the_partial_files_and_exits_130() {
    interrupt_with("-INT", 130);
}

#[test]
fn sigterm_removes_the_partial_files_and_exits_143() {
    interrupt_with("-TERM", 143);
}

#[test]
fn a_later_run_removes_stale_partials_of_dead_processes_only() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    std::fs::create_dir_all(out.join("sub")).unwrap();
    // PIDs above Linux's largest (2^22) belong to no process.
    let dead = [".trajectory.csv.partial-4194305", ".metrics.json.old-4194306"];
    for name in dead {
        std::fs::write(out.join(name), b"left by a killed run").unwrap();
    }
    std::fs::write(out.join("sub").join(".trajectory.csv.partial-4194307"), b"x").unwrap();
    // A live process's partial (this test's) stays, and so does a user's file.
    let alive = format!(".trajectory.csv.partial-{}", std::process::id());
    std::fs::write(out.join(&alive), b"being written").unwrap();
    std::fs::write(out.join(".notes.partial-of-mine"), b"keep").unwrap();
    let o = hydroservo(&["run", "--preset", "open-loop-sine", "--out", out.to_str().unwrap(), "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let mut left = partial_files(&out);
    left.sort();
    assert_eq!(left, vec![".notes.partial-of-mine".to_string(), alive]);
    assert!(!out.join("sub").join(".trajectory.csv.partial-4194307").exists());
}

#[test]
fn a_failed_write_leaves_the_old_outputs_and_names_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let args = ["run", "--preset", "open-loop-sine", "--out", out.to_str().unwrap(), "--quiet"];
    // Into an empty directory whose metrics.json is a directory: nothing new stays.
    std::fs::create_dir_all(out.join("metrics.json")).unwrap();
    let o = hydroservo(&args);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("metrics.json") && stderr(&o).contains("directory"), "{}", stderr(&o));
    let mut names: Vec<String> =
        std::fs::read_dir(&out).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
    names.sort();
    assert_eq!(names, vec!["metrics.json".to_string()], "only the directory that was in the way");
    // Over an earlier complete set, with scenario.toml in the way: the old set stays as it was.
    std::fs::remove_dir(out.join("metrics.json")).unwrap();
    assert!(hydroservo(&args).status.success());
    let before: Vec<Vec<u8>> =
        ["trajectory.csv", "metrics.json"].iter().map(|f| std::fs::read(out.join(f)).unwrap()).collect();
    std::fs::remove_file(out.join("scenario.toml")).unwrap();
    std::fs::create_dir(out.join("scenario.toml")).unwrap();
    let o = hydroservo(&["run", "--preset", "linear-sim", "--out", out.to_str().unwrap(), "--quiet"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("scenario.toml"), "{}", stderr(&o));
    let after: Vec<Vec<u8>> =
        ["trajectory.csv", "metrics.json"].iter().map(|f| std::fs::read(out.join(f)).unwrap()).collect();
    assert!(before == after, "the old outputs changed");
    assert_eq!(partial_files(&out), Vec::<String>::new());
}
