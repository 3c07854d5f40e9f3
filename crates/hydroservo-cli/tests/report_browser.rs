//! The pages in a real browser: headless Chromium, driven over the
//! DevTools protocol by `scripts/report_browser.py`, at 390 px with phone
//! emulation and at 1280 px: `report.html` with its files and the
//! `--single-file` report alone in an empty directory, `analysis.html` and
//! `sweep.html`. The layout must be as
//! wide as the viewport and no wider, no table may overflow its own box at
//! desktop width, the verdict strip must end on the first screen, every
//! image must load (lazily), every interactive chart must draw on its
//! canvases and a mouse drag across one must zoom all its panes, the console
//! must stay clean and nothing may be fetched from the network. Printed,
//! each page is A4 with vector figures only. Screenshots and the PDF go to
//! `target/report-screenshots/`, and the sizes are printed.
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

/// What a page must show.
struct Expect {
    /// At least this many figures.
    images: usize,
    /// At least this many interactive charts, each with this many panes.
    charts: usize,
    panes: u64,
    /// A verdict strip, ending on the first screen; tables that fit their
    /// box at desktop width.
    report: bool,
}

/// Opens `page` at both widths and checks what the browser reports.
fn check_page(chromium: &Path, page: &Path, name: &str, expect: &Expect) {
    let shots = target_dir().join("report-screenshots");
    let pdf = shots.join(format!("{name}.pdf"));
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scripts/report_browser.py");
    let widths = WIDTHS.map(|w| w.to_string()).join(",");
    let o = Command::new("python3")
        .arg(&script)
        .arg("--chromium")
        .arg(chromium)
        .arg("--page")
        .arg(page)
        .args(["--widths", &widths, "--name", name, "--screenshots"])
        .arg(&shots)
        .arg("--pdf")
        .arg(&pdf)
        .output()
        .expect("python3 runs");
    assert!(o.status.success(), "{name}: the browser script failed:\n{}", stderr(&o));
    let results: serde_json::Value = serde_json::from_slice(&o.stdout).expect("the script prints JSON");
    let results = results.as_array().expect("one result per width, then the PDF");
    assert_eq!(results.len(), WIDTHS.len() + 1);
    check_pdf(&results[WIDTHS.len()]["pdf"], name, expect.images);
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
        let overflowing = r["overflowingTables"].as_array().unwrap();
        if expect.report && w >= 1000 {
            assert!(overflowing.is_empty(), "{name} at {w} px: tables clipped inside their box: {overflowing:?}");
        }
        if expect.report {
            assert!(
                num("verdictBottom") <= num("innerHeight"),
                "{name} at {w} px: the verdict strip ends at {} px, below the first screen of {} px",
                num("verdictBottom"),
                num("innerHeight")
            );
        }
        check_charts(r, name, w, expect);
        assert_eq!(num("unloadedAfterScroll"), 0.0, "{name} at {w} px: images that never loaded");
        let images = r["images"].as_array().unwrap();
        assert!(images.iter().all(|i| i["lazy"] == true), "{name} at {w} px: an image not loaded lazily");
        assert!(images.len() >= expect.images, "{name} at {w} px: only {} images", images.len());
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

/// Every chart drew a canvas per pane with ink on it, and the drag across
/// the first one's first pane narrowed the x range of all its panes alike.
fn check_charts(r: &serde_json::Value, name: &str, w: u64, expect: &Expect) {
    let charts = r["charts"].as_array().unwrap();
    assert!(charts.len() >= expect.charts, "{name} at {w} px: {} charts", charts.len());
    if charts.is_empty() {
        return;
    }
    for c in charts {
        assert_eq!(c["drawn"], true, "{name} at {w} px: chart not drawn: {c}");
        assert!(c["panes"].as_u64().unwrap() >= expect.panes, "{name} at {w} px: {c}");
        assert_eq!(c["canvases"], c["panes"], "{name} at {w} px: {c}");
        assert_eq!(c["inked"], c["panes"], "{name} at {w} px: a blank canvas: {c}");
    }
    let range = |v: &serde_json::Value| (v[0].as_f64().unwrap(), v[1].as_f64().unwrap());
    let (before, after) = (r["drag"]["before"].as_array().unwrap(), r["drag"]["after"].as_array().unwrap());
    let ((b0, b1), (a0, a1)) = (range(&before[0]), range(&after[0]));
    eprintln!("{name} at {w} px: the drag took the x range from [{b0}, {b1}] to [{a0}, {a1}]");
    assert!(
        a0 > b0 && a1 < b1 && (a1 - a0) < 0.5 * (b1 - b0),
        "{name} at {w} px: the drag did not zoom: {}",
        r["drag"]
    );
    assert!(after.iter().all(|x| range(x) == (a0, a1)), "{name} at {w} px: panes out of step: {}", r["drag"]);
}

/// A4 pages with page numbers' room, vector figures only, and every print
/// figure loaded.
fn check_pdf(p: &serde_json::Value, name: &str, figures: usize) {
    let num = |k: &str| p[k].as_f64().unwrap_or_else(|| panic!("{name}: no {k} in {p}"));
    let size = p["pageSizePt"].as_array().expect("a page size");
    let (w, h) = (size[0].as_f64().unwrap(), size[1].as_f64().unwrap());
    eprintln!(
        "{name}: printed to {} A4 pages, {} bytes, {} raster images",
        num("pages"),
        num("bytes"),
        num("rasterImages")
    );
    // A4 is 210 mm × 297 mm, 595.3 pt × 841.9 pt.
    assert!((w - 595.3).abs() < 1.5 && (h - 841.9).abs() < 1.5, "{name}: printed on {w} × {h} pt, not A4");
    if name != "single-file" {
        assert_eq!(num("rasterImages"), 0.0, "{name}: printed figures are not the SVGs");
        assert_eq!(num("printFiguresLoaded"), num("printFigures"), "{name}: print figures that did not load");
        assert!(num("printFigures") >= figures as f64, "{name}: {p}");
    }
    assert!(num("pages") <= 40.0, "{name}: {} pages", num("pages"));
}

/// Chromium, or `None` (a skip) where it is missing outside CI.
fn browser(test: &str) -> Option<PathBuf> {
    let Some(chromium) = chromium() else {
        assert!(
            std::env::var_os("CI").is_none(),
            "Chromium is missing under CI: .ci/run installs it with apt-get install -y chromium"
        );
        eprintln!("SKIPPED {test}: no Chromium on PATH (apt-get install -y chromium)");
        return None;
    };
    if on_path("python3").is_none() {
        assert!(std::env::var_os("CI").is_none(), "python3 is missing under CI");
        eprintln!("SKIPPED {test}: no python3 on PATH");
        return None;
    }
    Some(chromium)
}

#[test]
fn the_analysis_page_fits_a_phone_and_a_desktop_in_chromium() {
    let Some(chromium) = browser("the_analysis_page_fits_a_phone_and_a_desktop_in_chromium") else { return };
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("analysis");
    let o = hydroservo(&["analyze", "--preset", "linear-sim", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let expect = Expect { images: 5, charts: 2, panes: 2, report: false };
    check_page(&chromium, &out.join("analysis.html"), "analysis", &expect);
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
    std::fs::write(dir.join("base.toml"), base).unwrap();
    let sweep = hydroservo_study::sweep::presets::get("fig7-robustness")
        .unwrap()
        .replace("base = \"fig7-aflsc-lab\"", "base = \"base.toml\"")
        .replace("samples = 200", "samples = 12");
    assert!(sweep.contains("samples = 12") && sweep.contains("base.toml"));
    std::fs::write(dir.join("robustness.toml"), sweep).unwrap();
}

#[test]
fn the_sweep_page_fits_a_phone_and_a_desktop_in_chromium() {
    let Some(chromium) = browser("the_sweep_page_fits_a_phone_and_a_desktop_in_chromium") else { return };
    let dir = tempfile::tempdir().unwrap();
    write_sweep(dir.path());
    let o = hydroservo_in(dir.path(), &["sweep", "robustness.toml", "--out", "o", "--quiet", "--jobs", "2"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let page = dir.path().join("o/sweep.html");
    let figures = std::fs::read_to_string(&page).unwrap().matches("<figure").count();
    assert!(figures >= 5, "{figures} figures");
    let expect = Expect { images: figures, charts: 0, panes: 0, report: false };
    check_page(&chromium, &page, "sweep", &expect);
}

#[test]
fn the_report_fits_a_phone_and_a_desktop_in_chromium() {
    let Some(chromium) = browser("the_report_fits_a_phone_and_a_desktop_in_chromium") else { return };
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
    let size = |p: &Path| std::fs::metadata(p).unwrap().len();
    let sum = |suffix: &str| -> u64 {
        std::fs::read_dir(&files)
            .unwrap()
            .flatten()
            .flat_map(|e| {
                if e.path().is_dir() { std::fs::read_dir(e.path()).unwrap().flatten().collect() } else { vec![e] }
            })
            .filter(|e| e.file_name().to_string_lossy().ends_with(suffix))
            .map(|e| size(&e.path()))
            .sum()
    };
    let phone = sum(".phone.png");
    let desktop = sum(".png") - phone;
    eprintln!(
        "sizes: report.html {} bytes, single file {} bytes, phone PNGs {phone} bytes, desktop PNGs {desktop} bytes, SVGs {} bytes, charts {} bytes",
        size(&files.join("report.html")),
        size(&alone.join("report.html")),
        sum(".svg"),
        sum("chart.js")
    );
    assert!(size(&alone.join("report.html")) <= 5_000_000, "the single file is over 5 MB");
    let report = Expect { images: 30, charts: 6, panes: 3, report: true };
    check_page(&chromium, &files.join("report.html"), "files", &report);
    check_page(&chromium, &alone.join("report.html"), "single-file", &report);
}
