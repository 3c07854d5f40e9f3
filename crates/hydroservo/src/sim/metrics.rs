//! Tracking-error metrics: RMS and max |e| over time windows.

use crate::sim::closed_loop::Record;

/// A closed time window `[start, end]` [s].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Window {
    /// Start [s].
    pub start: f64,
    /// End [s].
    pub end: f64,
}

/// RMS and max |e| of one axis over one window.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ErrorStats {
    /// Root mean square of `e = x_p - x_d` over the window's samples [m].
    pub rms: f64,
    /// Largest |e| in the window [m].
    pub max_abs: f64,
    /// Number of samples in the window.
    pub samples: usize,
}

/// Error statistics of `(t, e)` samples over `window`, `None` when the
/// window holds no sample.
pub fn window_stats(samples: impl IntoIterator<Item = (f64, f64)>, window: Window) -> Option<ErrorStats> {
    let mut sum2 = 0.0;
    let mut max_abs: f64 = 0.0;
    let mut n = 0;
    // A sample exactly on a window edge belongs to it, up to rounding of t.
    let slack = 1e-9 * window.end.abs().max(1.0);
    for (t, e) in samples {
        if t >= window.start - slack && t <= window.end + slack {
            sum2 += e * e;
            max_abs = max_abs.max(e.abs());
            n += 1;
        }
    }
    (n > 0).then(|| ErrorStats { rms: (sum2 / n as f64).sqrt(), max_abs, samples: n })
}

/// Error statistics of axis `axis` over `window`, `None` when the axis has
/// no reference or the window holds no sample.
pub fn error_stats<const A: usize>(records: &[Record<A>], axis: usize, window: Window) -> Option<ErrorStats> {
    if records.first().is_some_and(|r| r.axes[axis].error.is_none()) {
        return None;
    }
    window_stats(records.iter().filter_map(|r| r.axes[axis].error.map(|e| (r.t, e))), window)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rms_and_max_of_a_known_signal() {
        // e = sin(2 pi t) sampled finely over whole periods: RMS 1/sqrt(2), max 1.
        let samples = (0..=10_000).map(|k| {
            let t = k as f64 * 1e-4;
            (t, (std::f64::consts::TAU * t).sin())
        });
        let s = window_stats(samples, Window { start: 0.0, end: 1.0 }).unwrap();
        assert!((s.rms - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-4);
        assert!((s.max_abs - 1.0).abs() < 1e-6);
        assert_eq!(s.samples, 10_001);
        // Edges belong to the window; an empty window has no statistics.
        let edge = window_stats([(1.0, 2.0), (2.0, 3.0)], Window { start: 1.0, end: 1.0 }).unwrap();
        assert_eq!((edge.samples, edge.max_abs), (1, 2.0));
        assert!(window_stats([(0.0, 1.0)], Window { start: 2.0, end: 3.0 }).is_none());
    }
}
