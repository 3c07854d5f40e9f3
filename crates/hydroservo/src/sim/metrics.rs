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

/// Error statistics of axis `axis` over `window`, `None` when the axis has
/// no reference or the window holds no sample.
pub fn error_stats<const A: usize>(
    records: &[Record<A>],
    axis: usize,
    window: Window,
) -> Option<ErrorStats> {
    let mut sum2 = 0.0;
    let mut max_abs: f64 = 0.0;
    let mut n = 0;
    // A sample exactly on a window edge belongs to it, up to rounding of t.
    let slack = 1e-9 * window.end.abs().max(1.0);
    for r in records
        .iter()
        .filter(|r| r.t >= window.start - slack && r.t <= window.end + slack)
    {
        let e = r.axes[axis].error?;
        sum2 += e * e;
        max_abs = max_abs.max(e.abs());
        n += 1;
    }
    (n > 0).then(|| ErrorStats {
        rms: (sum2 / n as f64).sqrt(),
        max_abs,
        samples: n,
    })
}
