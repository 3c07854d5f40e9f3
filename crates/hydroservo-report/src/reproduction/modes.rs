//! The report's hydraulic modes: the reference robot linearised at mid
//! stroke (the library's `analysis`, as `hydroservo analyze` does), its
//! coupled modes and each axis's with the other locked, next to the error
//! poles of each figure's feedback-linearising law.

use std::f64::consts::TAU;
use std::fmt::Write;

use hydroservo::analysis::linear_model::linearise;
use hydroservo::analysis::operating_point::operating_point;
use hydroservo::control::design::{DesignChecks, design_checks};
use hydroservo::control::linearised::LinearisedAxis;
use hydroservo::control::{AxisModel, ControlLaw, Controller};
use hydroservo::plant::{Plant, PlantVisitor};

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
        .map(|i| {
            LinearisedAxis::at(&AxisModel::nominal(robot.actuator(i), robot.nominal_supply(), loads[i]), mid[i])
                .natural_frequency()
        })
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
         the slow coupled mode ({}&nbsp;rad/s) lies below either axis alone. FLSC and AFLSC neglect the pressure \
         dynamics: their error poles must stay well below the slowest mode of the axis as the law models it, alone \
         and over its stroke (<code>control::design::slowest_mode</code>, the rule every run checks).</p>\n<div class=\"scroll\"><table>",
        listed.join(" and "),
        sig(locked[0] / TAU, 3),
        sig(locked[1] / TAU, 3),
        sig(slowest, 3)
    );
    table_head(
        h,
        &[
            "scenario",
            "law",
            "fastest error pole |p| [rad/s]",
            "slowest mode, HSS 1 alone [rad/s]",
            "|p| / slowest mode",
        ],
    );
    h.push_str("<tbody>\n");
    for p in SCENARIOS {
        let Some(s) = r.scenarios.get(p.id) else { continue };
        let controller = &s.axes[0].axis.controller;
        let Some(checks) = s.plant.visit(Checks(controller, s.config.sample_rate)) else { continue };
        let _ = writeln!(
            h,
            "<tr><td>{}</td><td>{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td></tr>",
            esc(p.id),
            esc(controller.name()),
            sig(checks.fastest_pole, 4),
            sig(checks.slowest_mode.natural_frequency, 4),
            sig(checks.fastest_pole / checks.slowest_mode.natural_frequency, 3)
        );
    }
    h.push_str("</tbody></table></div>\n");
}

/// The design checks of HSS 1's law on its nominal model.
struct Checks<'a>(&'a Controller, f64);

impl PlantVisitor for Checks<'_> {
    type Output = Option<DesignChecks>;
    fn visit<P: Plant<N, A>, const N: usize, const A: usize>(self, plant: &P) -> Self::Output {
        design_checks(self.0, &AxisModel::nominal_models(plant)[0], self.1)
    }
}
