//! `[measurement]`: what the controllers see. `ideal` gives the true
//! signals, acceleration included; `laboratory` the paper's emulated lab
//! (noise, quantisation) with an estimator: the paper's Butterworth chain
//! or a steady-state Kalman filter.

use hydroservo::math::UM;
use hydroservo::sensing::kalman::KinematicKalman;
use hydroservo::sensing::{Estimator, LabSensors, SensorModel};

use super::keys::{DefaultValue::*, IN_BAR, IN_UM, Key, KindSpec, Kinds, Range::*, TableSpec, si};
use super::table::{Table, bad};
use crate::error::{InputError, Res};

/// Default jerk density of the Kalman estimator \[m^2/s^5\]: the middle of
/// the 100-1000 that suits the laboratory's 5 um noise at 1 kHz.
const KALMAN_PROCESS_NOISE: f64 = 300.0;

/// The paper's laboratory value (docs/model.md section 5).
const PAPER_LAB: super::keys::DefaultValue = Computed("the paper's laboratory (docs/model.md section 5)");

/// Builds the sensors of a measurement kind from its table at `sample_rate` \[Hz\].
pub type SensorsKind = fn(&mut Table, f64, Option<&str>) -> Res<SensorModel>;

/// What an estimator kind sets: the estimator, the position and velocity
/// filters' cut-offs \[Hz\] and the default of the pressure filter's \[Hz\].
type EstimatorChoice = (Estimator, f64, f64, f64);

/// Builds an estimator from its keys, at `sample_rate` \[Hz\], with the
/// position noise and resolution \[m\] it weighs.
type EstimatorKind = fn(&mut Table, f64, f64, f64) -> Res<EstimatorChoice>;

/// The laboratory's estimators.
pub static ESTIMATOR_KINDS: Kinds<EstimatorKind> = Kinds {
    choose: Key::text("estimator", Text("butterworth"), "the laboratory's estimator of position and velocity"),
    what: "estimator",
    kinds: &[
        KindSpec {
            name: "butterworth",
            spec: TableSpec {
                path: "measurement",
                defaults: None,
                doc: "the paper's chain: second-order Butterworth filters, velocity from the differentiated position",
                groups: &[&[
                    Key::number(
                        "filter_cutoff_hz",
                        si("Hz"),
                        Depends("in (0, f_s / 2)"),
                        PAPER_LAB,
                        "cut-off of the position (and pressure) filter",
                    ),
                    Key::number(
                        "velocity_filter_cutoff_hz",
                        si("Hz"),
                        Depends("in (0, f_s / 2)"),
                        PAPER_LAB,
                        "cut-off of the filter on the differentiated position",
                    ),
                ]],
            },
            sub: None,
            resolve: butterworth,
        },
        KindSpec {
            name: "kalman",
            spec: TableSpec {
                path: "measurement",
                defaults: None,
                doc: "a steady-state Kalman filter of a constant-acceleration model, which also estimates the acceleration",
                groups: &[&[Key::number(
                    "process_noise",
                    si("m^2/s^5"),
                    Positive,
                    Si(KALMAN_PROCESS_NOISE),
                    "jerk density q of the constant-acceleration model",
                )]],
            },
            sub: None,
            resolve: kalman,
        },
    ],
};

/// The measurement kinds.
pub static MEASUREMENT_KINDS: Kinds<SensorsKind> = Kinds {
    choose: Key::text("kind", Text("ideal"), "the sensors: exact, or the emulated laboratory"),
    what: "measurement kind",
    kinds: &[
        KindSpec {
            name: "ideal",
            spec: TableSpec {
                path: "measurement",
                defaults: None,
                doc: "exact signals, the acceleration included",
                groups: &[],
            },
            sub: None,
            resolve: |_, _, _| Ok(SensorModel::Ideal),
        },
        KindSpec {
            name: "laboratory",
            spec: TableSpec {
                path: "measurement",
                defaults: None,
                doc: "the emulated laboratory: noise, quantisation and an estimator; no acceleration",
                groups: &[&[
                    Key::number("position_noise_um", IN_UM, NonNegative, PAPER_LAB, "position noise, 1 sigma"),
                    Key::number("position_resolution_um", IN_UM, NonNegative, PAPER_LAB, "position quantisation step"),
                    Key::number("pressure_noise_bar", IN_BAR, NonNegative, PAPER_LAB, "pressure noise, 1 sigma"),
                    Key::number(
                        "pressure_filter_cutoff_hz",
                        si("Hz"),
                        Depends("0 (raw pressures) or in (0, f_s / 2)"),
                        Computed("filter_cutoff_hz with the Butterworth chain, 0 with the Kalman filter"),
                        "cut-off of the pressure filter",
                    ),
                ]],
            },
            sub: Some(&ESTIMATOR_KINDS),
            resolve: laboratory,
        },
    ],
};

/// `v` \[Hz\] if it lies in (0, Nyquist) of `sample_rate`.
fn cutoff(key: &str, v: f64, sample_rate: f64) -> Res<f64> {
    let nyquist = 0.5 * sample_rate;
    if v.is_finite() && v > 0.0 && v < nyquist {
        Ok(v)
    } else {
        Err(bad(key, v, format!("in (0, {nyquist}) Hz, below the Nyquist frequency of sample_rate = {sample_rate} Hz")))
    }
}

fn butterworth(t: &mut Table, sample_rate: f64, _noise: f64, _resolution: f64) -> Res<EstimatorChoice> {
    let d = LabSensors::paper();
    let f = t.number_unchecked("filter_cutoff_hz", d.filter_cutoff);
    let f = cutoff(&t.key_name("filter_cutoff_hz"), f, sample_rate)?;
    let v = t.number_unchecked("velocity_filter_cutoff_hz", d.velocity_filter_cutoff);
    let v = cutoff(&t.key_name("velocity_filter_cutoff_hz"), v, sample_rate)?;
    Ok((Estimator::Butterworth, f, v, f))
}

fn kalman(t: &mut Table, _sample_rate: f64, noise: f64, resolution: f64) -> Res<EstimatorChoice> {
    let d = LabSensors::paper();
    let q = t.number("process_noise")?;
    if noise == 0.0 && resolution == 0.0 {
        return Err(InputError::Message(format!(
            "{}.estimator = \"kalman\" needs a noisy or quantised position (position_noise_um or position_resolution_um > 0) to weigh",
            t.path()
        )));
    }
    Ok((Estimator::Kalman { process_noise: q }, d.filter_cutoff, d.velocity_filter_cutoff, 0.0))
}

fn laboratory(t: &mut Table, sample_rate: f64, estimator: Option<&str>) -> Res<SensorModel> {
    let d = LabSensors::paper();
    let position_noise = t.number_or("position_noise_um", d.position_noise)?;
    let position_resolution = t.number_or("position_resolution_um", d.position_resolution)?;
    let pressure_noise = t.number_or("pressure_noise_bar", d.pressure_noise)?;
    let kind =
        ESTIMATOR_KINDS.get(estimator.unwrap_or("butterworth")).expect("the estimator was chosen from its registry");
    let (estimator, filter_cutoff, velocity_filter_cutoff, default_pressure_cutoff) =
        (kind.resolve)(t, sample_rate, position_noise, position_resolution)?;
    let pressure_cutoff = t.number_unchecked("pressure_filter_cutoff_hz", default_pressure_cutoff);
    let pressure_filter_cutoff = if pressure_cutoff == 0.0 {
        0.0
    } else {
        cutoff(&t.key_name("pressure_filter_cutoff_hz"), pressure_cutoff, sample_rate)?
    };
    let lab = LabSensors {
        position_noise,
        position_resolution,
        pressure_noise,
        filter_cutoff,
        velocity_filter_cutoff,
        pressure_filter_cutoff,
        estimator,
    };
    // The run designs the Kalman gain before its first sample; designed
    // here too, a process noise whose gain never settles is bad input,
    // refused before anything is written.
    if let Estimator::Kalman { process_noise } = lab.estimator
        && KinematicKalman::steady_state(process_noise, lab.position_variance(), 1.0 / sample_rate).is_err()
    {
        return Err(t.bad(
            "process_noise",
            process_noise,
            format!(
                "a value for which the Kalman gain converges with {} = {}, {} = {} and sample_rate = {sample_rate} Hz \
                 (the Riccati recursion did not settle)",
                t.key_name("position_noise_um"),
                t.shown("position_noise_um", position_noise / UM),
                t.key_name("position_resolution_um"),
                t.shown("position_resolution_um", position_resolution / UM),
            ),
        ));
    }
    Ok(SensorModel::Laboratory(lab))
}
