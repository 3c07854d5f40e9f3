//! `hydroservo reproduce`: the claims hold, every file it writes is whole
//! and valid, the report links only files that exist, bad arguments exit 2.

mod common;
use common::*;

use std::collections::BTreeSet;
use std::path::Path;

fn png_ok(path: &Path) {
    let bytes = std::fs::read(path).unwrap();
    assert!(bytes.len() > 10_000, "{} is only {} bytes", path.display(), bytes.len());
    let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    let mut reader = decoder.read_info().unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert!(info.width >= 800 && info.height >= 500, "{}: {}x{}", path.display(), info.width, info.height);
    // Not blank: many distinct colours (lines, text, grid on white).
    let distinct: BTreeSet<&[u8]> = buf[..info.buffer_size()].chunks(3).collect();
    assert!(distinct.len() > 20, "{} looks blank ({} colours)", path.display(), distinct.len());
}

fn svg_ok(path: &Path) {
    let text = std::fs::read_to_string(path).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap_or_else(|e| panic!("{} is not XML: {e}", path.display()));
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    assert!(doc.descendants().filter(|n| n.has_tag_name("polyline") || n.has_tag_name("path")).count() > 2);
}

/// The `src`, `srcset` and `href` attributes of the report.
fn links(html: &str) -> Vec<String> {
    let mut out = Vec::new();
    for attr in ["src=\"", "srcset=\"", "href=\""] {
        let mut rest = html;
        while let Some(i) = rest.find(attr) {
            rest = &rest[i + attr.len()..];
            let end = rest.find('"').unwrap();
            out.push(rest[..end].to_string());
            rest = &rest[end..];
        }
    }
    out
}

#[test]
fn reproduce_check_passes_and_writes_a_complete_report() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("rep");
    let o = hydroservo(&["reproduce", "--check", "--out", out.to_str().unwrap(), "--jobs", "2"]);
    assert!(o.status.success(), "{}\n{}", stdout(&o), stderr(&o));
    let table = stdout(&o);
    assert!(table.contains("16 of 16 claims hold"), "{table}");

    // claims.json lists every claim of model.md section 7, per cylinder.
    let claims: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("claims.json")).unwrap()).unwrap();
    let list = claims["claims"].as_array().unwrap();
    let ids: BTreeSet<&str> = list.iter().map(|c| c["id"].as_str().unwrap()).collect();
    for claim in ["1a", "1b", "2", "3", "4a", "4b", "5", "6"] {
        for axis in ["hss1", "hss2"] {
            assert!(ids.contains(format!("{claim}-{axis}").as_str()), "claim {claim}-{axis} missing");
        }
    }
    for c in list {
        for key in ["paper", "measured", "threshold", "pass"] {
            assert!(!c[key].is_null(), "{key} missing in {c}");
        }
        assert!(c["pass"].as_bool().unwrap(), "{c}");
    }

    // Per scenario: outputs and the error figure.
    for id in ["fig2-flpc-sim", "fig3-flsc-sim", "fig4-flsc-lab", "fig6-aflsc-sim", "fig7-aflsc-lab", "linear-sim"] {
        let d = out.join(id);
        for f in ["trajectory.csv", "metrics.json", "scenario.toml"] {
            assert!(d.join(f).is_file(), "{id}/{f} missing");
        }
        png_ok(&d.join("error.png"));
        svg_ok(&d.join("error.svg"));
    }
    for stem in ["compare-errors", "aflsc-estimates", "lab-valve"] {
        png_ok(&out.join(format!("{stem}.png")));
        svg_ok(&out.join(format!("{stem}.svg")));
    }

    // trajectory.csv keeps every 25th sample of a 5 kHz run; the metrics
    // count every sample.
    let (_, rows) = read_csv(&out.join("fig3-flsc-sim/trajectory.csv"));
    let metrics: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("fig3-flsc-sim/metrics.json")).unwrap()).unwrap();
    assert_eq!(metrics["samples"].as_u64(), Some(60_001));
    assert_eq!(rows.len(), 2401);
    assert!((rows[1][0] - 0.005).abs() < 1e-12, "second row at t = 5 ms");
    let total: u64 = walk(&out).iter().map(|p| std::fs::metadata(p).unwrap().len()).sum();
    assert!(total <= 20_000_000, "reproduce wrote {total} bytes");

    // The report is self-contained and links only files that exist.
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(
        html.contains("Claims") && html.contains("Errata") && html.contains("Parameters") && html.contains("Metrics")
    );
    // Scripts are inline (the charts' library and glue), and the page names no
    // address it could fetch.
    assert!(!html.contains("https://") && !html.contains("<script src"));
    // The only http:// is the SVG namespace of the inline drawings.
    assert_eq!(html.matches("http://").count(), html.matches("xmlns=\"http://www.w3.org/2000/svg\"").count());
    assert!(html.contains("<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">"));
    assert!(html.contains("@media print") && html.contains("<thead>"));
    assert_eq!(html.matches("<table").count(), html.matches("<div class=\"scroll\"><table").count());
    // The verdict strip holds every claim × cylinder; claim 3 holds as
    // specified but deviates from the paper's "order of magnitude".
    let strip = &html[html.find("<div id=\"verdict\">").unwrap()..html.find("id=\"contents\"").unwrap()];
    assert_eq!(strip.matches("<td class=").count(), 20, "{strip}");
    assert_eq!(strip.matches("<td class=\"amber\"").count(), 2, "claim 3 on both cylinders: {strip}");
    assert!(strip.contains("<td class=\"thin\""), "claim 4a on HSS 1 is thin");
    for w in [
        "1.0 % to spare",
        "<b>366×</b>",
        "<b>193×</b>",
        "rad/s",
        "RK4, 2 steps per sample",
        "Heun, 1 step per sample",
        "SSPRK3, 1 step per sample",
    ] {
        assert!(html.contains(w), "the report lacks {w:?}");
    }
    let linked = links(&html);
    assert!(linked.len() > 20, "{linked:?}");
    for l in &linked {
        match l.strip_prefix('#') {
            Some(id) => assert!(html.contains(&format!("id=\"{id}\"")), "report.html links #{id}, which it lacks"),
            None => assert!(out.join(l).is_file(), "report.html links {l}, which does not exist"),
        }
    }
    assert!(linked.iter().any(|l| l.ends_with(".phone.png")), "phone figures are linked");
    // No temporary file is left behind.
    let stray: Vec<_> = walk(&out).into_iter().filter(|p| p.contains(".partial-")).collect();
    assert!(stray.is_empty(), "{stray:?}");
}

fn walk(dir: &Path) -> Vec<String> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            out.extend(walk(&p));
        } else {
            out.push(p.display().to_string());
        }
    }
    out
}

#[test]
fn bad_reproduce_arguments_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let o = hydroservo(&["reproduce", "--jobs", "0", "--out", dir.path().join("x").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--jobs"), "{}", stderr(&o));
    let file = dir.path().join("file");
    std::fs::write(&file, "keep").unwrap();
    let o = hydroservo(&["reproduce", "--out", file.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("exists and is not a directory"), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "keep");
}

#[test]
fn reproduce_is_deterministic() {
    let dir = tempfile::tempdir().unwrap();
    let mut outputs = Vec::new();
    for (name, jobs) in [("a", "1"), ("b", "2")] {
        let out = dir.path().join(name);
        let o = hydroservo(&["reproduce", "--quiet", "--jobs", jobs, "--out", out.to_str().unwrap()]);
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(stdout(&o).is_empty(), "--quiet prints nothing");
        outputs.push(out);
    }
    for f in ["claims.json", "fig7-aflsc-lab/trajectory.csv", "fig4-flsc-lab/metrics.json", "claim-4a.png"] {
        let (a, b) = (std::fs::read(outputs[0].join(f)).unwrap(), std::fs::read(outputs[1].join(f)).unwrap());
        assert!(a == b, "{f} differs between two runs");
    }
    // The report differs only in its provenance (date, command line).
    let report = |dir: &Path| {
        let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
        let (a, b) = (html.find("<section id=\"provenance\">").unwrap(), html.find("</section>").unwrap());
        format!("{}{}", &html[..a], &html[b..])
    };
    assert!(report(&outputs[0]) == report(&outputs[1]), "report.html differs beyond its provenance");
}
