//! The analysis page's interactive charts: per axis the Bode diagram of
//! the plant `x_p / u` and, where the law is linear, the open loop
//! `C(z) G(z)`, at mid stroke and at the worst point, magnitude [dB] and
//! unwrapped phase [deg] over a log frequency axis [rad/s].

use hydroservo_study::analyze::{Analysis, Bode};

use crate::interactive::{Chart, Pane, Series};
use crate::plot::COLORS;

/// The Bode chart of axis `k`; `None` without Bode data.
pub fn bode(a: &Analysis, k: usize) -> Option<Chart> {
    let mid = a.bode.iter().find(|b| b.axis_index == k && b.point == 0)?;
    let worst = a.worst_points.get(k).copied().flatten().filter(|w| *w != 0);
    let worst = worst.and_then(|w| a.bode.iter().find(|b| b.axis_index == k && b.point == w));
    let mut mag = Vec::new();
    let mut phase = Vec::new();
    let mut add = |b: &Bode, at: &str, color: usize| {
        // Another point's frequencies differ: its values are interpolated
        // onto mid stroke's grid in log frequency.
        let on_grid = |y: &[f64]| resample(&b.frequency_rad_s, y, &mid.frequency_rad_s);
        mag.push(Series {
            label: format!("plant x_p/u {at} [dB]"),
            color: COLORS[color],
            dashed: true,
            y: on_grid(&b.plant_db),
        });
        phase.push(Series {
            label: format!("plant {at} [deg]"),
            color: COLORS[color],
            dashed: true,
            y: on_grid(&b.plant_deg),
        });
        if !b.loop_db.is_empty() {
            mag.push(Series {
                label: format!("open loop {at} [dB]"),
                color: COLORS[color + 1],
                dashed: false,
                y: on_grid(&b.loop_db),
            });
            phase.push(Series {
                label: format!("open loop {at} [deg]"),
                color: COLORS[color + 1],
                dashed: false,
                y: on_grid(&b.loop_deg),
            });
        }
    };
    add(mid, &format!("at x_p = {:.4} m", mid.position_m), 0);
    if let Some(w) = worst {
        add(w, &format!("at x_p = {:.4} m (worst)", w.position_m), 2);
    }
    Some(Chart {
        x_label: "ω [rad/s]".into(),
        log_x: true,
        x: mid.frequency_rad_s.clone(),
        panes: vec![
            Pane { title: format!("{}: magnitude", mid.axis), y_label: "|G| [dB]".into(), series: mag },
            Pane { title: format!("{}: phase (unwrapped)", mid.axis), y_label: "∠G [deg]".into(), series: phase },
        ],
    })
}

/// `y(x)` linearly interpolated in log x onto `grid`; NaN outside `x`.
fn resample(x: &[f64], y: &[f64], grid: &[f64]) -> Vec<f64> {
    if x == grid {
        return y.to_vec();
    }
    grid.iter()
        .map(|&g| {
            let k = x.partition_point(|v| *v < g);
            match (k.checked_sub(1), x.get(k)) {
                (_, Some(&xk)) if xk == g => y[k],
                (Some(j), Some(&xk)) => {
                    let s = (g.ln() - x[j].ln()) / (xk.ln() - x[j].ln());
                    y[j] + s * (y[k] - y[j])
                }
                _ => f64::NAN,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resampling_by_hand() {
        // Halfway in log between 1 and 100 is 10.
        let y = resample(&[1.0, 100.0], &[0.0, 2.0], &[0.5, 1.0, 10.0, 100.0, 200.0]);
        assert!(y[0].is_nan() && y[4].is_nan());
        assert_eq!(y[1], 0.0);
        assert!((y[2] - 1.0).abs() < 1e-12);
        assert_eq!(y[3], 2.0);
    }
}
