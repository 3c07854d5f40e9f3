//! Tracking-error metrics: RMS and max |e| over time windows.
//!
//! ```text
//! RMS = sqrt( (1/n) sum e_k^2 ),   max |e| = max_k |e_k|,   over the n samples with t_k in [start, end]
//! ```
//!
//! [`WindowAccumulator`] takes the samples one at a time, so a streamed run
//! gets its metrics from every sample without keeping them.

use crate::sim::closed_loop::Record;

/// A closed time window `[start, end]` \[s\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Window {
    /// Start \[s\].
    pub start: f64,
    /// End \[s\].
    pub end: f64,
}

/// RMS and max |e| of one axis over one window.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ErrorStats {
    /// Root mean square of `e = x_p - x_d` over the window's samples \[m\].
    pub rms: f64,
    /// Largest |e| in the window \[m\].
    pub max_abs: f64,
    /// Number of samples in the window.
    pub samples: usize,
}

/// Running sums of one window: feed it every `(t, e)` sample in any order.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindowAccumulator {
    /// `[start - slack, end + slack]`: a sample on an edge belongs to the
    /// window up to rounding of `t`.
    lo: f64,
    hi: f64,
    sum2: f64,
    max_abs: f64,
    n: usize,
}

impl WindowAccumulator {
    /// An empty accumulator for `window`.
    pub fn new(window: Window) -> Self {
        let slack = 1e-9 * window.end.abs().max(1.0);
        WindowAccumulator { lo: window.start - slack, hi: window.end + slack, sum2: 0.0, max_abs: 0.0, n: 0 }
    }

    /// Adds the sample `e` at time `t` \[s\] when `t` lies in the window.
    #[inline]
    pub fn push(&mut self, t: f64, e: f64) {
        if t >= self.lo && t <= self.hi {
            self.sum2 += e * e;
            self.max_abs = self.max_abs.max(e.abs());
            self.n += 1;
        }
    }

    /// The statistics so far, `None` while the window holds no sample.
    pub fn stats(&self) -> Option<ErrorStats> {
        (self.n > 0).then(|| ErrorStats {
            rms: (self.sum2 / self.n as f64).sqrt(),
            max_abs: self.max_abs,
            samples: self.n,
        })
    }
}

/// Error statistics of `(t, e)` samples over `window`, `None` when the
/// window holds no sample.
pub fn window_stats(samples: impl IntoIterator<Item = (f64, f64)>, window: Window) -> Option<ErrorStats> {
    let mut acc = WindowAccumulator::new(window);
    for (t, e) in samples {
        acc.push(t, e);
    }
    acc.stats()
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

    #[test]
    fn rms_and_max_of_small_arrays_by_hand() {
        let all = Window { start: 0.0, end: 10.0 };
        // sqrt((1 + 0) / 2) = 1/sqrt(2): the mean is over n, not n - 1.
        let s = window_stats([(0.0, 1.0), (1.0, 0.0)], all).unwrap();
        assert!((s.rms - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-15, "{}", s.rms);
        assert_eq!((s.max_abs, s.samples), (1.0, 2));
        // sqrt((9 + 16 + 0 + 144) / 4) = sqrt(42.25) = 6.5; max |e| of a negative error.
        let s = window_stats([(0.0, 3.0), (1.0, -4.0), (2.0, 0.0), (3.0, -12.0)], all).unwrap();
        assert_eq!((s.rms, s.max_abs, s.samples), (6.5, 12.0, 4));
        // One sample: its own magnitude.
        let s = window_stats([(5.0, -0.25)], all).unwrap();
        assert_eq!((s.rms, s.max_abs, s.samples), (0.25, 0.25, 1));
    }

    #[test]
    fn error_stats_read_one_axis_of_the_records() {
        use crate::sim::closed_loop::AxisRecord;
        let rec = |t: f64, e: Option<f64>| Record {
            t,
            axes: [
                AxisRecord { error: Some(10.0), ..Default::default() },
                AxisRecord { error: e, ..Default::default() },
            ],
            supply_pressure: None,
        };
        let records = [rec(0.0, Some(1.0)), rec(0.5, Some(-1.0)), rec(1.0, Some(7.0))];
        let s = error_stats(&records, 1, Window { start: 0.0, end: 0.6 }).unwrap();
        assert_eq!((s.rms, s.max_abs, s.samples), (1.0, 1.0, 2));
        assert_eq!(error_stats(&records, 0, Window { start: 0.0, end: 1.0 }).unwrap().rms, 10.0);
        // An axis without a reference has no statistics.
        assert!(error_stats(&[rec(0.0, None), rec(1.0, None)], 1, Window { start: 0.0, end: 1.0 }).is_none());
    }

    #[test]
    fn window_edges_are_closed_up_to_rounding() {
        // [1, 2] holds t = 1 and t = 2, not 0.9 or 2.1; its rms is sqrt((4 + 9 + 16) / 3).
        let samples = [(0.9, 100.0), (1.0, 2.0), (1.5, 3.0), (2.0, 4.0), (2.1, 100.0)];
        let s = window_stats(samples, Window { start: 1.0, end: 2.0 }).unwrap();
        assert_eq!((s.samples, s.max_abs), (3, 4.0));
        assert!((s.rms - (29.0f64 / 3.0).sqrt()).abs() < 1e-15);
        // A time computed as k dt lands a rounding error off the edge and still counts
        // (0.1 * 3 = 0.30000000000000004), but 1e-6 s past the edge does not.
        let s = window_stats([(0.1 * 3.0, 1.0), (0.3 + 1e-6, 7.0)], Window { start: 0.0, end: 0.3 }).unwrap();
        assert_eq!((s.samples, s.max_abs), (1, 1.0));
        let s = window_stats([(0.3 - 1e-6, 7.0), (0.1 + 0.2, 1.0)], Window { start: 0.30000000000000004, end: 1.0 });
        assert_eq!(s.map(|s| (s.samples, s.max_abs)), Some((1, 1.0)));
        // The slack is relative to the end time: 1e-9 of 1000 s is 1 us.
        let late = Window { start: 0.0, end: 1000.0 };
        let s = window_stats([(1000.0 + 0.5e-6, 1.0), (1000.0 + 2e-6, 7.0)], late).unwrap();
        assert_eq!((s.samples, s.max_abs), (1, 1.0));
    }
}
