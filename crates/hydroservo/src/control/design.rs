//! The design rules of the feedback-linearising laws, checked on the
//! controller's own model of its axis.
//!
//! A law that places its error poles `p` (FLPC, FLSC, AFLSC) assumes what
//! its derivation neglects or cancels stays out of the loop's band:
//!
//! ```text
//! |p|_max < w_h,min            the slowest hydraulic mode of the axis over its stroke
//! |p|_max < 2 pi f_s / 10      a tenth of the sample rate: the sampled law follows its continuous design
//! ```
//!
//! FLSC neglects the pressure dynamics outright; FLPC cancels them, which a
//! model error spoils near the resonance. The slowest mode is the lowest
//! natural frequency of the axis linearised at rest with the valve at null
//! (the other axes locked: what the law's model knows), over
//! [`STROKE_POINTS`] positions from 5 % to 95 % of the stroke. This is the
//! one definition of "slowest mode" for run warnings, `analyze` and the
//! report.

use std::f64::consts::TAU;

use crate::control::linearised::LinearisedAxis;
use crate::control::poles::roots;
use crate::control::{AxisModel, ControlLaw};

/// Positions at which the slowest mode is sought: `k S / 20`, k = 1 to 19.
pub const STROKE_POINTS: usize = 19;

/// Share of the sample rate a pole may reach before the sampled law lags
/// its continuous design: a tenth.
pub const SAMPLE_RATE_SHARE: f64 = 0.1;

/// The slowest hydraulic mode of an axis over its stroke.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlowestMode {
    /// Its natural frequency w_h \[rad/s\].
    pub natural_frequency: f64,
    /// The piston position where it is slowest \[m\].
    pub position: f64,
}

/// The slowest hydraulic mode of `model`'s axis over its stroke.
pub fn slowest_mode(model: &AxisModel) -> SlowestMode {
    let stroke = model.cylinder.stroke;
    (1..=STROKE_POINTS)
        .map(|k| {
            let x = stroke * k as f64 / (STROKE_POINTS + 1) as f64;
            SlowestMode { natural_frequency: LinearisedAxis::at(model, x).natural_frequency(), position: x }
        })
        .fold(SlowestMode { natural_frequency: f64::INFINITY, position: 0.0 }, |a, b| {
            if b.natural_frequency < a.natural_frequency { b } else { a }
        })
}

/// A design rule that a law's poles break.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DesignWarning {
    /// The fastest pole \[rad/s\] lies above the slowest hydraulic mode.
    FasterThanSlowestMode {
        /// |p| of the fastest pole \[rad/s\].
        pole: f64,
        /// The mode it passes.
        mode: SlowestMode,
    },
    /// The fastest pole \[rad/s\] lies above a tenth of the sample rate \[rad/s\].
    FasterThanSampleRate {
        /// |p| of the fastest pole \[rad/s\].
        pole: f64,
        /// 2 pi f_s / 10 \[rad/s\].
        limit: f64,
    },
}

/// A law's error poles against its axis and its sample rate.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignChecks {
    /// The error poles `(re, im)` \[rad/s\], roots of the law's error polynomial.
    pub poles: Vec<(f64, f64)>,
    /// |p| of the fastest \[rad/s\].
    pub fastest_pole: f64,
    /// The axis's slowest hydraulic mode, as the law's model has it.
    pub slowest_mode: SlowestMode,
    /// 2 pi f_s / 10 \[rad/s\].
    pub sample_rate_limit: f64,
    /// The rules the poles break, the mode first.
    pub warnings: Vec<DesignWarning>,
}

/// The design checks of `law` on `model` at `sample_rate` \[Hz\]; `None`
/// for a law that places no error poles.
pub fn design_checks<C: ControlLaw>(law: &C, model: &AxisModel, sample_rate: f64) -> Option<DesignChecks> {
    let gains = law.error_polynomial()?;
    let poles: Vec<(f64, f64)> = roots(&gains).iter().map(|z| (z.re, z.im)).collect();
    let fastest_pole = poles.iter().map(|(re, im)| re.hypot(*im)).fold(0.0, f64::max);
    let slowest = slowest_mode(model);
    let sample_rate_limit = SAMPLE_RATE_SHARE * TAU * sample_rate;
    let mut warnings = Vec::new();
    if fastest_pole > slowest.natural_frequency {
        warnings.push(DesignWarning::FasterThanSlowestMode { pole: fastest_pole, mode: slowest });
    }
    if fastest_pole > sample_rate_limit {
        warnings.push(DesignWarning::FasterThanSampleRate { pole: fastest_pole, limit: sample_rate_limit });
    }
    Some(DesignChecks { poles, fastest_pole, slowest_mode: slowest, sample_rate_limit, warnings })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::flsc::{Flsc, FlscLaw};
    use crate::control::linear::{Linear, ProportionalGain};
    use crate::control::poles::Complex;
    use crate::reference;

    fn model() -> AxisModel {
        AxisModel::nominal_models(&reference::robot())[0]
    }

    /// The slowest mode is the lowest of the 19 positions' modes, and no
    /// position's mode is below it.
    #[test]
    fn the_slowest_mode_is_the_lowest_over_the_stroke() {
        let m = model();
        let slow = slowest_mode(&m);
        for k in 1..20 {
            let x = m.cylinder.stroke * k as f64 / 20.0;
            assert!(LinearisedAxis::at(&m, x).natural_frequency() >= slow.natural_frequency);
        }
        assert_eq!(LinearisedAxis::at(&m, slow.position).natural_frequency(), slow.natural_frequency);
        // Equal areas and dead volumes: the stiffness beta A^2 (1/V_A + 1/V_B)
        // is least where the chambers are equal, at mid stroke.
        assert!((slow.position - 0.125).abs() < 1e-12, "slowest at {} m", slow.position);
        // A single-rod cylinder's lies towards the extended end, where the
        // large cap-side chamber A holds most of the oil.
        let mut single = m;
        single.cylinder.area_b = 0.5 * m.cylinder.area_a;
        assert!(slowest_mode(&single).position > 0.125, "{:?}", slowest_mode(&single));
    }

    /// FLSC's poles come back as the roots of its error polynomial; a pole
    /// past the mode and the tenth of the sample rate raises both warnings,
    /// slow ones none; a linear law places no poles.
    #[test]
    fn flsc_poles_are_checked_against_the_mode_and_the_sample_rate() {
        let m = model();
        let law = |p: f64| {
            let poles = [Complex::new(-p, 0.4 * p), Complex::new(-p, -0.4 * p)];
            Flsc::new(FlscLaw::design(m, &poles, 1e-8).unwrap())
        };
        let slow = design_checks(&law(100.0), &m, 1000.0).unwrap();
        assert!((slow.fastest_pole - 100.0f64.hypot(40.0)).abs() < 1e-9, "{}", slow.fastest_pole);
        assert!(slow.warnings.is_empty());
        assert!((slow.sample_rate_limit - 0.2 * std::f64::consts::PI * 1000.0).abs() < 1e-9);
        let fast = design_checks(&law(700.0), &m, 1000.0).unwrap();
        assert_eq!(fast.warnings.len(), 2, "{:?}", fast.warnings);
        assert!(matches!(fast.warnings[0], DesignWarning::FasterThanSlowestMode { .. }));
        let linear = Linear::design(&m, ProportionalGain::GainMargin(2.0), true).unwrap();
        assert!(design_checks(&linear, &m, 1000.0).is_none());
    }
}
