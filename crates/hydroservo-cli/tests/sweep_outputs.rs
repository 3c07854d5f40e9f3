//! A sweep directory holds one sweep's files, all or nothing, through the
//! real binary: figure names that cannot collide, no stale samples or
//! figures of an earlier sweep, a failed sweep that leaves the old set
//! untouched, and per-sample noise streams.

mod common;

use std::collections::BTreeSet;
use std::fs;
use std::path::Path;

use common::{hydroservo_in, read_csv, stderr};

/// fig7-aflsc-lab cut to 0.3 s, with `windows` instead of its own.
fn write_base(dir: &Path, windows: &str) {
    let text = hydroservo_study::presets::get("fig7-aflsc-lab").unwrap();
    let start = text.find("[[metrics.windows]]").unwrap();
    let end = text[start..].find("\n[hss").map(|k| start + k).unwrap();
    let text = format!("{}{windows}{}", &text[..start], &text[end..]).replace("duration = 12.0", "duration = 0.3");
    assert!(text.contains("duration = 0.3"));
    fs::write(dir.join("base.toml"), text).unwrap();
}

fn sweep_file(dir: &Path, name: &str, samples: u64, seed: u64, vary: &str) {
    fs::write(dir.join(name), format!("[sweep]\nbase = \"base.toml\"\nsamples = {samples}\nseed = {seed}\n{vary}"))
        .unwrap();
}

const PAYLOAD: &str =
    "[[sweep.vary]]\nkey = \"plant.arm.payload\"\ndistribution = \"uniform\"\nlow = 10.0\nhigh = 30.0\n";
const FRICTION: &str = "[[sweep.vary]]\nkey = \"hss1.cylinder.coulomb_friction\"\n\
    distribution = \"uniform\"\nlow = 100.0\nhigh = 300.0\n";

/// Every file under `dir`, as paths relative to it, but the directory's
/// lock file (which names the last process that wrote there).
fn tree(dir: &Path) -> BTreeSet<String> {
    fn walk(root: &Path, dir: &Path, out: &mut BTreeSet<String>) {
        for e in fs::read_dir(dir).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                walk(root, &p, out);
            } else if e.file_name() != ".hydroservo.lock" {
                out.insert(p.strip_prefix(root).unwrap().display().to_string());
            }
        }
    }
    let mut out = BTreeSet::new();
    walk(dir, dir, &mut out);
    out
}

/// Every file under `dir` (as [`tree`] lists them) with its bytes.
fn contents(dir: &Path) -> Vec<(String, Vec<u8>)> {
    tree(dir).into_iter().map(|f| (f.clone(), fs::read(dir.join(&f)).unwrap())).collect()
}

/// Names in `dir` that are partial files or old files moved aside.
fn partial_files(dir: &Path) -> Vec<String> {
    fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| n.contains(".partial-") || n.contains(".old-"))
        .collect()
}

fn sweep(dir: &Path, args: &[&str]) -> std::process::Output {
    let mut all = vec!["sweep"];
    all.extend_from_slice(args);
    all.push("--quiet");
    hydroservo_in(dir, &all)
}

/// Windows whose names slug alike ([1, 1.2] s and [1.1, 2] s here cut to
/// [0.1, 0.12] and [0.11, 0.2]; two all-non-ASCII names) each get their
/// own figures, and the page shows each once.
#[test]
fn windows_whose_names_slug_alike_get_figures_of_their_own() {
    let t = tempfile::tempdir().unwrap();
    write_base(
        t.path(),
        "[[metrics.windows]]\nstart = 0.1\nend = 0.12\n\n[[metrics.windows]]\nstart = 0.1\nend = 0.2\n\n\
         [[metrics.windows]]\nstart = 0.11\nend = 0.2\n\n\
         [[metrics.windows]]\nname = \"äö\"\nstart = 0.1\n\n[[metrics.windows]]\nname = \"üß\"\nstart = 0.2\n\n",
    );
    sweep_file(t.path(), "s.toml", 3, 1, PAYLOAD);
    let o = sweep(t.path(), &["s.toml", "--out", "o"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let figures = tree(&t.path().join("o/figures"));
    // 6 windows (the whole run and five) x 2 statistics CDFs, and the
    // scatter of the one key, each a PNG, a phone PNG and an SVG.
    assert_eq!(figures.len(), 3 * (6 * 2 + 1), "{figures:?}");
    let page = fs::read_to_string(t.path().join("o/sweep.html")).unwrap();
    for f in figures.iter().filter(|f| f.ends_with(".png")) {
        assert_eq!(page.matches(&format!("figures/{f}")).count(), 1, "{f} on the page");
    }
}

/// `run` and `sweep` read windows alike: a name with `/` or a newline is
/// refused by both, naming the key.
#[test]
fn run_and_sweep_refuse_the_same_window_names() {
    for name in ["a/b", "two\\nlines", ""] {
        let t = tempfile::tempdir().unwrap();
        write_base(t.path(), &format!("[[metrics.windows]]\nname = \"{name}\"\nstart = 0.1\n\n"));
        sweep_file(t.path(), "s.toml", 2, 1, PAYLOAD);
        let run = hydroservo_in(t.path(), &["run", "base.toml", "--out", "r", "--quiet"]);
        let swept = sweep(t.path(), &["s.toml", "--out", "o"]);
        for o in [&run, &swept] {
            assert_eq!(o.status.code(), Some(2), "{name:?}: {}", stderr(o));
            assert!(stderr(o).contains("metrics.windows[0].name"), "{name:?}: {}", stderr(o));
            assert!(stderr(o).contains("no '/' and no control character"), "{}", stderr(o));
        }
        assert!(!t.path().join("o").exists() && !t.path().join("r").exists());
    }
}

/// A second sweep into the directory of a first: only its own files stay
/// (no sample directories, no figures of the key no longer varied); a
/// shard written there removes the whole sweep's page and figures.
#[test]
fn a_sweep_replaces_the_earlier_sweeps_files_whole() {
    let t = tempfile::tempdir().unwrap();
    write_base(t.path(), "");
    sweep_file(t.path(), "first.toml", 4, 1, &format!("{PAYLOAD}{FRICTION}"));
    sweep_file(t.path(), "second.toml", 3, 2, PAYLOAD);
    let o = sweep(t.path(), &["first.toml", "--out", "o", "--keep-trajectories", "all"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let first = tree(&t.path().join("o"));
    assert!(first.iter().any(|f| f.starts_with("samples/000003/")));
    assert!(first.iter().any(|f| f.contains("scatter-hss1-cylinder-coulomb-friction")));

    let o = sweep(t.path(), &["second.toml", "--out", "o"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let fresh = t.path().join("fresh");
    let o = sweep(t.path(), &["second.toml", "--out", "fresh"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(tree(&t.path().join("o")), tree(&fresh), "the directory holds the second sweep's files alone");

    let o = sweep(t.path(), &["second.toml", "--out", "o", "--shard", "0/2"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let shard = tree(&t.path().join("o"));
    assert!(!shard.iter().any(|f| f.starts_with("figures/") || f == "sweep.html"), "{shard:?}");
}

/// A sweep that fails at the end (its `samples.csv` cannot be written:
/// a directory is in the way) leaves the earlier sweep's files as they
/// were, its kept samples included, and no new sample directory.
#[test]
fn a_failed_sweep_leaves_the_old_set_untouched() {
    let t = tempfile::tempdir().unwrap();
    write_base(t.path(), "");
    sweep_file(t.path(), "first.toml", 3, 1, PAYLOAD);
    sweep_file(t.path(), "second.toml", 5, 2, FRICTION);
    let o = sweep(t.path(), &["first.toml", "--out", "o", "--keep-trajectories", "all"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = t.path().join("o");
    // A directory in the way of one of the sweep's files, found only when
    // every sample has run.
    fs::remove_file(out.join("summary.json")).unwrap();
    fs::create_dir(out.join("summary.json")).unwrap();
    let before = contents(&out);
    let o = sweep(t.path(), &["second.toml", "--out", "o", "--keep-trajectories", "all"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("summary.json: a directory is in the way"), "{}", stderr(&o));
    let after = contents(&out);
    assert_eq!(before.iter().map(|f| &f.0).collect::<Vec<_>>(), after.iter().map(|f| &f.0).collect::<Vec<_>>());
    assert!(before == after, "the old files are byte for byte as they were");
    let hidden = partial_files(&out);
    assert!(hidden.is_empty(), "{hidden:?}");
}

/// Each sample has its own measurement-noise stream: two samples with the
/// same drawn value differ in their measured signals (not in the truth
/// before the noise acts through the controller), and another sweep seed
/// changes every sample's noise.
#[test]
fn every_sample_has_its_own_noise_stream() {
    let t = tempfile::tempdir().unwrap();
    write_base(t.path(), "");
    let same = "[[sweep.vary]]\nkey = \"plant.arm.payload\"\ndistribution = \"choice\"\nvalues = [20.0]\n";
    sweep_file(t.path(), "a.toml", 3, 1, same);
    sweep_file(t.path(), "b.toml", 3, 2, same);
    for (file, out) in [("a.toml", "a"), ("b.toml", "b")] {
        let o = sweep(t.path(), &[file, "--out", out, "--keep-trajectories", "all"]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let measured = |out: &str, i: u64| -> Vec<f64> {
        let (head, rows) = read_csv(&t.path().join(format!("{out}/samples/{i:06}/trajectory.csv")));
        let k = head.iter().position(|h| h == "x1_meas").expect("a measured position column");
        rows.iter().map(|r| r[k]).collect()
    };
    let a: Vec<Vec<f64>> = (0..3).map(|i| measured("a", i)).collect();
    let b: Vec<Vec<f64>> = (0..3).map(|i| measured("b", i)).collect();
    for i in 0..3 {
        for j in 0..i {
            assert_ne!(a[i], a[j], "samples {i} and {j} of one sweep have one noise stream");
        }
        assert_ne!(a[i], b[i], "sample {i}: another sweep seed, the same noise");
    }
    // The same seed again gives the same noise, bit for bit.
    let o = sweep(t.path(), &["a.toml", "--out", "a2", "--keep-trajectories", "all"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(measured("a2", 1), a[1]);
}

/// SIGINT in the middle of a sweep that keeps its trajectories, into the
/// directory of an earlier sweep: the process exits 130 and the directory
/// holds the earlier sweep's files, byte for byte, and nothing else.
#[test]
fn an_interrupted_sweep_leaves_the_old_set_untouched() {
    use std::process::{Command, Stdio};
    use std::time::{Duration, Instant};
    let t = tempfile::tempdir().unwrap();
    write_base(t.path(), "");
    let long = fs::read_to_string(t.path().join("base.toml")).unwrap().replace("duration = 0.3", "duration = 2.0");
    fs::write(t.path().join("long.toml"), long).unwrap();
    sweep_file(t.path(), "first.toml", 3, 1, PAYLOAD);
    fs::write(
        t.path().join("second.toml"),
        format!("[sweep]\nbase = \"long.toml\"\nsamples = 2000\nseed = 2\n{FRICTION}"),
    )
    .unwrap();
    let o = sweep(t.path(), &["first.toml", "--out", "o", "--keep-trajectories", "all"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = t.path().join("o");
    let before = contents(&out);
    let mut child = Command::new(env!("CARGO_BIN_EXE_hydroservo"))
        .current_dir(t.path())
        .args(["sweep", "second.toml", "--out", "o", "--keep-trajectories", "all", "--quiet"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let staged = out.join(format!(".samples.partial-{}", child.id()));
    let start = Instant::now();
    while fs::read_dir(&staged).map_or(0, |d| d.count()) < 20 {
        assert!(start.elapsed() < Duration::from_secs(60), "no kept sample appeared");
        std::thread::sleep(Duration::from_millis(20));
    }
    assert!(Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap().success());
    assert_eq!(child.wait().unwrap().code(), Some(130));
    assert!(contents(&out) == before, "the earlier sweep's files as they were, and no new one");
    let hidden = partial_files(&out);
    assert!(hidden.is_empty(), "{hidden:?}");
}

/// `sweep FILE --sample I` runs sample I alone, as `run` writes a
/// scenario: its metrics are row I of `samples.csv`, bit for bit, and its
/// trajectory the one `--keep-trajectories all` keeps.
#[test]
fn one_sample_reruns_to_its_row() {
    let t = tempfile::tempdir().unwrap();
    write_base(t.path(), "");
    sweep_file(t.path(), "s.toml", 6, 3, &format!("{PAYLOAD}{FRICTION}"));
    let o = sweep(t.path(), &["s.toml", "--out", "all", "--keep-trajectories", "all"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = fs::read_to_string(t.path().join("all/samples.csv")).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    for i in [0_u64, 4] {
        let one = format!("one{i}");
        let o = sweep(t.path(), &["s.toml", "--sample", &i.to_string(), "--out", &one]);
        assert!(o.status.success(), "{}", stderr(&o));
        let row: Vec<&str> = text.lines().nth(1 + i as usize).unwrap().split(',').collect();
        let metrics: serde_json::Value =
            serde_json::from_str(&fs::read_to_string(t.path().join(&one).join("metrics.json")).unwrap()).unwrap();
        let mut compared = 0;
        for w in metrics["windows"].as_array().unwrap() {
            for a in w["axes"].as_array().unwrap() {
                for stat in ["rms_mm", "max_abs_mm"] {
                    let column = format!("{}/{}/{stat}", a["axis"].as_str().unwrap(), w["name"].as_str().unwrap());
                    let k = header.iter().position(|h| *h == column).unwrap_or_else(|| panic!("{column}"));
                    let from_row: f64 = row[k].parse().unwrap();
                    assert_eq!(a[stat].as_f64(), Some(from_row), "sample {i} {column}");
                    compared += 1;
                }
            }
        }
        assert_eq!(compared, 2 * 2, "two axes over the whole run, two statistics");
        let kept = fs::read(t.path().join(format!("all/samples/{i:06}/trajectory.csv"))).unwrap();
        assert!(fs::read(t.path().join(&one).join("trajectory.csv")).unwrap() == kept, "sample {i}'s trajectory");
    }
    let o = sweep(t.path(), &["s.toml", "--sample", "6", "--out", "x"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--sample 6: the sweep s has samples 0 to 5"), "{}", stderr(&o));
    assert!(!t.path().join("x").exists());
}

/// `--keep-trajectories failed` keeps the samples that ran but broke a
/// limit too: exactly those whose row breaks it, each with `run`'s files
/// (the same metrics as its row) and a `status.txt` naming the limit.
#[test]
fn kept_failures_include_the_samples_that_broke_a_limit() {
    let t = tempfile::tempdir().unwrap();
    write_base(t.path(), "");
    let o = sweep(t.path(), &["--help"]);
    assert!(String::from_utf8_lossy(&o.stdout).contains("broke a limit"));
    // A bound at the median of a first sweep's metric: about half break it.
    sweep_file(t.path(), "probe.toml", 8, 4, FRICTION);
    let o = sweep(t.path(), &["probe.toml", "--out", "probe"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let summary: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(t.path().join("probe/summary.json")).unwrap()).unwrap();
    let metric = "hss1/whole run/rms_mm";
    let median =
        summary["metrics"].as_array().unwrap().iter().find(|m| m["metric"] == metric).unwrap()["p50"].as_f64().unwrap();
    let limit = format!("[[sweep.limit]]\nname = \"tight\"\nmetrics = [\"{metric}\"]\nmax = {median}\n");
    sweep_file(t.path(), "s.toml", 8, 4, &format!("{FRICTION}{limit}"));
    let o = sweep(t.path(), &["s.toml", "--out", "o", "--keep-trajectories", "failed"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (header, rows) = read_csv_rows(&t.path().join("o/samples.csv"));
    let k = header.iter().position(|h| h == metric).unwrap();
    let breaking: BTreeSet<String> = rows
        .iter()
        .filter(|r| r[k].parse::<f64>().unwrap() > median)
        .map(|r| format!("{:06}", r[0].parse::<u64>().unwrap()))
        .collect();
    assert!(!breaking.is_empty() && breaking.len() < rows.len(), "{breaking:?}");
    let kept: BTreeSet<String> = fs::read_dir(t.path().join("o/samples"))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    assert_eq!(kept, breaking);
    for name in &kept {
        let dir = t.path().join("o/samples").join(name);
        let status = fs::read_to_string(dir.join("status.txt")).unwrap();
        assert!(status.starts_with("ok: breaks the limit \"tight\": hss1/whole run/rms_mm = "), "{status}");
        let m: serde_json::Value =
            serde_json::from_str(&fs::read_to_string(dir.join("metrics.json")).unwrap()).unwrap();
        let row = rows.iter().find(|r| format!("{:06}", r[0].parse::<u64>().unwrap()) == *name).unwrap();
        assert_eq!(m["windows"][0]["axes"][0]["rms_mm"].as_f64(), Some(row[k].parse().unwrap()));
    }
}

/// `samples.csv` as its header and its rows of cells.
fn read_csv_rows(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(str::to_string).collect();
    (header, lines.map(|l| l.split(',').map(str::to_string).collect()).collect())
}
