//! `hydroservo codegen`: the generated C, compiled with the system's `cc`
//! against hydroservo-control's static library, replays each run's log with
//! every command bit-identical; a log changed by one bit in one command, or
//! one that lacks a sample, is refused. The C ABI's error codes, rollback
//! and reset are checked from C (tests/c/abi.c), against the static and the
//! dynamic library; the rig loop and the step cost of examples/c run.

mod common;
use common::*;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").canonicalize().unwrap()
}

/// hydroservo-control built as the C libraries, the way the header says,
/// into a target directory of its own (so that it never waits on the
/// build of this test).
fn control_lib_dir() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let target = workspace().join("target/control-c");
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        let o = Command::new(cargo)
            .current_dir(workspace())
            .args(["rustc", "-p", "hydroservo-control", "--release", "--features", "capi"])
            .args(["--crate-type", "staticlib", "--crate-type", "cdylib", "--target-dir"])
            .arg(&target)
            .args(["--", "-C", "panic=abort"])
            .output()
            .expect("cargo runs");
        assert!(o.status.success(), "building the C library: {}", stderr(&o));
        target.join("release")
    })
}

fn static_lib() -> PathBuf {
    control_lib_dir().join("libhydroservo_control.a")
}

fn run_cmd(cmd: &mut Command) -> std::process::Output {
    cmd.output().unwrap_or_else(|e| panic!("{cmd:?}: {e}"))
}

/// `run` and `codegen` for `preset` in `dir`; `make` builds `replay`.
fn generate(dir: &Path, preset: &str) -> (PathBuf, PathBuf) {
    let run = dir.join("run");
    let code = dir.join("c");
    let o = hydroservo(&["run", "--preset", preset, "--out", run.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = hydroservo(&["codegen", "--preset", preset, "--out", code.to_str().unwrap(), "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = run_cmd(Command::new("make").arg("-s").arg("-C").arg(&code).arg(format!("LIB={}", static_lib().display())));
    assert!(o.status.success(), "make: {}{}", stdout(&o), stderr(&o));
    (code.join("replay"), run.join("trajectory.csv"))
}

#[test]
fn generated_c_replays_each_log_with_every_command_bit_identical() {
    for (preset, samples, axes) in
        [("fig7-aflsc-lab", 12001, 2), ("fig2-flpc-sim", 60001, 2), ("single-rod-pid-step", 6001, 1)]
    {
        let dir = tempfile::tempdir().unwrap();
        let (replay, log) = generate(dir.path(), preset);
        let o = run_cmd(Command::new(&replay).arg(&log));
        let out = stdout(&o);
        assert!(o.status.success(), "{preset}: {out}{}", stderr(&o));
        let want =
            format!("max |u - u_log| = 0.000e+00 over {samples} samples x {axes} axes ({preset}); 0 commands differ");
        assert!(out.contains(&want), "{preset}: {out}");
    }
}

#[test]
fn a_command_one_bit_off_or_a_missing_sample_fails_the_replay() {
    let dir = tempfile::tempdir().unwrap();
    let (replay, log) = generate(dir.path(), "single-rod-pid-step");
    let text = std::fs::read_to_string(&log).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let u = lines[0].split(',').position(|c| c == "u1").unwrap();
    // Row 100 (line 101): u1 moved to the next double.
    let mut cells: Vec<String> = lines[101].split(',').map(str::to_string).collect();
    let v: f64 = cells[u].parse().unwrap();
    let next = f64::from_bits(v.to_bits() + 1);
    cells[u] = format!("{next:?}");
    let changed = dir.path().join("changed.csv");
    let mut edited = lines.clone();
    edited[101] = cells.join(",");
    std::fs::write(&changed, edited.join("\n") + "\n").unwrap();
    let o = run_cmd(Command::new(&replay).arg(&changed));
    assert_eq!(o.status.code(), Some(1), "{}{}", stdout(&o), stderr(&o));
    assert!(stdout(&o).contains("; 1 commands differ"), "{}", stdout(&o));
    assert!(stderr(&o).contains("first difference: row 102"), "{}", stderr(&o));
    // A log without its 50th sample.
    lines.remove(51);
    let gap = dir.path().join("gap.csv");
    std::fs::write(&gap, lines.join("\n") + "\n").unwrap();
    let o = run_cmd(Command::new(&replay).arg(&gap));
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("replay needs every sample"), "{}", stderr(&o));
}

#[test]
fn the_c_abi_from_c_against_the_static_and_the_dynamic_library() {
    let dir = tempfile::tempdir().unwrap();
    let include = workspace().join("crates/hydroservo-control/include");
    let source = workspace().join("crates/hydroservo-cli/tests/c/abi.c");
    let flags = ["-O2", "-std=c11", "-Wall", "-Wextra", "-Werror"];
    // Static: no -lm, the library needs nothing but the C library.
    let exe = dir.path().join("abi");
    let o = run_cmd(
        Command::new("cc").args(flags).arg("-I").arg(&include).arg(&source).arg(static_lib()).arg("-o").arg(&exe),
    );
    assert!(o.status.success(), "cc: {}", stderr(&o));
    let o = run_cmd(&mut Command::new(&exe));
    assert!(o.status.success() && stdout(&o).contains("abi: all checks passed"), "{}{}", stdout(&o), stderr(&o));
    // Dynamic.
    let lib = control_lib_dir();
    let exe = dir.path().join("abi-so");
    let o = run_cmd(
        Command::new("cc")
            .args(flags)
            .arg("-I")
            .arg(&include)
            .arg(&source)
            .arg(format!("-L{}", lib.display()))
            .arg("-lhydroservo_control")
            .arg(format!("-Wl,-rpath,{}", lib.display()))
            .arg("-o")
            .arg(&exe),
    );
    assert!(o.status.success(), "cc: {}", stderr(&o));
    let o = run_cmd(&mut Command::new(&exe));
    assert!(o.status.success() && stdout(&o).contains("abi: all checks passed"), "{}{}", stdout(&o), stderr(&o));
}

#[test]
fn the_rig_loop_and_the_step_cost_run_from_c() {
    let dir = tempfile::tempdir().unwrap();
    let code = dir.path().join("c");
    let o = hydroservo(&["codegen", "--preset", "fig7-aflsc-lab", "--out", code.to_str().unwrap(), "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let examples = dir.path().join("examples");
    std::fs::create_dir(&examples).unwrap();
    for f in ["Makefile", "rig_loop.c", "step_cost.c"] {
        std::fs::copy(workspace().join("examples/c").join(f), examples.join(f)).unwrap();
    }
    let o = run_cmd(
        Command::new("make")
            .arg("-s")
            .arg("-C")
            .arg(&examples)
            .arg(format!("PARAMS={}", code.display()))
            .arg(format!("LIB={}", static_lib().display())),
    );
    assert!(o.status.success(), "make: {}{}", stdout(&o), stderr(&o));
    let o = run_cmd(Command::new(examples.join("step_cost")).arg("20000"));
    let out = stdout(&o);
    assert!(o.status.success(), "{out}{}", stderr(&o));
    assert_eq!(out.matches("(AFLSC): median").count(), 2, "{out}");
    let o = run_cmd(Command::new(examples.join("rig_loop")).arg("0.5"));
    let out = stdout(&o);
    assert!(o.status.success(), "{out}{}", stderr(&o));
    assert!(out.contains("500 periods of 1000 us") && out.contains("wake-up jitter p50"), "{out}");
}

#[test]
fn an_open_loop_scenario_has_nothing_to_generate() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("c");
    let o = hydroservo(&["codegen", "--preset", "open-loop-sine", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("hss1.control is open loop: it has no control law to generate C for"),
        "{}",
        stderr(&o)
    );
    assert!(!out.exists(), "nothing is written");
}
