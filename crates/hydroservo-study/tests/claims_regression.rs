//! The paper's claims measure what they measured before the plant learned
//! unequal areas, lap and springs: every paper preset runs with `alpha = 1`
//! and zero lap, and those must give today's numbers.
//!
//! The values are `claims.json`'s `measured` [mm] as the reproduction first
//! computed them; a change beyond 1e-9 relative is a change of the physics
//! or the controllers and must be explained, not re-pinned. The earlier
//! cavitation model (`cavitation = "soft"`) still gives them all, with the
//! integrators they were computed with; with the deficit model, the
//! default, the claims of the laboratory runs move, whose chambers reach
//! the floor (docs/model.md section 11). fig3-flsc-sim and fig6-aflsc-sim
//! now take one Heun step per sample and linear-sim one SSPRK3 step, where
//! they took two RK4 steps: the cheapest within 1 um and 0.01 bar of RK4
//! with ten times the steps. Their claims moved by at most 7e-5 relative,
//! and must stay within 1e-4 of the RK4 values.

use std::collections::BTreeMap;

use hydroservo_study::paper::SCENARIOS;
use hydroservo_study::paper::claims;
use hydroservo_study::run::run;
use hydroservo_study::scenario::{from_text, load_preset, to_toml};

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

/// What the deficit model moves, [mm]: the laboratory runs, whose chambers
/// reach the floor. Every other claim keeps its value above.
const MOVED_BY_THE_DEFICIT_MM: [(&str, f64); 6] = [
    ("3-hss1", 16.94325227600112),
    ("3-hss2", 20.032194048118637),
    ("4a-hss1", 0.49494986724274437),
    ("4a-hss2", 0.2532958741769259),
    ("4b-hss1", 0.3599043021593754),
    ("4b-hss2", 0.29474961360956226),
];

/// What the cheaper integrators moved, [mm], within 1e-4 of the values
/// above.
const MOVED_BY_THE_INTEGRATORS_MM: [(&str, f64); 6] = [
    ("2-hss1", 0.046260817875918556),
    ("2-hss2", 0.10383234235520378),
    ("5-hss1", 0.006379874152765548),
    ("5-hss2", 0.015584762145835868),
    ("6-hss1", 2.6732851184309796),
    ("6-hss2", 1.2395816873992105),
];

/// The presets whose integrator changed, and the RK4 they had.
const RK4_BEFORE: [(&str, i64); 3] = [("fig3-flsc-sim", 2), ("fig6-aflsc-sim", 2), ("linear-sim", 2)];

/// The preset `id` with every chamber on the earlier cavitation model and
/// the integrator its claims were first computed with.
fn with_soft_cavitation(id: &str) -> hydroservo_study::scenario::Scenario {
    let mut resolved = load_preset(id).unwrap().resolved;
    for axis in ["hss1", "hss2"] {
        let cylinder = resolved.get_mut(axis).and_then(|a| a.get_mut("cylinder")).and_then(|c| c.as_table_mut());
        cylinder.unwrap().insert("cavitation".into(), "soft".into());
    }
    if let Some(&(_, substeps)) = RK4_BEFORE.iter().find(|(p, _)| *p == id) {
        let mut rk4 = toml::Table::new();
        rk4.insert("method".into(), "rk4".into());
        rk4.insert("substeps".into(), substeps.into());
        resolved.insert("integrator".into(), rk4.into());
    }
    from_text(&to_toml(&resolved), id, id, std::path::Path::new(".")).unwrap()
}

fn check(runs: &BTreeMap<String, hydroservo_study::run::RunOutput>, pinned: &[(&str, f64)]) {
    let claims = claims::evaluate(runs).unwrap();
    assert_eq!(claims.len(), MEASURED_MM.len());
    for &(id, value) in pinned {
        let c = claims.iter().find(|c| c.id == id).unwrap();
        let rel = (c.measured - value).abs() / value;
        assert!(rel <= 1e-9, "{id}: {} mm, pinned {value} mm ({rel:e} relative)", c.measured);
    }
}

#[test]
fn the_earlier_cavitation_model_gives_the_pinned_claims() {
    let runs = SCENARIOS.iter().map(|p| (p.id.to_string(), run(&with_soft_cavitation(p.id)).unwrap())).collect();
    check(&runs, &MEASURED_MM);
}

#[test]
fn the_paper_presets_give_the_pinned_claims() {
    let runs = SCENARIOS.iter().map(|p| (p.id.to_string(), run(&load_preset(p.id).unwrap()).unwrap())).collect();
    let moved =
        |id: &str| MOVED_BY_THE_DEFICIT_MM.iter().chain(&MOVED_BY_THE_INTEGRATORS_MM).copied().find(|m| m.0 == id);
    let pinned: Vec<(&str, f64)> = MEASURED_MM.iter().map(|&(id, v)| moved(id).unwrap_or((id, v))).collect();
    check(&runs, &pinned);
    for (id, now) in MOVED_BY_THE_INTEGRATORS_MM {
        let before = MEASURED_MM.iter().find(|m| m.0 == id).unwrap().1;
        let rel = (now - before).abs() / before;
        assert!(rel <= 1e-4, "{id}: {now} mm against {before} mm with RK4, {rel:e} relative");
    }
}
