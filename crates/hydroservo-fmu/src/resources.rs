//! The FMU's `resources/`: the resolved scenario (`scenario.toml`, every
//! default written out), the part it holds (`part`) and the GUID it was
//! exported with (`guid`). An instance reads them from the resource
//! location the importer gives: a `file:` URI (FMI 2) or a path (FMI 3).

use std::path::{Path, PathBuf};

use hydroservo_study::fmu::{Model, Part};
use hydroservo_study::scenario::from_text;

/// The resolved scenario.
pub const SCENARIO_FILE: &str = "scenario.toml";
/// The part's name, one line.
pub const PART_FILE: &str = "part";
/// The GUID (FMI 2) or instantiation token (FMI 3) of the export.
pub const GUID_FILE: &str = "guid";

/// The directory a `file:` URI names (`file:///a/b`, `file:/a/b`,
/// `file://localhost/a/b`, percent-escapes decoded); a plain path as is.
pub fn uri_to_path(uri: &str) -> Result<PathBuf, String> {
    let rest = match uri.strip_prefix("file:") {
        None => return Ok(PathBuf::from(uri)),
        Some(rest) => rest,
    };
    let path = match rest.strip_prefix("//") {
        Some(authority_path) => {
            let slash = authority_path.find('/').unwrap_or(authority_path.len());
            let host = &authority_path[..slash];
            if !(host.is_empty() || host == "localhost") {
                return Err(format!("fmuResourceLocation = {uri:?}: allowed is a local file: URI"));
            }
            &authority_path[slash..]
        }
        None => rest,
    };
    let bytes = path.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' && i + 2 < bytes.len() {
            let hex = std::str::from_utf8(&bytes[i + 1..i + 3]).ok().and_then(|h| u8::from_str_radix(h, 16).ok());
            if let Some(b) = hex {
                out.push(b);
                i += 3;
                continue;
            }
        }
        out.push(bytes[i]);
        i += 1;
    }
    String::from_utf8(out).map(PathBuf::from).map_err(|_| format!("fmuResourceLocation = {uri:?} is not UTF-8"))
}

/// The model the FMU in `dir` holds, checked against the importer's
/// `guid` (`None`: not checked).
pub fn load(dir: &Path, guid: Option<&str>) -> Result<Model, String> {
    let read = |name: &str| {
        std::fs::read_to_string(dir.join(name)).map_err(|e| format!("cannot read {}: {e}", dir.join(name).display()))
    };
    if let Some(guid) = guid {
        let exported = read(GUID_FILE)?;
        if exported.trim() != guid.trim() {
            return Err(format!("GUID {guid:?} is not this FMU's: it was exported with {:?}", exported.trim()));
        }
    }
    let part = Part::parse(&read(PART_FILE)?)?;
    let origin = dir.join(SCENARIO_FILE).display().to_string();
    let scenario = from_text(&read(SCENARIO_FILE)?, &origin, "fmu", dir).map_err(|e| e.to_string())?;
    Model::new(scenario, part, dir)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_uris_become_paths() {
        assert_eq!(uri_to_path("file:///tmp/a%20b/resources").unwrap(), PathBuf::from("/tmp/a b/resources"));
        assert_eq!(uri_to_path("file:/tmp/r").unwrap(), PathBuf::from("/tmp/r"));
        assert_eq!(uri_to_path("file://localhost/tmp/r/").unwrap(), PathBuf::from("/tmp/r/"));
        assert_eq!(uri_to_path("/tmp/r/").unwrap(), PathBuf::from("/tmp/r/"));
        assert!(uri_to_path("file://server/share").unwrap_err().contains("local"));
    }
}
