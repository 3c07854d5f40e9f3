//! Fuzz target: any text through the scenario loader (TOML syntax, the
//! kind tables, every range check and every design). It must return a
//! scenario or an error, never panic, overflow or hang; a scenario it
//! accepts must have finite designed quantities.

#![no_main]

use hydroservo::control::ControlLaw;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    if let Ok(s) = hydroservo_study::scenario::from_text(text, "fuzz", "fuzz", std::path::Path::new(".")) {
        for a in &s.axes {
            for p in a.axis.controller.parameters() {
                assert!(p.value.is_finite(), "{}: {} = {} accepted", a.name, p.name, p.value);
            }
        }
    }
});
