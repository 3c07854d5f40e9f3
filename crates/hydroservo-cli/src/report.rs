//! `report.html`: one self-contained page (inline style, no scripts, no
//! network) with the claims, the metrics, the figures (PNG files beside it,
//! SVG linked), the parameters and the errata.

use std::collections::BTreeMap;
use std::f64::consts::TAU;
use std::fmt::Write;

use hydroservo::math::{BAR, LITRE_PER_MINUTE};
use hydroservo::sensing::SensorModel;

use crate::claims::Claim;
use crate::paper::SCENARIOS;
use crate::run::RunOutput;
use crate::scenario::Scenario;

/// A figure of the report: file stem (PNG and SVG beside the report) and caption.
#[derive(Debug, Clone)]
pub struct FigureRef {
    pub stem: String,
    pub caption: String,
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

fn mm(v: Option<f64>) -> String {
    v.map_or_else(|| "&ndash;".into(), |x| format!("{x:.4}"))
}

const STYLE: &str = "body{font-family:sans-serif;max-width:1200px;margin:2em auto;padding:0 1em;color:#222}\
table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #ccc;padding:.3em .6em;text-align:left}\
td.n{text-align:right;font-variant-numeric:tabular-nums}th{background:#f3f3f3}\
.pass{color:#17662c;font-weight:bold}.fail{color:#b00020;font-weight:bold}\
figure{margin:1.5em 0}figure img{max-width:100%;border:1px solid #ddd}figcaption{color:#555}\
code{background:#f3f3f3;padding:0 .2em}";

/// Renders the report.
pub fn render(
    scenarios: &BTreeMap<String, Scenario>,
    runs: &BTreeMap<String, RunOutput>,
    claims: &[Claim],
    figures: &[FigureRef],
) -> String {
    let mut h = String::new();
    let passed = claims.iter().filter(|c| c.pass).count();
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>hydroservo: reproduction of the paper</title><style>{STYLE}</style></head><body>\n"
    );
    let _ = write!(
        h,
        "<h1>Feedback linearisation applied on a hydraulic servo system: reproduction</h1>\n\
         <p>Every figure of the paper rerun on the reference robot of <code>docs/model.md</code> by <code>hydroservo reproduce</code>. \
         <b>{passed} of {} claims hold.</b> Each scenario's directory holds its <code>trajectory.csv</code>, \
         <code>metrics.json</code> and the fully resolved <code>scenario.toml</code>, which <code>hydroservo run</code> accepts as is.</p>\n",
        claims.len()
    );

    h.push_str("<h2>Claims</h2>\n<table><tr><th>claim</th><th>the paper</th><th>quantity</th><th>measured [mm]</th><th></th><th>threshold [mm]</th><th>result</th></tr>\n");
    for c in claims {
        let _ = writeln!(
            h,
            "<tr><td>{}</td><td><i>&ldquo;{}&rdquo;</i></td><td>{}</td><td class=\"n\">{:.4}</td><td>{}</td><td class=\"n\">{:.4}<br><small>{}</small></td><td class=\"{}\">{}</td></tr>",
            esc(&c.id),
            esc(&c.paper),
            esc(&c.quantity),
            c.measured,
            esc(&c.comparison),
            c.threshold,
            esc(&c.threshold_from),
            if c.pass { "pass" } else { "fail" },
            if c.pass { "pass" } else { "FAIL" }
        );
    }
    h.push_str("</table>\n");
    h.push_str(
        "<p>Claim 4a is set by the laboratory's position filter: AFLSC drives the <em>measured</em> (filtered) error to a few \
         hundredths of a millimetre, and the second-order 100 Hz Butterworth filter's group delay, about 2.25 ms, then leaves a \
         true error of that delay times the piston speed, about 0.5 mm at HSS 1's peak speed of 0.24 m/s.</p>\n",
    );

    h.push_str("<h2>Metrics</h2>\n<table><tr><th>scenario</th><th>controller</th><th>cylinder</th><th>window</th><th>RMS e [mm]</th><th>max |e| [mm]</th></tr>\n");
    for id in SCENARIOS.map(|p| p.id) {
        let Some(run) = runs.get(id) else { continue };
        for w in &run.metrics.windows {
            for (i, a) in w.axes.iter().enumerate() {
                let _ = writeln!(
                    h,
                    "<tr><td><a href=\"{id}/metrics.json\">{id}</a></td><td>{}</td><td>HSS {}</td><td>{} [{}, {}] s</td><td class=\"n\">{}</td><td class=\"n\">{}</td></tr>",
                    esc(&run.metrics.axes[i].controller),
                    i + 1,
                    esc(&w.name),
                    w.start_s,
                    w.end_s,
                    mm(a.rms_mm),
                    mm(a.max_abs_mm)
                );
            }
        }
    }
    h.push_str("</table>\n");

    h.push_str("<h2>Figures</h2>\n");
    for f in figures {
        let _ = writeln!(
            h,
            "<figure><img src=\"{0}.png\" alt=\"{1}\"><figcaption>{1} (<a href=\"{0}.svg\">SVG</a>)</figcaption></figure>",
            esc(&f.stem),
            esc(&f.caption)
        );
    }

    h.push_str("<h2>Parameters</h2>\n");
    if let Some(s) = scenarios.get("fig3-flsc-sim") {
        parameters(&mut h, s);
    }
    if let Some(s) = scenarios.get("fig4-flsc-lab") {
        laboratory(&mut h, s);
    }
    h.push_str("<h3>Gains and estimates</h3>\n<table><tr><th>scenario</th><th>cylinder</th><th>controller</th><th>parameters</th></tr>\n");
    for id in SCENARIOS.map(|p| p.id) {
        let (Some(s), Some(run)) = (scenarios.get(id), runs.get(id)) else { continue };
        for (i, a) in run.metrics.axes.iter().enumerate() {
            let params: Vec<String> =
                a.derived.iter().map(|d| format!("{} = {:.6e} {}", esc(&d.name), d.value, esc(&d.unit))).collect();
            let _ = writeln!(
                h,
                "<tr><td><a href=\"{id}/scenario.toml\">{id}</a><br><small>{}</small></td><td>HSS {}</td><td>{}</td><td><small>{}</small></td></tr>",
                esc(&s.description),
                i + 1,
                esc(&a.controller),
                params.join("<br>")
            );
        }
    }
    h.push_str("</table>\n");

    h.push_str(ERRATA);
    h.push_str("</body></html>\n");
    h
}

fn row(h: &mut String, name: &str, values: &[String]) {
    let _ = write!(h, "<tr><td>{}</td>", esc(name));
    for v in values {
        let _ = write!(h, "<td class=\"n\">{}</td>", esc(v));
    }
    h.push_str("</tr>\n");
}

fn parameters(h: &mut String, s: &Scenario) {
    let Some(r) = s.plant.robot() else { return };
    h.push_str("<h3>Reference robot</h3>\n<table><tr><th></th><th>HSS 1</th><th>HSS 2</th></tr>\n");
    let per = |f: &dyn Fn(usize) -> String| [f(0), f(1)];
    let j = &r.joints;
    row(h, "piston area A_p [m^2]", &per(&|i| format!("{:e}", j[i].actuator.cylinder.area_a)));
    row(h, "stroke S [m]", &per(&|i| format!("{}", j[i].actuator.cylinder.stroke)));
    row(h, "dead volumes V_A0 = V_B0 [m^3]", &per(&|i| format!("{:e}", j[i].actuator.cylinder.dead_volume_a)));
    row(
        h,
        "mount a, b [m], phi [deg], L_min [m]",
        &per(&|i| {
            let m = &j[i].mount.params;
            format!("{}, {}, {}, {}", m.a, m.b, m.phi.to_degrees(), m.l_min)
        }),
    );
    row(h, "viscous friction B_t [N s/m]", &per(&|i| format!("{}", j[i].actuator.friction.viscous)));
    row(
        h,
        "rated flow Q_N [L/min] at dp_N [bar]",
        &per(&|i| {
            let v = &j[i].actuator.valve.params;
            format!("{} at {}", v.rated_flow / LITRE_PER_MINUTE, v.rated_drop / BAR)
        }),
    );
    row(h, "leakage C_L [m^3/(s Pa)]", &per(&|i| format!("{:e}", j[i].actuator.cylinder.leakage)));
    row(h, "bulk modulus beta [Pa]", &per(&|i| format!("{:e}", j[i].actuator.cylinder.bulk_modulus)));
    row(
        h,
        "supply / tank pressure [bar]",
        &per(&|i| {
            let p = &j[i].actuator.supply;
            format!("{} / {}", p.supply_pressure / BAR, p.tank_pressure / BAR)
        }),
    );
    row(
        h,
        "laminar transition dp_tr [bar]",
        &per(&|i| format!("{}", j[i].actuator.valve.params.transition_pressure / BAR)),
    );
    row(
        h,
        "end stop k [N/m], c [N s/m]",
        &per(&|i| format!("{:e}, {:e}", j[i].actuator.end_stop.stiffness, j[i].actuator.end_stop.damping)),
    );
    let m = r.equivalent_masses(
        r.payload.initial_mass,
        [0.5 * j[0].actuator.cylinder.stroke, 0.5 * j[1].actuator.cylinder.stroke],
    );
    row(h, "equivalent mass at mid stroke M_eq [kg]", &per(&|i| format!("{:.1}", m[i])));
    h.push_str("</table>\n");
    let a = &r.arm;
    let _ = writeln!(
        h,
        "<p>Arm: l1 = {} m, l2 = {} m, m1 = {} kg, m2 = {} kg, lc1 = {} m, lc2 = {} m, I1 = {:.4} kg m^2, I2 = {:.4} kg m^2, g = {} m/s^2; \
         tool payload {} kg (fig2-flpc-sim adds 50 kg at t = 6 s). Reference: x_d = S/2 - 0.45 S cos(2 pi t / 3 s).</p>",
        a.l1, a.l2, a.m1, a.m2, a.lc1, a.lc2, a.i1, a.i2, a.gravity, r.payload.initial_mass
    );
}

fn laboratory(h: &mut String, s: &Scenario) {
    let act = s.plant.actuator(0);
    let spool = act
        .valve
        .params
        .spool
        .map_or("none".to_string(), |sp| format!("{} Hz, damping {}", sp.natural_frequency / TAU, sp.damping));
    let sensors = match &s.sensors {
        SensorModel::Laboratory(l) => format!(
            "position noise {} um (1 sigma), quantisation {} um, pressure noise {} bar, second-order Butterworth filters at {} Hz (position, pressures) and {} Hz (velocity, from the differentiated filtered position), no acceleration",
            l.position_noise * 1e6,
            l.position_resolution * 1e6,
            l.pressure_noise / BAR,
            l.filter_cutoff,
            l.velocity_filter_cutoff
        ),
        SensorModel::Ideal => "ideal".into(),
    };
    let _ = writeln!(
        h,
        "<h3>Emulated laboratory</h3>\n<p>Sample rate {} Hz. Sensors: {}. Plant: true bulk modulus {:e} Pa (the controllers assume 1.0e9 Pa), \
         Coulomb friction {} N, spool dynamics {}.</p>",
        s.config.sample_rate,
        esc(&sensors),
        act.cylinder.bulk_modulus,
        act.friction.coulomb,
        esc(&spool)
    );
}

const ERRATA: &str = "<h2>Errata: where the implementation departs from the paper's printed equations</h2>\n<ol>\n\
<li>Eq. 2: the <i>u</i> &lt; 0 branches of Q_A and Q_B are swapped in the paper; for <i>u</i> &lt; 0 chamber A drains to tank (p_A &minus; p_T) and chamber B fills from supply (p_S &minus; p_B).</li>\n\
<li>Eq. 10 has the wrong sign pattern; Eq. 22's L_f h = &minus;&beta; A_p (1/V_A + 1/V_B)(A_p x_p' + C_L p_L) is the correct one.</li>\n\
<li>Eqs. 15&ndash;17: the pressure-linearised loop is third order, M x''' + B x'' + K = &nu;, so Eq. 17 needs x_d''' (not x_d'') and B^ x_p'' (not B^ x_p'); Eq. 18's left side is e''' + &hellip;</li>\n\
<li>Eqs. 21 and 30: the companion matrix's last row is [&minus;k_p, &minus;k_v, &minus;k_a] ([&minus;k_p, &minus;k_v]) for the state [e, e', e''] ([e, e']).</li>\n\
<li>Eq. 32: the left side is the rate of a^, not a^; it is implemented in integrated form, a^(t) = a^(0) &minus; &gamma; &int; e w dt &minus; &alpha; e w.</li>\n\
</ol>\n";
