//! The design rules of the feedback-linearising laws, in the words of the
//! scenario file: a warning per rule a law's poles break (the rules and the
//! slowest mode are the library's, `hydroservo::control::design`).

use hydroservo::control::design::{DesignWarning, design_checks};
use hydroservo::control::{AxisModel, Controller};
use hydroservo::error::short;

/// `v` to six significant digits, in short form.
fn rounded(v: f64) -> String {
    short(format!("{v:.5e}").parse().unwrap_or(v))
}

/// The message of a broken rule; `key` names the law's poles' table.
pub fn warning_text(key: &str, w: &DesignWarning) -> String {
    match *w {
        DesignWarning::FasterThanSampleRate { pole, limit } => format!(
            "{key}.poles: a pole at |p| = {} rad/s is faster than a tenth of the sample rate (2 pi f_s / 10 = {} rad/s): \
             the sampled law lags the continuous design it was placed for",
            rounded(pole),
            short(limit.round())
        ),
        DesignWarning::FasterThanSlowestMode { pole, mode } => format!(
            "{key}.poles: a pole at |p| = {} rad/s is faster than the slowest hydraulic mode of the model \
             (w_h = {} rad/s at x_p = {} m): the law must then cancel the resonance exactly, which a model error spoils",
            rounded(pole),
            short(mode.natural_frequency.round()),
            rounded(mode.position)
        ),
    }
}

/// The warnings of `controller` on its model at `sample_rate` \[Hz\]: the
/// sample rate's first, then the mode's.
pub fn design_warnings(key: &str, controller: &Controller, model: &AxisModel, sample_rate: f64) -> Vec<String> {
    let Some(checks) = design_checks(controller, model, sample_rate) else { return Vec::new() };
    let mut warnings = checks.warnings;
    warnings.sort_by_key(|w| matches!(w, DesignWarning::FasterThanSlowestMode { .. }));
    warnings.iter().map(|w| warning_text(key, w)).collect()
}
