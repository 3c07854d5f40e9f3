//! A rig's log made from a run: what a data logger on the emulated
//! laboratory would record, for experiments with `identify` where the
//! truth is known.
//!
//! The scenario runs as it is (its controller, or its open-loop
//! command), and its true positions and chamber pressures get the
//! laboratory's sensor errors of its `[measurement]` (model.md section 5)
//! as raw readings, before any filter:
//!
//! ```text
//! x_meas = Delta round((x + sigma_x n) / Delta)     p_meas = p + sigma_p n,   n ~ N(0, 1)
//! ```
//!
//! The log has `t`, `u<i>`, `x<i>_meas`, `pA<i>_meas`, `pB<i>_meas`.
//! (A laboratory run's own `_meas` columns are what its controller saw,
//! after the Butterworth filters and their lag; a logger records the
//! sensors.) With ideal sensors the columns are the true signals.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

use hydroservo::sensing::SensorModel;

use crate::run::{self, RunError};
use crate::scenario::Scenario;
use crate::table::{Quantity, Table};

/// The log of a run of `s`: its commands, and its positions and pressures
/// read by its `[measurement]`'s sensors, the noise from `seed`.
pub fn lab_log(s: &Scenario, seed: u64) -> Result<Table, RunError> {
    let mut quiet = s.clone();
    quiet.sensors = SensorModel::Ideal;
    quiet.record_every = 1;
    // The run's own sensors are replaced: so is what they require of a law.
    let out = run::run(&quiet)?.table;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (sx, dx, sp) = match &s.sensors {
        SensorModel::Laboratory(lab) => (lab.position_noise, lab.position_resolution, lab.pressure_noise),
        SensorModel::Ideal => (0.0, 0.0, 0.0),
    };
    let mut noisy = |values: &[f64], sigma: f64, step: f64| -> Vec<f64> {
        values
            .iter()
            .map(|v| {
                let n: f64 = StandardNormal.sample(&mut rng);
                let y = v + sigma * n;
                if step > 0.0 { (y / step).round() * step } else { y }
            })
            .collect()
    };
    let mut table = Table::default();
    table.push(Quantity::Time, None, out.time().to_vec());
    let axes = s.axes.len();
    let column = |q: Quantity, i: usize| out.axis(q, i).expect("a run logs every axis's signals").to_vec();
    for i in 0..axes {
        table.push(Quantity::Command, Some(i), column(Quantity::Command, i));
    }
    for i in 0..axes {
        table.push(Quantity::MeasuredPosition, Some(i), noisy(&column(Quantity::Position, i), sx, dx));
        table.push(Quantity::MeasuredPressureA, Some(i), noisy(&column(Quantity::PressureA, i), sp, 0.0));
        table.push(Quantity::MeasuredPressureB, Some(i), noisy(&column(Quantity::PressureB, i), sp, 0.0));
    }
    Ok(table)
}
