//! `report.html` in a real browser: headless Chromium, driven over the
//! DevTools protocol by `scripts/report_browser.py`, at 390 px with phone
//! emulation and at 1280 px, for the report with its files and for the
//! `--single-file` report alone in an empty directory. The layout must be as
//! wide as the viewport and no wider, every image must load, the console
//! must stay clean and nothing may be fetched from the network. Screenshots
//! go to `target/report-screenshots/`.
//!
//! Without Chromium the test says so and skips; under CI (`CI` set) a
//! missing Chromium fails it, since `.ci/run` installs one.

mod common;
use common::*;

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

/// Opens `page` at both widths and checks what the browser reports.
fn check_page(chromium: &Path, page: &Path, name: &str) {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scripts/report_browser.py");
    let shots = target_dir().join("report-screenshots");
    let widths = WIDTHS.map(|w| w.to_string()).join(",");
    let o = Command::new("python3")
        .arg(&script)
        .arg("--chromium")
        .arg(chromium)
        .arg("--page")
        .arg(page)
        .args(["--widths", &widths, "--name", name, "--screenshots"])
        .arg(&shots)
        .output()
        .expect("python3 runs");
    assert!(o.status.success(), "{name}: the browser script failed:\n{}", stderr(&o));
    let results: serde_json::Value = serde_json::from_slice(&o.stdout).expect("the script prints JSON");
    let results = results.as_array().expect("one result per width");
    assert_eq!(results.len(), WIDTHS.len());
    for (r, w) in results.iter().zip(WIDTHS) {
        let num = |k: &str| r[k].as_f64().unwrap_or_else(|| panic!("{name} at {w} px: no {k} in {r}"));
        eprintln!(
            "{name} at {w} px: innerWidth {}, clientWidth {}, scrollWidth {}, {} images",
            num("innerWidth"),
            num("clientWidth"),
            num("scrollWidth"),
            r["images"].as_array().map_or(0, Vec::len)
        );
        assert_eq!(num("innerWidth"), w as f64, "{name} at {w} px: the layout viewport is not the device's");
        assert_eq!(num("clientWidth"), w as f64, "{name} at {w} px: layout width");
        assert!(num("scrollWidth") <= w as f64, "{name} at {w} px: the page is {} px wide", num("scrollWidth"));
        let images = r["images"].as_array().unwrap();
        assert!(images.len() >= 30, "{name} at {w} px: only {} images", images.len());
        for img in images {
            assert!(img["naturalWidth"].as_f64().unwrap() > 0.0, "{name} at {w} px: image not loaded: {img}");
            assert!(img["shownWidth"].as_f64().unwrap() <= w as f64, "{name} at {w} px: image wider than the page");
        }
        assert_eq!(r["consoleErrors"].as_array().unwrap().len(), 0, "{name} at {w} px: console errors {r}");
        assert_eq!(r["externalRequests"].as_array().unwrap().len(), 0, "{name} at {w} px: network requests {r}");
        assert_eq!(num("tables"), num("tablesInScroll"), "{name}: a table outside its scroll box");
        assert_eq!(num("tables"), num("theads"), "{name}: a table without <thead>");
        for shot in r["screenshots"].as_array().unwrap() {
            let bytes = std::fs::read(shot.as_str().unwrap()).unwrap();
            assert_eq!(&bytes[1..4], b"PNG", "{shot} is a PNG");
        }
    }
}

#[test]
fn the_report_fits_a_phone_and_a_desktop_in_chromium() {
    let Some(chromium) = chromium() else {
        assert!(
            std::env::var_os("CI").is_none(),
            "Chromium is missing under CI: .ci/run installs it with apt-get install -y chromium"
        );
        eprintln!(
            "SKIPPED the_report_fits_a_phone_and_a_desktop_in_chromium: no Chromium on PATH (apt-get install -y chromium)"
        );
        return;
    };
    if on_path("python3").is_none() {
        assert!(std::env::var_os("CI").is_none(), "python3 is missing under CI");
        eprintln!("SKIPPED the_report_fits_a_phone_and_a_desktop_in_chromium: no python3 on PATH");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let (files, single, alone) = (dir.path().join("files"), dir.path().join("single"), dir.path().join("alone"));
    for (out, extra) in [(&files, None), (&single, Some("--single-file"))] {
        let mut args = vec!["reproduce", "--quiet", "--jobs", "2", "--out", out.to_str().unwrap()];
        args.extend(extra);
        let o = hydroservo(&args);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    std::fs::create_dir(&alone).unwrap();
    std::fs::copy(single.join("report.html"), alone.join("report.html")).unwrap();
    let html = std::fs::read_to_string(alone.join("report.html")).unwrap();
    assert!(!html.contains(".png\""), "the single-file report names no PNG file");
    check_page(&chromium, &files.join("report.html"), "files");
    check_page(&chromium, &alone.join("report.html"), "single-file");
}
