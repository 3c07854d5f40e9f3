//! `sweep.html` an engineer acts on, through the real binary: it reads on
//! a phone (the viewport, every table in its scrolling box), shows the
//! varied keys in engineering units and each limit's worst samples with
//! the command that reruns one, and that command gives the sample's row
//! of `samples.csv`; the warning columns of `samples.csv` are counted in
//! `summary.json`.

mod common;

use std::fs;
use std::path::Path;

use common::{hydroservo_in, stderr};

/// fig7-aflsc-lab cut to 1 s, its windows moved inside.
fn write_base(dir: &Path) {
    let text = hydroservo_study::presets::get("fig7-aflsc-lab").unwrap();
    let text = text
        .replace("duration = 12.0", "duration = 1.0")
        .replace("start = 1.0\nend = 12.0", "start = 0.2\nend = 1.0")
        .replace("start = 9.0\nend = 12.0", "start = 0.6\nend = 1.0");
    assert!(text.contains("duration = 1.0") && text.contains("end = 1.0"));
    fs::write(dir.join("base.toml"), text).unwrap();
}

/// A bulk modulus (shown in GPa), a payload (kg) and a limit that some
/// samples break; the file's name has a space, so the command quotes it.
const SWEEP: &str = r#"[sweep]
base = "base.toml"
samples = 8
seed = 5

[[sweep.vary]]
key = "hss1.cylinder.bulk_modulus"
distribution = "uniform"
low = 0.56e9
high = 1.04e9

[[sweep.vary]]
key = "plant.arm.payload"
distribution = "uniform"
low = 0.0
high = 40.0

[[sweep.limit]]
name = "tight"
metrics = ["hss1/last period/max_abs_mm", "hss2/last period/max_abs_mm"]
max = 0.05
"#;

const FILE: &str = "my sweep.toml";

fn run_sweep(dir: &Path) {
    write_base(dir);
    fs::write(dir.join(FILE), SWEEP).unwrap();
    let o = hydroservo_in(dir, &["sweep", FILE, "--out", "o", "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
}

/// `samples.csv` as its header and rows of cells.
fn samples(dir: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::Reader::from_path(dir.join("o/samples.csv")).unwrap();
    let header = r.headers().unwrap().iter().map(str::to_string).collect();
    let rows = r.records().map(|r| r.unwrap().iter().map(str::to_string).collect()).collect();
    (header, rows)
}

/// The rerun commands on the page, in its order, unescaped.
fn commands(page: &str) -> Vec<String> {
    page.split("<code class=\"cmd\">")
        .skip(1)
        .map(|s| s.split("</code>").next().unwrap().replace("&#39;", "'").replace("&quot;", "\""))
        .filter(|c| c.contains(" --sample "))
        .collect()
}

#[test]
fn the_page_reads_on_a_phone_and_names_the_keys_in_engineering_units() {
    let t = tempfile::tempdir().unwrap();
    run_sweep(t.path());
    let page = fs::read_to_string(t.path().join("o/sweep.html")).unwrap();
    assert!(page.contains("<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">"));
    assert!(page.contains("@media print"), "the report's stylesheet with its print sheet");
    assert_eq!(
        page.matches("<table").count(),
        page.matches("<div class=\"scroll\"><table").count(),
        "every table in its scrolling box"
    );
    assert!(page.contains("uniform on 0.56…1.04 GPa"), "the bulk modulus in GPa");
    assert!(page.contains("uniform on 0…40 kg"), "the payload in kg");
    assert!(page.contains("hss1.<wbr>cylinder.<wbr>bulk_modulus [GPa]"));
    assert!(!page.contains("560000000"), "no bulk modulus in Pa");
    // Provenance: the version, the sweep file, the base, the seed.
    assert!(page.contains(&format!("hydroservo {}", env!("CARGO_PKG_VERSION"))));
    assert!(page.contains("sweep file <code>my sweep.toml</code>"));
    assert!(page.contains("base scenario <code>base</code>") && page.contains("seed 5"));
    // The figures: scatters of the limited errors against each key.
    for key in ["hss1-cylinder-bulk-modulus", "plant-arm-payload"] {
        assert!(page.contains(&format!("figures/scatter-{key}.png")), "{key}");
        assert!(t.path().join(format!("o/figures/scatter-{key}.phone.png")).exists(), "{key}");
    }
}

/// The worst samples of the limit are those with the largest of its
/// metrics, largest first, and the command beside each reruns it: its
/// `metrics.json` holds the sample's row of `samples.csv`, bit for bit.
#[test]
fn the_worst_samples_rerun_to_their_rows() {
    let t = tempfile::tempdir().unwrap();
    run_sweep(t.path());
    let page = fs::read_to_string(t.path().join("o/sweep.html")).unwrap();
    assert!(page.contains("<h2 id=\"worst\">Worst samples</h2>") && page.contains("<h3>tight (bound 0.05 mm)</h3>"));
    let (header, rows) = samples(t.path());
    let col = |name: &str| header.iter().position(|h| h == name).unwrap_or_else(|| panic!("{name}"));
    let (a, b) = (col("hss1/last period/max_abs_mm"), col("hss2/last period/max_abs_mm"));
    let worst = |r: &Vec<String>| r[a].parse::<f64>().unwrap().max(r[b].parse::<f64>().unwrap());
    let mut ranked: Vec<&Vec<String>> = rows.iter().filter(|r| r[1] == "ok").collect();
    ranked.sort_by(|x, y| worst(y).total_cmp(&worst(x)));
    let expected: Vec<String> = ranked
        .iter()
        .take(5)
        .map(|r| format!("hydroservo sweep 'my sweep.toml' --sample {0} --out sample-{0}", r[0]))
        .collect();
    let cmds = commands(&page);
    assert_eq!(cmds, expected, "the five worst, largest first");

    // Rerun the worst one exactly as the page says (the quoted file name one word).
    let cmd = &cmds[0];
    let args: Vec<&str> = vec!["sweep", FILE, "--sample", cmd.split(' ').nth(5).unwrap(), "--out"];
    let i: usize = args[3].parse().unwrap();
    let out = format!("sample-{i}");
    let mut args = args;
    args.extend([out.as_str(), "--quiet"]);
    let o = hydroservo_in(t.path(), &args);
    assert!(o.status.success(), "{}", stderr(&o));
    let m: serde_json::Value =
        serde_json::from_slice(&fs::read(t.path().join(&out).join("metrics.json")).unwrap()).unwrap();
    let row = rows.iter().find(|r| r[0] == i.to_string()).unwrap();
    let mut compared = 0;
    for (k, name) in header.iter().enumerate() {
        let parts: Vec<&str> = name.split('/').collect();
        let from_run = match parts.as_slice() {
            [axis, field @ ("valve_saturated_fraction" | "cavitation_s")] => {
                let a = m["axes"].as_array().unwrap().iter().find(|x| x["axis"] == *axis).unwrap();
                a[*field].as_f64()
            }
            [axis, window, stat] => {
                let w = m["windows"].as_array().unwrap().iter().find(|w| w["name"] == *window).unwrap();
                let a = w["axes"].as_array().unwrap().iter().find(|x| x["axis"] == *axis).unwrap();
                a[*stat].as_f64()
            }
            _ => continue,
        };
        assert_eq!(from_run.map(f64::to_bits), Some(row[k].parse::<f64>().unwrap().to_bits()), "{name}");
        compared += 1;
    }
    assert_eq!(compared, 3 * 2 * 2 + 2 * 2, "every metric and warning column");
}

/// The warning columns come after `detail`, and `summary.json` counts
/// the rows they flag.
#[test]
fn the_warning_columns_are_counted_in_the_summary() {
    let t = tempfile::tempdir().unwrap();
    run_sweep(t.path());
    let (header, rows) = samples(t.path());
    let detail = header.iter().position(|h| h == "detail").unwrap();
    assert_eq!(
        header[detail + 1..],
        [
            "hss1/valve_saturated_fraction",
            "hss1/cavitation_s",
            "hss2/valve_saturated_fraction",
            "hss2/cavitation_s",
            "diverged"
        ]
    );
    let v = |r: &Vec<String>, k: usize| r[detail + 1 + k].parse::<f64>().unwrap();
    let saturated = rows.iter().filter(|r| v(r, 0) > 0.1 || v(r, 2) > 0.1).count();
    let cavitated = rows.iter().filter(|r| v(r, 1) > 0.0 || v(r, 3) > 0.0).count();
    let diverged = rows.iter().filter(|r| r[detail + 5] == "true").count();
    assert!(rows.iter().all(|r| r[detail + 5] == if r[1] == "diverged" { "true" } else { "false" }));
    assert!(rows.iter().any(|r| v(r, 0) > 0.0), "some valve saturates, so the column is not all zeros");
    let s: serde_json::Value = serde_json::from_slice(&fs::read(t.path().join("o/summary.json")).unwrap()).unwrap();
    let w = &s["warnings"];
    assert_eq!(w["valve_saturated"].as_u64(), Some(saturated as u64));
    assert_eq!(w["cavitated"].as_u64(), Some(cavitated as u64));
    assert_eq!(w["diverged"].as_u64(), Some(diverged as u64));
    assert_eq!(s["diverged"].as_u64(), Some(diverged as u64));
    let page = fs::read_to_string(t.path().join("o/sweep.html")).unwrap();
    let n = |k: usize| if k == 1 { "1 sample".to_string() } else { format!("{k} samples") };
    assert!(page.contains(&format!("{} with an axis's valve saturated", n(saturated))));
    assert!(page.contains(&format!("{} with a chamber at the cavitation floor", n(cavitated))));
}
