//! Two processes writing into one `--out`: the directory is locked by the
//! first, the second is refused with exit 2 naming it, and neither ever
//! half-fails: after each pair the directory holds one run's complete
//! files.

mod common;

use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use common::{hydroservo_in, stderr};

fn spawn(dir: &Path, args: &[&str]) -> std::process::Child {
    Command::new(env!("CARGO_BIN_EXE_hydroservo"))
        .current_dir(dir)
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

fn refused_by_the_lock(o: &Output) -> bool {
    o.status.code() == Some(2) && stderr(o).contains("is writing there now")
}

/// The run's files agree with each other: as many trajectory rows as
/// `metrics.json` says, and the scenario the metrics name.
fn one_complete_run(out: &Path) {
    let metrics: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("metrics.json")).unwrap()).unwrap();
    let rows = std::fs::read_to_string(out.join("trajectory.csv")).unwrap().lines().count() - 1;
    assert_eq!(Some(rows as u64), metrics["rows"].as_u64());
    let scenario = std::fs::read_to_string(out.join("scenario.toml")).unwrap();
    assert!(scenario.contains(&format!("name = {}", metrics["scenario"])), "{}", metrics["scenario"]);
}

#[test]
fn pairs_of_runs_into_one_directory_never_half_fail() {
    let t = tempfile::tempdir().unwrap();
    std::fs::write(t.path().join("a.toml"), "name = \"a\"\nduration = 0.3\n").unwrap();
    std::fs::write(t.path().join("b.toml"), "name = \"b\"\nduration = 0.2\n").unwrap();
    let pairs = 60;
    let (mut both, mut refused) = (0, 0);
    for i in 0..pairs {
        let first = spawn(t.path(), &["run", "a.toml", "--out", "o", "--quiet"]);
        // Staggered from together to one after the other.
        std::thread::sleep(Duration::from_millis(60 * (i % 8)));
        let second = spawn(t.path(), &["run", "b.toml", "--out", "o", "--quiet"]);
        let outputs = [first.wait_with_output().unwrap(), second.wait_with_output().unwrap()];
        for o in &outputs {
            assert!(o.status.success() || refused_by_the_lock(o), "exit {:?}: {}", o.status.code(), stderr(o));
        }
        let n_refused = outputs.iter().filter(|o| refused_by_the_lock(o)).count();
        assert!(n_refused < 2, "one of the two runs gets the directory");
        refused += n_refused;
        both += usize::from(n_refused == 0);
        one_complete_run(&t.path().join("o"));
    }
    println!("{pairs} pairs: {both} with both runs done one after the other, {refused} refused, 0 half-failed");
}

/// While a run writes into a directory, a second is refused at once,
/// naming the first's process, and writes nothing there.
#[test]
fn the_second_run_is_refused_naming_the_first() {
    let t = tempfile::tempdir().unwrap();
    std::fs::write(t.path().join("long.toml"), "name = \"long\"\nduration = 120.0\nsample_rate = 5000.0\n").unwrap();
    let mut first = spawn(t.path(), &["run", "long.toml", "--out", "o", "--quiet"]);
    let partial = t.path().join(format!("o/.trajectory.csv.partial-{}", first.id()));
    let start = Instant::now();
    while !partial.exists() {
        assert!(start.elapsed() < Duration::from_secs(30), "the first run did not start writing");
        std::thread::sleep(Duration::from_millis(10));
    }
    for command in [
        &["run", "--preset", "open-loop-sine", "--out", "o"][..],
        &["analyze", "--preset", "single-rod-pid-step", "--out", "o"][..],
    ] {
        let second = hydroservo_in(t.path(), command);
        assert_eq!(second.status.code(), Some(2), "{}", stderr(&second));
        let expected = format!("--out o: process {} is writing there now", first.id());
        assert!(stderr(&second).contains(&expected), "{}", stderr(&second));
    }
    first.kill().unwrap();
    first.wait().unwrap();
    // The kernel dropped the dead process's lock: the next run goes ahead.
    let third = hydroservo_in(t.path(), &["run", "--preset", "open-loop-sine", "--out", "o", "--quiet"]);
    assert!(third.status.success(), "{}", stderr(&third));
}
