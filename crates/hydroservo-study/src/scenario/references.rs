//! `[axis.NAME.reference]`: the position an axis tracks. `sweep` is the paper's
//! end-to-end cosine; `step` a jump (for linear and PID loops);
//! `smooth-step` a quintic with bounded jerk, for the feedback-linearising
//! laws, which need `x_d'''`; `none` leaves the axis open loop.

use hydroservo::error::short;
use hydroservo::reference;
use hydroservo::time_signal::Signal;

use super::keys::{DefaultValue::*, Key, KindSpec, Kinds, Range::*, TableSpec, si};
use super::table::{Table, bad};
use crate::error::Res;

/// Builds a reference from its table, for a cylinder of `stroke` \[m\]
/// sampled at `sample_rate` \[Hz\].
pub type ReferenceKind = fn(&mut Table, f64, f64) -> Res<Option<Signal>>;

const STEP_KEYS: &[Key] = &[
    Key::number(
        "initial",
        si("m"),
        Depends("in [0, S], the stroke"),
        Computed("0.45 S"),
        "position x_0 before the step",
    ),
    Key::number("final", si("m"), Depends("in [0, S], the stroke"), Computed("0.55 S"), "position x_1 after the step"),
    Key::number("time", si("s"), NonNegative, Si(0.0), "time t_0 of the step"),
];

/// The reference kinds.
pub static REFERENCE_KINDS: Kinds<ReferenceKind> = Kinds {
    choose: Key::text("kind", Text("sweep"), "the reference the axis tracks"),
    what: "reference kind",
    kinds: &[
        KindSpec {
            name: "sweep",
            spec: TableSpec {
                path: "axis.NAME.reference",
                defaults: None,
                doc: "x_d = centre - amplitude cos(2 pi t / period): end to end and back (docs/model.md section 3)",
                groups: &[&[
                    Key::number("centre", si("m"), Depends("in [0, S]"), Computed("S / 2"), "centre x_mid"),
                    Key::number(
                        "amplitude",
                        si("m"),
                        Depends(">= 0, the reference inside [0, S]"),
                        Computed("0.45 S"),
                        "amplitude x_amp",
                    ),
                    Key::number(
                        "period",
                        si("s"),
                        Depends("> 2 / sample_rate"),
                        Si(reference::SWEEP_PERIOD),
                        "period T",
                    ),
                ]],
            },
            sub: None,
            resolve: sweep,
        },
        KindSpec {
            name: "step",
            spec: TableSpec {
                path: "axis.NAME.reference",
                defaults: None,
                doc: "a step from initial to final at time",
                groups: &[STEP_KEYS],
            },
            sub: None,
            resolve: |t, stroke, _| {
                Ok(Some(Signal::Step {
                    initial: in_stroke(t, "initial", 0.45 * stroke, stroke)?,
                    final_value: in_stroke(t, "final", 0.55 * stroke, stroke)?,
                    time: t.number("time")?,
                }))
            },
        },
        KindSpec {
            name: "smooth-step",
            spec: TableSpec {
                path: "axis.NAME.reference",
                defaults: None,
                doc: "the quintic x_0 + (x_1 - x_0)(10 s^3 - 15 s^4 + 6 s^5), s = (t - t_0) / T_r, at rest at both ends",
                groups: &[
                    STEP_KEYS,
                    &[Key::number("rise_time", si("s"), Positive, Si(0.5), "rise time T_r from x_0 to x_1")],
                ],
            },
            sub: None,
            resolve: |t, stroke, _| {
                Ok(Some(Signal::SmoothStep {
                    initial: in_stroke(t, "initial", 0.45 * stroke, stroke)?,
                    final_value: in_stroke(t, "final", 0.55 * stroke, stroke)?,
                    time: t.number("time")?,
                    rise_time: t.number("rise_time")?,
                }))
            },
        },
        KindSpec {
            name: "none",
            spec: TableSpec {
                path: "axis.NAME.reference",
                defaults: None,
                doc: "no reference: the axis runs open loop",
                groups: &[],
            },
            sub: None,
            resolve: |_, _, _| Ok(None),
        },
    ],
};

fn in_stroke(t: &mut Table, name: &str, default: f64, stroke: f64) -> Res<f64> {
    t.number_in(name, default, 0.0, stroke, "m (the stroke)")
}

fn sweep(t: &mut Table, stroke: f64, sample_rate: f64) -> Res<Option<Signal>> {
    let Signal::Cosine { centre, amplitude, period } = Signal::sweep(stroke, reference::SWEEP_PERIOD) else {
        unreachable!("a sweep is a cosine")
    };
    let centre = t.number_in("centre", centre, 0.0, stroke, "m (0 to the cylinder's stroke)")?;
    let amplitude = t.number_unchecked("amplitude", amplitude);
    hydroservo::error::require_non_negative(&t.key_name("amplitude"), amplitude, "m")?;
    let period = t.number_unchecked("period", period);
    hydroservo::error::require_positive(&t.key_name("period"), period, "s")?;
    if period <= 2.0 / sample_rate {
        return Err(bad(
            &t.key_name("period"),
            period,
            format!(
                "> 2 / sample_rate = {} s: a cosine at or above the Nyquist frequency of sample_rate = \
                 {sample_rate} Hz is not seen by the sampled loop",
                short(2.0 / sample_rate)
            ),
        ));
    }
    if centre - amplitude < 0.0 || centre + amplitude > stroke {
        return Err(bad(
            &t.key_name("amplitude"),
            amplitude,
            format!(
                "<= {} m, so that the reference about {} = {} m stays in the stroke [0, {stroke}] m",
                centre.min(stroke - centre),
                t.key_name("centre"),
                short(centre)
            ),
        ));
    }
    Ok(Some(Signal::Cosine { centre, amplitude, period }))
}
