//! The report's parameter sections: the reference robot, the emulated
//! laboratory, each run's solver, step and hydraulic natural frequencies,
//! and the controllers' gains and estimates, in engineering form with units.

use std::collections::BTreeMap;
use std::f64::consts::TAU;
use std::fmt::Write;

use hydroservo::control::AxisModel;
use hydroservo::control::linearised::LinearisedAxis;
use hydroservo::math::BAR;
use hydroservo::plant::{Plant, PlantVisitor};
use hydroservo::sensing::SensorModel;
use hydroservo::sim::integrator::Integrator;

use hydroservo_study::paper::SCENARIOS;
use hydroservo_study::run::RunOutput;
use hydroservo_study::scenario::Scenario;
use hydroservo_study::scenario::hydraulics::{CYLINDER, MOUNT, SUPPLY, VALVE};
use hydroservo_study::scenario::keys::{Key, TableSpec};

use crate::format::{esc, quantity, sig, symbol};
use crate::html::{Links, table_head};

fn row(h: &mut String, name: &str, values: &[String]) {
    let _ = write!(h, "<tr><th scope=\"row\">{name}</th>");
    for v in values {
        let _ = write!(h, "<td class=\"n\">{v}</td>");
    }
    h.push_str("</tr>\n");
}

/// A resolved value of a declared key in the file's unit, typeset with it.
fn value(v: &toml::Value, key: &Key) -> String {
    match v {
        toml::Value::Float(x) => quantity("", *x, key.unit.0),
        toml::Value::Integer(n) => quantity("", *n as f64, key.unit.0),
        other => esc(other.to_string().trim_matches('"')),
    }
}

/// The rows of table `spec`, one per declared key the resolved scenario
/// holds for either axis: the key's label and unit from its declaration,
/// each axis's value from `tables`.
fn declared_rows(h: &mut String, spec: &TableSpec, tables: &[Option<&toml::Table>]) {
    for key in spec.keys().filter(|k| !k.is_table()) {
        let values: Vec<Option<&toml::Value>> = tables.iter().map(|t| t.and_then(|t| t.get(key.name))).collect();
        if values.iter().all(Option::is_none) {
            continue;
        }
        let cells: Vec<String> = values.iter().map(|v| v.map_or("&ndash;".into(), |v| value(v, key))).collect();
        row(h, &format!("{} <code>{}</code>", esc(key.label()), key.name), &cells);
    }
}

/// The table at `path` (dotted) of the resolved scenario.
fn resolved<'a>(s: &'a Scenario, path: &str) -> Option<&'a toml::Table> {
    let mut parts = path.split('.');
    let mut t = s.resolved.get(parts.next()?)?.as_table()?;
    for p in parts {
        t = t.get(p)?.as_table()?;
    }
    Some(t)
}

/// The reference robot's parameters (from a simulation scenario's plant):
/// every key of the cylinder, valve, mount and supply tables, as the
/// scenario reference declares them, then what follows from them.
pub fn robot(h: &mut String, s: &Scenario) {
    let Some(r) = s.plant.robot() else { return };
    h.push_str("<h3 id=\"robot-parameters\">Reference robot</h3>\n<div class=\"scroll\"><table>");
    table_head(h, &["", "HSS 1", "HSS 2"]);
    h.push_str("<tbody>\n");
    for (part, spec) in [("cylinder", &CYLINDER), ("valve", &VALVE), ("mount", &MOUNT)] {
        let tables: Vec<_> = ["hss1", "hss2"].iter().map(|a| resolved(s, &format!("{a}.{part}"))).collect();
        declared_rows(h, spec, &tables);
    }
    let plant = resolved(s, "plant");
    let supply = TableSpec { path: "plant", defaults: None, doc: "", groups: &[SUPPLY] };
    declared_rows(h, &supply, &[plant, plant]);
    let per = |f: &dyn Fn(usize) -> String| [f(0), f(1)];
    let q = |v: f64, u: &str| quantity("", v, u);
    let m = r.mechanism.equivalent_masses(r.mechanism.payload.initial_mass, r.mid_stroke());
    row(h, "equivalent mass at mid stroke M<sub>eq</sub>", &per(&|i| q(m[i], "kg")));
    let w = natural_frequencies(s);
    row(
        h,
        "hydraulic natural frequency ω<sub>h</sub> (linearised, mid stroke)",
        &per(&|i| w.get(i).map_or("&ndash;".into(), |w| format!("{} rad/s ({} Hz)", sig(*w, 3), sig(w / TAU, 3)))),
    );
    h.push_str("</tbody></table></div>\n");
    let a = &r.mechanism.arm;
    let _ = writeln!(
        h,
        "<p>Arm: l<sub>1</sub> = {} m, l<sub>2</sub> = {} m, m<sub>1</sub> = {} kg, m<sub>2</sub> = {} kg, lc<sub>1</sub> = {} m, \
         lc<sub>2</sub> = {} m, I<sub>1</sub> = {} kg m², I<sub>2</sub> = {} kg m², g = {} m/s²; tool payload {} kg \
         (fig2-flpc-sim adds 50 kg at t = 6 s). Reference: x<sub>d</sub> = S/2 − 0.45 S cos(2π t / 3 s). \
         ω<sub>h</sub> is <code>LinearisedAxis::natural_frequency</code> of each axis's nominal controller model \
         (<code>AxisModel::nominal_models</code>) at mid stroke: the linearised value, √(β (1/V<sub>A</sub> + 1/V<sub>B</sub>) \
         (A<sub>p</sub>² + B<sub>t</sub> C<sub>L</sub>) / M<sub>eq</sub>).</p>",
        sig(a.l1, 4),
        sig(a.l2, 4),
        sig(a.m1, 4),
        sig(a.m2, 4),
        sig(a.lc1, 4),
        sig(a.lc2, 4),
        sig(a.i1, 4),
        sig(a.i2, 4),
        sig(a.gravity, 4),
        sig(r.mechanism.payload.initial_mass, 4)
    );
}

/// ω_h \[rad/s\] of each axis's nominal model at mid stroke.
pub fn natural_frequencies(s: &Scenario) -> Vec<f64> {
    struct Nominal;
    impl PlantVisitor for Nominal {
        type Output = Vec<f64>;
        fn visit<P: Plant<N, A>, const N: usize, const A: usize>(self, plant: &P) -> Vec<f64> {
            let mid = plant.mid_stroke();
            AxisModel::nominal_models(plant)
                .iter()
                .zip(mid)
                .map(|(m, x)| LinearisedAxis::at(m, x).natural_frequency())
                .collect()
        }
    }
    s.plant.visit(Nominal)
}

/// The emulated laboratory (from a laboratory scenario).
pub fn laboratory(h: &mut String, s: &Scenario) {
    let act = s.plant.actuator(0);
    let spool = act.valve.params.spool.map_or("none".to_string(), |sp| {
        format!("{} Hz, damping {}", sig(sp.natural_frequency / TAU, 3), sig(sp.damping, 3))
    });
    let sensors = match &s.sensors {
        SensorModel::Laboratory(l) => format!(
            "position noise {} µm (1σ), quantisation {} µm, pressure noise {} bar, second-order Butterworth filters at {} Hz \
             (position, pressures) and {} Hz (velocity, from the differentiated filtered position), no acceleration",
            sig(l.position_noise * 1e6, 3),
            sig(l.position_resolution * 1e6, 3),
            sig(l.pressure_noise / BAR, 3),
            sig(l.filter_cutoff, 4),
            sig(l.velocity_filter_cutoff, 4)
        ),
        SensorModel::Ideal => "ideal".into(),
    };
    let _ = writeln!(
        h,
        "<h3 id=\"laboratory\">Emulated laboratory</h3>\n<p>Sample rate {} Hz. Sensors: {}. Plant: true bulk modulus {} \
         (the controllers assume 1 × 10⁹ Pa), Coulomb friction {}, spool dynamics {}.</p>",
        sig(s.config.sample_rate, 4),
        esc(&sensors),
        quantity("", act.cylinder.bulk_modulus, "Pa"),
        quantity("", act.friction.coulomb, "N"),
        esc(&spool)
    );
}

/// Solver, step, sample rate and ω_h of every run.
pub fn solvers(h: &mut String, scenarios: &BTreeMap<String, Scenario>) {
    h.push_str("<h3 id=\"solver\">Solver and step</h3>\n<div class=\"scroll\"><table>");
    table_head(
        h,
        &[
            "scenario",
            "sample rate",
            "integrator",
            "step",
            "ω<sub>h</sub> HSS 1",
            "ω<sub>h</sub> HSS 2",
            "ω<sub>h</sub> h (HSS 1)",
        ],
    );
    h.push_str("<tbody>\n");
    for id in SCENARIOS.map(|p| p.id) {
        let Some(s) = scenarios.get(id) else { continue };
        let fs = s.config.sample_rate;
        let (method, step) = match (s.config.integrator, s.config.integrator.substeps()) {
            (Integrator::Dopri5 { rtol }, _) => (format!("Dormand–Prince 5(4), rtol {}", sig(rtol, 2)), None),
            (fixed, substeps) => {
                let substeps = substeps.unwrap_or(1);
                let name = match fixed {
                    Integrator::Heun { .. } => "Heun",
                    Integrator::Ssprk3 { .. } => "SSPRK3",
                    Integrator::Ab3 { .. } => "AB3",
                    _ => "RK4",
                };
                let steps = if substeps == 1 { "1 step".to_string() } else { format!("{substeps} steps") };
                (format!("{name}, {steps} per sample"), Some(1.0 / (fs * substeps as f64)))
            }
        };
        let w = natural_frequencies(s);
        let wh = |i: usize| w.get(i).map_or("&ndash;".into(), |w| format!("{} rad/s", sig(*w, 3)));
        let _ = writeln!(
            h,
            "<tr><td>{id}</td><td class=\"n\">{} Hz</td><td>{method}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td></tr>",
            sig(fs, 4),
            step.map_or("adaptive".into(), |h| format!("{} µs", sig(h * 1e6, 3))),
            wh(0),
            wh(1),
            step.zip(w.first()).map_or("&ndash;".into(), |(h, w)| sig(h * w, 2)),
        );
    }
    h.push_str(
        "</tbody></table></div>\n<p class=\"note\">ω<sub>h</sub> h is the hydraulic mode's phase advance per \
                integration step; a fixed-step method is accurate for it well below 1 (the stability limits on an \
                undamped mode: RK4 2.8, SSPRK3 1.7; Heun has none, and is held to each mode's own damping).</p>\n",
    );
}

/// Each controller's designed gains and estimates.
pub fn gains(
    h: &mut String,
    scenarios: &BTreeMap<String, Scenario>,
    runs: &BTreeMap<String, RunOutput>,
    links: &Links,
) {
    h.push_str("<h3 id=\"gains\">Gains and estimates</h3>\n<div class=\"scroll\"><table>");
    table_head(h, &["scenario", "cylinder", "controller", "parameters"]);
    h.push_str("<tbody>\n");
    for id in SCENARIOS.map(|p| p.id) {
        let (Some(s), Some(run)) = (scenarios.get(id), runs.get(id)) else { continue };
        for (i, a) in run.metrics.axes.iter().enumerate() {
            let params: Vec<String> = a
                .derived
                .iter()
                .map(|d| {
                    format!(
                        "<span class=\"nowrap\">{} = {}</span>",
                        symbol(&d.name),
                        quantity(&d.name, d.value, &d.unit)
                    )
                })
                .collect();
            let _ = writeln!(
                h,
                "<tr><td>{}<br><small>{}</small></td><td class=\"nowrap\">HSS {}</td><td>{}</td><td>{}</td></tr>",
                links.file(&format!("{id}/scenario.toml"), id),
                esc(&s.description),
                i + 1,
                esc(&a.controller),
                params.join("<br>")
            );
        }
    }
    h.push_str("</tbody></table></div>\n");
}
