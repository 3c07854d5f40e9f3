//! Fuzz target: any text as a sweep file, parsed and planned up front on
//! a built-in base scenario (every varied key set at its distribution's
//! bounds and built), then sample 0 drawn and built. It must give a plan
//! or an error, never panic, overflow or hang. A base named by file is
//! skipped: the fuzzer would otherwise read whatever path it spells.

#![no_main]

use std::path::Path;

use hydroservo_study::sweep::{draw, plan, spec};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let dir = Path::new(".");
    match spec::parse(text, "fuzz", "fuzz", dir) {
        Ok(s) if matches!(s.base, spec::Base::Preset(_)) => {}
        _ => return,
    }
    let Ok(p) = plan::prepare(text, "fuzz", "fuzz", dir) else { return };
    assert!(p.spec.total() >= 1, "a plan without samples");
    let d = draw::draw(&p.spec, 0);
    assert_eq!(d.values.len(), p.spec.vary.len());
    if let Ok(sample) = p.sample_text(&d) {
        let _ = hydroservo_study::scenario::from_text(&sample, "sample 0", &p.base_name, &p.base_dir);
    }
});
