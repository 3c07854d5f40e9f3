//! `[integrator]`: how the plant is integrated between samples, and the
//! check that an RK4 step is short enough for the plant's fastest mode.

use hydroservo::control::AxisModel;
use hydroservo::control::linearised::LinearisedAxis;
use hydroservo::error::short;
use hydroservo::sim::integrator::Integrator;

use super::keys::{DefaultValue::*, Key, KindSpec, Kinds, Range::*, TableSpec};
use super::table::{Table, bad};
use crate::error::{InputError, Res};

/// Builds an integrator from its table.
pub type IntegratorKind = fn(&mut Table) -> Res<Integrator>;

/// The integration methods.
pub static INTEGRATOR_KINDS: Kinds<IntegratorKind> = Kinds {
    choose: Key::text("method", Text("rk4"), "the integration method between control samples"),
    what: "integrator method",
    kinds: &[
        KindSpec {
            name: "rk4",
            spec: TableSpec {
                path: "integrator",
                defaults: None,
                doc: "classical Runge-Kutta, a fixed number of steps per sample",
                groups: &[&[Key::integer("substeps", Integers(1, 100_000), Si(10.0), "RK4 steps per control sample")]],
            },
            sub: None,
            resolve: |t| Ok(Integrator::Rk4 { substeps: t.integer("substeps")? as usize }),
        },
        KindSpec {
            name: "dopri5",
            spec: TableSpec {
                path: "integrator",
                defaults: None,
                doc: "adaptive Dormand-Prince 5(4), stepped to land on each sample",
                groups: &[&[Key::number(
                    "rtol",
                    super::keys::si(""),
                    Depends("in [1e-14, 1)"),
                    Si(1e-8),
                    "relative tolerance",
                )]],
            },
            sub: None,
            resolve: |t| {
                let rtol = t.number_unchecked("rtol", 1e-8);
                if !(1e-14..1.0).contains(&rtol) {
                    return Err(bad(&t.key_name("rtol"), rtol, "in [1e-14, 1)"));
                }
                Ok(Integrator::Dopri5 { rtol })
            },
        },
    ],
};

/// RK4 is stable on a mode `lambda` for `|lambda| h` up to 2.8 (2 sqrt(2)
/// on the imaginary axis, 2.79 on the real one): a mode too fast for the
/// step diverges in the first samples. Checked at mid stroke on the nominal
/// models, with a little margin.
/// `axes` are the axes' tables (`hss1`, `axis.boom`), `mass_from` the keys
/// an axis's mass comes from (`AXIS` for the axis's table).
pub fn check_rk4_step(
    nominal: &[AxisModel],
    axes: &[String],
    mass_from: &str,
    sample_rate: f64,
    substeps: usize,
) -> Res<()> {
    const STABLE: f64 = 2.5;
    for (i, model) in nominal.iter().enumerate() {
        let lin = LinearisedAxis::at(model, 0.5 * model.cylinder.stroke);
        let rate = lin.fastest_rate();
        let h = 1.0 / (sample_rate * substeps as f64);
        if !rate.is_finite() {
            return Err(InputError::Message(format!(
                "{}: the plant linearised at mid stroke is not finite: {}; an input is far outside a drive's range",
                axes[i],
                model_inputs(&axes[i], model, mass_from)
            )));
        }
        if rate * h >= STABLE {
            let needed = (rate / (STABLE * sample_rate)).ceil();
            return Err(bad(
                "integrator.substeps",
                substeps,
                format!(
                    "at least {} for {}'s fastest mode at mid stroke, {} 1/s ({}; {}): \
                     RK4 needs |lambda| h < {STABLE} with h = 1 / (sample_rate substeps); or use method \"dopri5\"",
                    short(needed),
                    axes[i],
                    short(rate.round()),
                    match lin.natural_frequency() {
                        0.0 => "real modes: friction over mass".to_string(),
                        w_h => format!("w_h = {} rad/s", short(w_h.round())),
                    },
                    model_inputs(&axes[i], model, mass_from)
                ),
            ));
        }
    }
    Ok(())
}

/// The inputs a mode of axis `i` comes from, with the keys that set them.
fn model_inputs(axis: &str, m: &AxisModel, mass_from: &str) -> String {
    let c = &m.cylinder;
    let key = format!("{axis}.cylinder");
    let mass_from = mass_from.replace("AXIS", axis);
    format!(
        "{key}: area_a = {} m², area_b = {} m², bulk_modulus = {} Pa, viscous_friction = {} N s/m, \
         leakage = {} m³/(s Pa); equivalent mass {} kg (from {mass_from})",
        short(c.area_a),
        short(c.area_b),
        short(c.bulk_modulus),
        short(m.viscous),
        short(c.leakage),
        short(m.mass)
    )
}
