//! `sweep.html` in a real browser: headless Chromium, driven over the
//! DevTools protocol by `scripts/report_browser.py`, at 390 px with phone
//! emulation and at 1280 px. The page must be exactly as wide as the
//! viewport (no table or figure widens it), every figure must load, the
//! console must stay clean and nothing may be fetched from the network.
//! Screenshots go to `target/report-screenshots/sweep-*.png`.
//!
//! Without Chromium the test says so and skips; under CI (`CI` set) a
//! missing Chromium fails it, since `.ci/run` installs one.

mod common;
use common::*;

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

const WIDTHS: [u64; 2] = [390, 1280];

fn on_path(name: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path).map(|d| d.join(name)).find(|p| p.is_file())
}

fn chromium() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("HYDROSERVO_CHROMIUM") {
        return Some(PathBuf::from(p));
    }
    ["chromium", "chromium-browser", "google-chrome", "google-chrome-stable"].iter().find_map(|n| on_path(n))
}

/// `target/`, from the test's scratch directory `target/tmp`.
fn target_dir() -> PathBuf {
    Path::new(env!("CARGO_TARGET_TMPDIR")).parent().expect("target/tmp has a parent").to_path_buf()
}

/// The built-in fig7-robustness sweep on fig7-aflsc-lab cut to 1 s: its
/// five keys and its limit, twelve samples.
fn write_sweep(dir: &Path) {
    let base = hydroservo_study::presets::get("fig7-aflsc-lab")
        .unwrap()
        .replace("duration = 12.0", "duration = 1.0")
        .replace("start = 1.0\nend = 12.0", "start = 0.2\nend = 1.0")
        .replace("start = 9.0\nend = 12.0", "start = 0.6\nend = 1.0");
    assert!(base.contains("duration = 1.0"));
    fs::write(dir.join("base.toml"), base).unwrap();
    let sweep = hydroservo_study::sweep::presets::get("fig7-robustness")
        .unwrap()
        .replace("base = \"fig7-aflsc-lab\"", "base = \"base.toml\"")
        .replace("samples = 200", "samples = 12");
    assert!(sweep.contains("samples = 12") && sweep.contains("base.toml"));
    fs::write(dir.join("robustness.toml"), sweep).unwrap();
}

#[test]
fn the_sweep_page_fits_a_phone_and_a_desktop_in_chromium() {
    let Some(chromium) = chromium() else {
        assert!(
            std::env::var_os("CI").is_none(),
            "Chromium is missing under CI: .ci/run installs it with apt-get install -y chromium"
        );
        eprintln!(
            "SKIPPED the_sweep_page_fits_a_phone_and_a_desktop_in_chromium: no Chromium on PATH (apt-get install -y chromium)"
        );
        return;
    };
    if on_path("python3").is_none() {
        assert!(std::env::var_os("CI").is_none(), "python3 is missing under CI");
        eprintln!("SKIPPED the_sweep_page_fits_a_phone_and_a_desktop_in_chromium: no python3 on PATH");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    write_sweep(dir.path());
    let o = hydroservo_in(dir.path(), &["sweep", "robustness.toml", "--out", "o", "--quiet", "--jobs", "2"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let page = dir.path().join("o/sweep.html");
    let figures = fs::read_to_string(&page).unwrap().matches("<figure").count();
    assert!(figures >= 5, "{figures} figures");

    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scripts/report_browser.py");
    let shots = target_dir().join("report-screenshots");
    let widths = WIDTHS.map(|w| w.to_string()).join(",");
    let o = Command::new("python3")
        .arg(&script)
        .arg("--chromium")
        .arg(&chromium)
        .arg("--page")
        .arg(&page)
        .args(["--widths", &widths, "--name", "sweep", "--screenshots"])
        .arg(&shots)
        .output()
        .expect("python3 runs");
    assert!(o.status.success(), "the browser script failed:\n{}", stderr(&o));
    let results: serde_json::Value = serde_json::from_slice(&o.stdout).expect("the script prints JSON");
    let results = results.as_array().expect("one result per width");
    assert_eq!(results.len(), WIDTHS.len());
    for (r, w) in results.iter().zip(WIDTHS) {
        let num = |k: &str| r[k].as_f64().unwrap_or_else(|| panic!("sweep at {w} px: no {k} in {r}"));
        eprintln!(
            "sweep.html at {w} px: innerWidth {}, clientWidth {}, scrollWidth {}, {} images",
            num("innerWidth"),
            num("clientWidth"),
            num("scrollWidth"),
            r["images"].as_array().map_or(0, Vec::len)
        );
        assert_eq!(num("innerWidth"), w as f64, "at {w} px: the layout viewport is not the device's");
        assert_eq!(num("clientWidth"), w as f64, "at {w} px: layout width");
        assert_eq!(num("scrollWidth"), num("clientWidth"), "at {w} px: the page is {} px wide", num("scrollWidth"));
        let images = r["images"].as_array().unwrap();
        assert_eq!(images.len(), figures, "at {w} px: an image per figure");
        for img in images {
            assert!(img["naturalWidth"].as_f64().unwrap() > 0.0, "at {w} px: image not loaded: {img}");
            assert!(img["shownWidth"].as_f64().unwrap() <= w as f64, "at {w} px: image wider than the page");
        }
        assert_eq!(r["consoleErrors"].as_array().unwrap().len(), 0, "at {w} px: console errors {r}");
        assert_eq!(r["externalRequests"].as_array().unwrap().len(), 0, "at {w} px: network requests {r}");
        assert_eq!(num("tables"), num("tablesInScroll"), "a table outside its scroll box");
        assert_eq!(num("tables"), num("theads"), "a table without <thead>");
        for shot in r["screenshots"].as_array().unwrap() {
            let bytes = fs::read(shot.as_str().unwrap()).unwrap();
            assert_eq!(&bytes[1..4], b"PNG", "{shot} is a PNG");
        }
    }
}
