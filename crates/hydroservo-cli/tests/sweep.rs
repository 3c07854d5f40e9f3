//! `hydroservo sweep` and `sweep-merge` through the real binary, on a
//! 0.5 s cut of fig7-aflsc-lab so that each sample takes milliseconds.

mod common;

use std::fs;
use std::path::Path;

use common::{hydroservo_in, stderr};

/// fig7-aflsc-lab cut to 0.5 s, its windows moved inside.
fn write_base(dir: &Path) {
    let text = hydroservo_study::presets::get("fig7-aflsc-lab").unwrap();
    let text = text
        .replace("duration = 12.0", "duration = 0.5")
        .replace("start = 1.0\nend = 12.0", "start = 0.1\nend = 0.5")
        .replace("start = 9.0\nend = 12.0", "start = 0.3\nend = 0.5");
    assert!(text.contains("duration = 0.5") && text.contains("end = 0.5"));
    fs::write(dir.join("base.toml"), text).unwrap();
}

fn sweep_file(dir: &Path, name: &str, body: &str) {
    fs::write(dir.join(name), format!("[sweep]\nbase = \"base.toml\"\n{body}")).unwrap();
}

const STUDY: &str = r#"samples = 10
seed = 42

[[sweep.vary]]
key = "hss1.cylinder.bulk_modulus"
distribution = "uniform"
low = 0.6e9
high = 1.0e9

[[sweep.vary]]
key = "hss2.control.model.mass"
distribution = "normal"
mean = 300.0
std = 30.0

[[sweep.vary]]
key = "plant.arm.payload"
distribution = "choice"
values = [10.0, 20.0, 30.0]

[[sweep.vary]]
key = "hss1.cylinder.coulomb_friction"
distribution = "lognormal"
median = 200.0
sigma = 0.3

[[sweep.vary]]
key = "integrator.substeps"
distribution = "grid"
values = [4, 5]
"#;

fn ok(o: &std::process::Output) {
    assert!(o.status.success(), "exit {:?}: {}", o.status.code(), stderr(o));
}

fn read(dir: &Path, name: &str) -> Vec<u8> {
    fs::read(dir.join(name)).unwrap_or_else(|e| panic!("{}/{name}: {e}", dir.display()))
}

#[test]
fn shards_merged_are_the_unsharded_sweep_byte_for_byte() {
    let t = tempfile::tempdir().unwrap();
    write_base(t.path());
    sweep_file(t.path(), "study.toml", STUDY);
    ok(&hydroservo_in(t.path(), &["sweep", "study.toml", "--out", "whole", "--jobs", "2", "--quiet"]));
    for i in 0..3 {
        let shard = format!("{i}/3");
        let out = format!("part{i}");
        ok(&hydroservo_in(
            t.path(),
            &["sweep", "study.toml", "--shard", &shard, "--out", &out, "--jobs", "1", "--quiet"],
        ));
    }
    // Shards in any order on the command line.
    ok(&hydroservo_in(t.path(), &["sweep-merge", "part2", "part0", "part1", "--out", "merged", "--quiet"]));
    let (whole, merged) = (t.path().join("whole"), t.path().join("merged"));
    for name in ["samples.csv", "summary.json", "sweep.json"] {
        assert!(read(&whole, name) == read(&merged, name), "{name} differs");
    }
    let csv = String::from_utf8(read(&whole, "samples.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 20, "10 samples per grid point, 2 grid points");
    assert!(csv.lines().skip(1).all(|l| l.contains(",ok,")), "{csv}");
    // A shard's rows are the unsharded rows of its samples: the values do not
    // depend on the shard or the number of threads.
    let part1 = String::from_utf8(read(&t.path().join("part1"), "samples.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().collect();
    let first: usize = part1.lines().nth(1).unwrap().split(',').next().unwrap().parse().unwrap();
    for (k, line) in part1.lines().enumerate().skip(1) {
        assert_eq!(line, rows[first + k]);
    }
    assert!(whole.join("sweep.html").exists() && whole.join("figures/cdf-last-period-max-abs-mm.png").exists());
}

#[test]
fn missing_and_duplicated_shards_are_named() {
    let t = tempfile::tempdir().unwrap();
    write_base(t.path());
    sweep_file(
        t.path(),
        "study.toml",
        "samples = 3\n[[sweep.vary]]\nkey = \"plant.arm.payload\"\ndistribution = \"uniform\"\nlow = 0.0\nhigh = 40.0\n",
    );
    for i in 0..3 {
        let (shard, out) = (format!("{i}/3"), format!("p{i}"));
        ok(&hydroservo_in(t.path(), &["sweep", "study.toml", "--shard", &shard, "--out", &out, "--quiet"]));
    }
    let o = hydroservo_in(t.path(), &["sweep-merge", "p0", "p2", "--out", "m"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("missing shard(s) 1/3"), "{}", stderr(&o));
    let o = hydroservo_in(t.path(), &["sweep-merge", "p0", "p1", "p1", "p2", "--out", "m"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("shard 1/3 given twice"), "{}", stderr(&o));
    let o = hydroservo_in(t.path(), &["sweep-merge", "p0", "nowhere", "--out", "m"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("nowhere"), "{}", stderr(&o));
}

/// Grids form their product; a normal friction centred on 0 N draws
/// negative values half the time, and those samples are `invalid` rows
/// (the sweep runs, having warned of it).
#[test]
fn grids_give_the_cartesian_product_and_bad_draws_are_invalid_samples() {
    let t = tempfile::tempdir().unwrap();
    write_base(t.path());
    let body = "samples = 2\nseed = 1\n\
        [[sweep.vary]]\nkey = \"hss1.cylinder.bulk_modulus\"\ndistribution = \"grid\"\nvalues = [0.7e9, 0.9e9]\n\
        [[sweep.vary]]\nkey = \"plant.arm.payload\"\ndistribution = \"grid\"\nvalues = [0.0, 10.0, 20.0]\n\
        [[sweep.vary]]\nkey = \"hss1.cylinder.coulomb_friction\"\ndistribution = \"normal\"\nmean = 0.0\nstd = 100.0\n";
    sweep_file(t.path(), "grid.toml", body);
    let o = hydroservo_in(t.path(), &["sweep", "grid.toml", "--out", "o", "--quiet"]);
    ok(&o);
    assert!(stderr(&o).contains("warning: sweep.vary key hss1.cylinder.coulomb_friction: 1 % of the draws or more"));
    let mut r = csv::Reader::from_path(t.path().join("o/samples.csv")).unwrap();
    let header = r.headers().unwrap().clone();
    let rows: Vec<csv::StringRecord> = r.records().map(Result::unwrap).collect();
    let points: Vec<(f64, f64)> = rows.iter().map(|r| (r[2].parse().unwrap(), r[3].parse().unwrap())).collect();
    let mut expected = Vec::new();
    for b in [0.7e9, 0.9e9] {
        for p in [0.0, 10.0, 20.0] {
            expected.extend([(b, p), (b, p)]);
        }
    }
    assert_eq!(points, expected);
    let mut invalid = 0;
    for r in &rows {
        let negative = r[4].starts_with('-');
        assert_eq!(&r[1], if negative { "invalid" } else { "ok" });
        if negative {
            invalid += 1;
            let detail = &r[header.iter().position(|h| h == "detail").unwrap()];
            assert!(detail.contains(&format!("hss1.cylinder.coulomb_friction = {}", &r[4])), "{detail}");
        }
    }
    assert!(invalid > 0 && invalid < 12, "{invalid} of 12 drawn negative");
    let summary: serde_json::Value = serde_json::from_slice(&read(&t.path().join("o"), "summary.json")).unwrap();
    assert_eq!(
        (summary["samples"].as_u64(), summary["invalid"].as_u64(), summary["ok"].as_u64()),
        (Some(12), Some(invalid), Some(12 - invalid))
    );
}

#[test]
fn kept_samples_rerun_to_the_same_metrics() {
    let t = tempfile::tempdir().unwrap();
    write_base(t.path());
    let body = "samples = 3\nseed = 9\n\
        [[sweep.vary]]\nkey = \"hss1.cylinder.bulk_modulus\"\ndistribution = \"grid\"\nvalues = [0.8e9, 5e12]\n\
        [[sweep.vary]]\nkey = \"plant.arm.payload\"\ndistribution = \"uniform\"\nlow = 0.0\nhigh = 40.0\n";
    sweep_file(t.path(), "keep.toml", body);
    ok(&hydroservo_in(t.path(), &["sweep", "keep.toml", "--out", "none", "--quiet"]));
    ok(&hydroservo_in(t.path(), &["sweep", "keep.toml", "--out", "all", "--keep-trajectories", "all", "--quiet"]));
    // The metrics-only path and the full run give the same rows.
    assert!(read(&t.path().join("none"), "samples.csv") == read(&t.path().join("all"), "samples.csv"));
    let all = t.path().join("all");
    // An ok sample's files: rerunning its scenario gives its metrics.json.
    ok(&hydroservo_in(&all, &["run", "samples/000001/scenario.toml", "--out", "rerun", "--quiet"]));
    assert!(read(&all, "samples/000001/metrics.json") == read(&all, "rerun/metrics.json"));
    let mut r = csv::Reader::from_path(all.join("samples.csv")).unwrap();
    let header = r.headers().unwrap().clone();
    let row = r.records().nth(1).unwrap().unwrap();
    let metrics: serde_json::Value = serde_json::from_slice(&read(&all, "samples/000001/metrics.json")).unwrap();
    let last = &metrics["windows"][2];
    assert_eq!(last["name"], "last period");
    let col = header.iter().position(|h| h == "hss2/last period/max_abs_mm").unwrap();
    assert_eq!(row[col].parse::<f64>().unwrap(), last["axes"][1]["max_abs_mm"].as_f64().unwrap());
    // A diverged sample keeps a scenario that fails the same way.
    assert!(row[1].eq("ok"));
    let status = String::from_utf8(read(&all, "samples/000003/status.txt")).unwrap();
    assert!(status.starts_with("diverged: the state became non-finite"), "{status}");
    let o = hydroservo_in(&all, &["run", "samples/000003/scenario.toml", "--out", "rerun3", "--quiet"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(status.contains(stderr(&o).trim().rsplit(": ").next().unwrap()), "{status} vs {}", stderr(&o));
}

#[test]
fn bad_sweep_files_exit_2_naming_the_key() {
    let t = tempfile::tempdir().unwrap();
    write_base(t.path());
    let cases = [
        (
            "key = \"hss1.cylinder.bulk_modulu\"\ndistribution = \"uniform\"\nlow = 1.0\nhigh = 2.0",
            "hss1.cylinder.bulk_modulu",
        ),
        ("key = \"hss1.control.kind\"\ndistribution = \"uniform\"\nlow = 1.0\nhigh = 2.0", "hss1.control.kind"),
        ("key = \"hss1.control.gamma\"\ndistribution = \"uniform\"\nlow = 1.0\nhigh = 2.0", "hss1.control.gamma"),
        ("key = \"plant.arm.payload\"\ndistribution = \"uniform\"\nlow = 1.0", "plant.arm.payload"),
        (
            "key = \"plant.arm.payload\"\ndistribution = \"normal\"\nmean = 1.0\nstd = 1.0\nlow = 0.0",
            "plant.arm.payload",
        ),
        ("key = \"plant.arm.payload\"\ndistribution = \"normal\"\nmean = 1.0\nstd = -1.0", "std = -1"),
        ("key = \"plant.arm.payload\"\ndistribution = \"uniform\"\nlow = 3.0\nhigh = 2.0", "low = 3 > high = 2"),
        ("key = \"plant.arm.payload\"\ndistribution = \"beta\"", "plant.arm.payload"),
    ];
    for (k, (vary, expected)) in cases.iter().enumerate() {
        let name = format!("bad{k}.toml");
        sweep_file(t.path(), &name, &format!("samples = 2\n[[sweep.vary]]\n{vary}\n"));
        let o = hydroservo_in(t.path(), &["sweep", &name, "--out", "o"]);
        assert_eq!(o.status.code(), Some(2), "{vary}: {}", stderr(&o));
        assert!(stderr(&o).contains(expected), "{vary}: {}", stderr(&o));
    }
}

#[test]
fn the_built_in_sweep_checks_out() {
    use hydroservo_study::sweep::plan;
    let (text, origin, name, dir) = plan::load_text(None, Some("fig7-robustness")).unwrap();
    let p = plan::prepare(&text, &origin, &name, &dir).unwrap();
    assert_eq!((p.spec.total(), p.spec.vary.len(), p.base_name.as_str()), (200, 5, "fig7-aflsc-lab"));
    assert_eq!(p.spec.limits[0].metrics, ["hss1/last period/max_abs_mm", "hss2/last period/max_abs_mm"]);
    let o = common::hydroservo(&["sweep", "--preset", "no-such-sweep"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("fig7-robustness"), "{}", stderr(&o));
}

/// Every sample invalid (an oil as stiff as steel, 5e12 Pa, too fast a mode
/// for the base's RK4 step): the sweep warns at its start, writes its
/// files, says why, and exits 1, so a scheduler's `afterok` sees it.
#[test]
fn a_sweep_in_which_no_sample_ran_fails() {
    let t = tempfile::tempdir().unwrap();
    write_base(t.path());
    let body = "samples = 4\nseed = 1\n\
        [[sweep.vary]]\nkey = \"hss1.cylinder.bulk_modulus\"\ndistribution = \"grid\"\nvalues = [5e12]\n";
    sweep_file(t.path(), "bad.toml", body);
    let o = hydroservo_in(t.path(), &["sweep", "bad.toml", "--out", "o", "--quiet"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("no sample of the 4 ran to the end (0 diverged, 4 invalid)"), "{}", stderr(&o));
    assert!(stderr(&o).contains("samples near it will be invalid"), "{}", stderr(&o));
    assert!(t.path().join("o/samples.csv").is_file() && t.path().join("o/summary.json").is_file());
}
