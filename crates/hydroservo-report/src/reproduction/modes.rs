//! The report's hydraulic modes: the reference robot linearised at mid
//! stroke (the library's `analysis`, as `hydroservo analyze` does), its
//! coupled modes and each axis's with the other locked, next to the error
//! poles of each figure's feedback-linearising law.

use std::f64::consts::TAU;
use std::fmt::Write;

use hydroservo::analysis::linear_model::linearise;
use hydroservo::analysis::operating_point::operating_point;
use hydroservo::control::linearised::LinearisedAxis;
use hydroservo::control::poles::roots;
use hydroservo::control::{AxisModel, Controller};
use hydroservo::plant::Plant;

use hydroservo_study::paper::SCENARIOS;

use super::inputs::Inputs;
use crate::format::{esc, sig};
use crate::html::table_head;

/// Writes the section; nothing when the reference robot is not among the runs.
pub fn section(h: &mut String, r: &Inputs) {
    let Some(robot) = r.scenarios.get("fig3-flsc-sim").and_then(|s| s.plant.robot()) else { return };
    let mid = robot.mid_stroke();
    let Ok(op) = operating_point(robot, &mid) else { return };
    let modes = linearise(robot, &op).modes();
    let loads = robot.axis_loads(0.0, &mid);
    let locked: Vec<f64> = (0..2)
        .map(|i| LinearisedAxis::at(&AxisModel::nominal(robot.actuator(i), loads[i]), mid[i]).natural_frequency())
        .collect();
    let slowest = modes.first().map_or(f64::INFINITY, |m| m.natural_frequency);
    let listed: Vec<String> = modes
        .iter()
        .map(|m| format!("{}&nbsp;Hz (&zeta; {})", sig(m.natural_frequency / TAU, 3), sig(m.damping, 2)))
        .collect();
    let _ = writeln!(
        h,
        "<h2 id=\"modes\">Hydraulic modes and the error poles</h2>\n<p>The reference robot linearised at rest at mid \
         stroke with its 20&nbsp;kg payload (<code>hydroservo analyze</code>): coupled modes {}; each axis alone, the \
         other locked, {}&nbsp;Hz (HSS&nbsp;1) and {}&nbsp;Hz (HSS&nbsp;2). The arm's mass matrix couples the axes, so \
         the slow coupled mode lies below either axis alone. FLSC and AFLSC neglect the pressure dynamics: their error \
         poles must stay well below the slowest mode, {}&nbsp;rad/s.</p>\n<div class=\"scroll\"><table>",
        listed.join(" and "),
        sig(locked[0] / TAU, 3),
        sig(locked[1] / TAU, 3),
        sig(slowest, 3)
    );
    table_head(h, &["scenario", "law", "fastest error pole |p| [rad/s]", "|p| / slowest mode"]);
    h.push_str("<tbody>\n");
    for p in SCENARIOS {
        let Some(s) = r.scenarios.get(p.id) else { continue };
        let gains = match &s.axes[0].axis.controller {
            Controller::Flpc(f) => f.gains.to_vec(),
            Controller::Flsc(f) => f.law.gains.to_vec(),
            Controller::Aflsc(f) => f.law.gains.to_vec(),
            _ => continue,
        };
        let fastest = roots(&gains).iter().map(|z| z.norm()).fold(0.0, f64::max);
        let law = hydroservo::control::ControlLaw::name(&s.axes[0].axis.controller);
        let _ = writeln!(
            h,
            "<tr><td>{}</td><td>{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td></tr>",
            esc(p.id),
            esc(law),
            sig(fastest, 4),
            sig(fastest / slowest, 3)
        );
    }
    h.push_str("</tbody></table></div>\n");
}
