//! `[integrator]`: how the plant is integrated between samples, and the
//! check that a fixed-step method's step is short enough for the plant's fastest mode.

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
            name: "heun",
            spec: TableSpec {
                path: "integrator",
                defaults: None,
                doc: "Heun's explicit trapezoid, second order, two evaluations per step",
                groups: &[&[Key::integer("substeps", Integers(1, 100_000), Si(10.0), "Heun steps per control sample")]],
            },
            sub: None,
            resolve: |t| Ok(Integrator::Heun { substeps: t.integer("substeps")? as usize }),
        },
        KindSpec {
            name: "ssprk3",
            spec: TableSpec {
                path: "integrator",
                defaults: None,
                doc: "Shu-Osher strong-stability-preserving Runge-Kutta, third order, three evaluations per step",
                groups: &[&[Key::integer(
                    "substeps",
                    Integers(1, 100_000),
                    Si(10.0),
                    "SSPRK3 steps per control sample",
                )]],
            },
            sub: None,
            resolve: |t| Ok(Integrator::Ssprk3 { substeps: t.integer("substeps")? as usize }),
        },
        KindSpec {
            name: "ab3",
            spec: TableSpec {
                path: "integrator",
                defaults: None,
                doc: "third-order Adams-Bashforth, one evaluation per step, started at each sample by two SSPRK3 steps",
                groups: &[&[Key::integer("substeps", Integers(1, 100_000), Si(10.0), "AB3 steps per control sample")]],
            },
            sub: None,
            resolve: |t| Ok(Integrator::Ab3 { substeps: t.integer("substeps")? as usize }),
        },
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

/// Whether a fixed-step method's step is short enough for the plant's
/// fastest mode, checked at mid stroke on the nominal models: a mode too
/// fast for the step diverges in the first samples.
///
/// - RK4 is stable on a mode `lambda` for `|lambda| h` up to 2.8 (2 sqrt(2)
///   on the imaginary axis, 2.79 on the real one); it is held to
///   `|lambda| h < 2.5`.
/// - Heun, SSPRK3 and AB3 have smaller regions, Heun none on the
///   imaginary axis, so a disc says little: each mode's own growth per
///   step at `1.1 lambda h` (see [`Integrator::amplification`]: `|R|`,
///   and for AB3 its recurrence's largest root too) must be at most 1, a
///   tenth of margin on the step.
///
/// The adaptive method needs no check. `axes` are the axes' tables (`hss1`,
/// `axis.boom`), `mass_from` the keys an axis's mass comes from (`AXIS` for
/// the axis's table).
pub fn check_step(
    nominal: &[AxisModel],
    axes: &[String],
    mass_from: &str,
    sample_rate: f64,
    integrator: Integrator,
) -> Res<()> {
    const RK4_STABLE: f64 = 2.5;
    const MARGIN: f64 = 1.1;
    let Some(substeps) = integrator.substeps() else { return Ok(()) };
    for (i, model) in nominal.iter().enumerate() {
        let lin = LinearisedAxis::at(model, 0.5 * model.cylinder.stroke);
        let rate = lin.fastest_rate();
        if !rate.is_finite() {
            return Err(InputError::Message(format!(
                "{}: the plant linearised at mid stroke is not finite: {}; an input is far outside a drive's range",
                axes[i],
                model_inputs(&axes[i], model, mass_from)
            )));
        }
        let modes = lin.eigenvalues();
        let stable = |n: usize| {
            let h = 1.0 / (sample_rate * n as f64);
            match integrator {
                Integrator::Rk4 { .. } => rate * h < RK4_STABLE,
                _ => modes.iter().all(|l| integrator.amplification(l * (MARGIN * h)).is_some_and(|g| g <= 1.0)),
            }
        };
        if stable(substeps) {
            continue;
        }
        let (rule, needed) = match integrator {
            Integrator::Rk4 { .. } => {
                (format!("RK4 needs |lambda| h < {RK4_STABLE}"), (rate / (RK4_STABLE * sample_rate)).ceil() as usize)
            }
            _ => (
                format!(
                    "{} needs {} <= 1 on every mode",
                    integrator.name(),
                    match integrator {
                        Integrator::Ab3 { .. } =>
                            "|R(1.1 lambda h)| (its SSPRK3 start) and the largest root of its recurrence at 1.1 lambda h",
                        _ => "|R(1.1 lambda h)|",
                    }
                ),
                fewest_stable(substeps, &stable),
            ),
        };
        return Err(bad(
            "integrator.substeps",
            substeps,
            format!(
                "at least {needed} for {}'s fastest mode at mid stroke, {} 1/s ({}; {}): \
                 {rule} with h = 1 / (sample_rate substeps); or use method \"dopri5\"",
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
    Ok(())
}

/// The fewest steps per sample above `unstable` that `stable` accepts:
/// doubling, then bisecting (a mode with damping is stable for every step
/// below some length). Capped at the key's largest value.
fn fewest_stable(unstable: usize, stable: &impl Fn(usize) -> bool) -> usize {
    const MOST: usize = 100_000;
    let (mut low, mut high) = (unstable, unstable.max(1));
    while !stable(high) && high < MOST {
        low = high;
        high = (2 * high).min(MOST);
    }
    while high - low > 1 {
        let mid = (low + high) / 2;
        if stable(mid) { high = mid } else { low = mid }
    }
    high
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
