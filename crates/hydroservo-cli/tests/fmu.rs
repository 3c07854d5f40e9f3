//! `hydroservo fmu`: bad input is refused naming the key, the value and the
//! allowed values, with exit code 2 and no file left; a missing FMU
//! library is named with the command that builds it. (The FMUs themselves
//! are checked by FMPy and libcosim: crates/hydroservo-py/tests/test_fmu.py.)

mod common;
use common::stderr;

use std::process::Command;

fn fmu(dir: &std::path::Path, args: &[&str], library: &str) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_hydroservo"))
        .current_dir(dir)
        .arg("fmu")
        .args(args)
        .env("HYDROSERVO_FMU_LIBRARY", library)
        .output()
        .unwrap()
}

#[test]
fn bad_input_names_the_key_the_value_and_the_allowed_values() {
    let dir = tempfile::tempdir().unwrap();
    let lib = dir.path().join("libhydroservo_fmu.so");
    std::fs::write(&lib, b"not a library, never loaded by the export").unwrap();
    let lib = lib.to_str().unwrap();
    let cases: [(&[&str], &[&str]); 4] = [
        (&["--preset", "fig3-flsc-sim", "--out", "a.fmu", "--fmi", "4"], &["--fmi", "\"4\"", "allowed are 2 and 3"]),
        (
            &["--preset", "fig3-flsc-sim", "--out", "a.fmu", "--part", "valve"],
            &["--part", "\"valve\"", "closed-loop, plant, controller"],
        ),
        (
            &["--preset", "open-loop-sine", "--out", "a.fmu", "--part", "controller"],
            &["open-loop", "[hss1.control]", "allowed"],
        ),
        (&["--preset", "fig3-flsc-sim", "--out", "a.zip"], &["--out", "a.zip", ".fmu"]),
    ];
    for (args, needles) in cases {
        let o = fmu(dir.path(), args, lib);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
        for n in needles {
            assert!(e.contains(n), "{args:?}: {n:?} not in {e}");
        }
        assert!(!dir.path().join("a.fmu").exists() && !dir.path().join("a.zip").exists(), "{args:?}");
    }
}

#[test]
fn a_missing_library_is_named_with_the_command_that_builds_it() {
    let dir = tempfile::tempdir().unwrap();
    let o = fmu(dir.path(), &["--preset", "fig3-flsc-sim", "--out", "a.fmu"], "/nonexistent/libhydroservo_fmu.so");
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("HYDROSERVO_FMU_LIBRARY") && e.contains("/nonexistent/libhydroservo_fmu.so"), "{e}");
}

#[test]
fn the_archive_holds_the_description_the_binary_and_the_scenario() {
    let dir = tempfile::tempdir().unwrap();
    let lib = dir.path().join("libhydroservo_fmu.so");
    std::fs::write(&lib, b"the library's bytes").unwrap();
    let o = fmu(
        dir.path(),
        &["--preset", "fig3-flsc-sim", "--out", "f.fmu", "--part", "plant", "--quiet"],
        lib.to_str().unwrap(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let bytes = std::fs::read(dir.path().join("f.fmu")).unwrap();
    assert_eq!(&bytes[..4], b"PK\x03\x04", "a zip archive");
    let names = String::from_utf8_lossy(&bytes).to_string();
    for name in
        ["modelDescription.xml", "binaries/linux64/fig3_flsc_sim_plant.so", "resources/scenario.toml", "resources/part"]
    {
        assert!(names.contains(name), "{name} not in the archive");
    }
    let leftovers: Vec<_> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(leftovers.len(), 2, "only the library and the FMU: {leftovers:?}");
}
