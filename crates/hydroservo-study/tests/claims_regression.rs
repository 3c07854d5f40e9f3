//! The paper's claims measure what they measured before the plant learned
//! unequal areas, lap and springs: every paper preset runs with `alpha = 1`
//! and zero lap, and those must give today's numbers.
//!
//! The values are `claims.json`'s `measured` [mm] as the reproduction first
//! computed them; a change beyond 1e-9 relative is a change of the physics
//! or the controllers and must be explained, not re-pinned.

use std::collections::BTreeMap;

use hydroservo_study::paper::SCENARIOS;
use hydroservo_study::paper::claims;
use hydroservo_study::run::run;
use hydroservo_study::scenario::load_preset;

const MEASURED_MM: [(&str, f64); 16] = [
    ("1a-hss1", 0.004079978196898954),
    ("1a-hss2", 0.006602497095410952),
    ("1b-hss1", 0.0619287205840275),
    ("1b-hss2", 0.0757177675916789),
    ("2-hss1", 0.046259267793504436),
    ("2-hss2", 0.10383432161009312),
    ("3-hss1", 5.134663063595561),
    ("3-hss2", 5.403959099788953),
    ("4a-hss1", 0.49495115911141196),
    ("4a-hss2", 0.2532432479791097),
    ("4b-hss1", 0.359897644043486),
    ("4b-hss2", 0.2946683089468741),
    ("5-hss1", 0.006380318623172842),
    ("5-hss2", 0.015585085991359193),
    ("6-hss1", 2.6732851177838426),
    ("6-hss2", 1.2395816869376435),
];

#[test]
fn the_paper_presets_give_the_pinned_claims() {
    let runs: BTreeMap<String, _> =
        SCENARIOS.iter().map(|p| (p.id.to_string(), run(&load_preset(p.id).unwrap()).unwrap())).collect();
    let claims = claims::evaluate(&runs).unwrap();
    assert_eq!(claims.len(), MEASURED_MM.len());
    for (id, pinned) in MEASURED_MM {
        let c = claims.iter().find(|c| c.id == id).unwrap();
        let rel = (c.measured - pinned).abs() / pinned;
        assert!(rel <= 1e-9, "{id}: {} mm, pinned {pinned} mm ({rel:e} relative)", c.measured);
    }
}
