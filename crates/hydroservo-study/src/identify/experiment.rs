//! The experiment a fit compares against: logs cut into segments, each
//! segment replayed from the measured state (multiple shooting), and the
//! weighted output error.
//!
//! **Segments.** An open-loop cylinder integrates its flow error: a model
//! 20 % off in its valve gain drifts from the log without bound. Each log
//! is therefore cut into segments of `n` sample intervals, and each segment
//! is replayed from the state measured at its first sample:
//! - position: the logged one;
//! - velocity: the logged one where there is a `v<i>` column, else the
//!   slope of a straight line fitted to the positions `m` samples either
//!   side (the local least-squares derivative
//!   `sum_j j x_{k+j} / (T sum_j j^2)`, which averages the position noise);
//! - chamber pressures: the logged ones, with noise (`m > 0`) the value at
//!   `k` of a parabola fitted to the `2m + 1` samples around it (the
//!   Savitzky-Golay smoother: its error is of fourth order in `T`, where a
//!   mean's would be of second); without a pressure log the static balance
//!   of the load at that position (`Plant::start_state`);
//! - spool (with spool dynamics): at the command of the sample before, at rest;
//! - supply: at rest.
//!
//! With free starts (`free_starts`, where the pressures are logged), each
//! segment's whole start state is fitted too, as corrections `c` to the
//! estimates above in units of [`START_UNITS`]: in a drive of little
//! damping a start pressure off by the sensor's noise rings through the
//! whole segment, and the fit would bend the bulk modulus to follow it;
//! and a start position off by the sensor's noise is not only an offset
//! of the replayed positions but a start in another place, with other
//! chamber volumes and another load, which the fit would take for a
//! valve gain off by some 1e-5 (the rated flows scattered twice as far
//! as their intervals said before the position was fitted too).
//!
//! **Output error.** Per sample after a segment's first, per axis, the
//! residual of the position and, where every log has them, of both chamber
//! pressures, each divided by its measurement's standard deviation
//! (`Weights`). A position error at a segment's start stays as an offset
//! for the whole segment (the cylinder integrates). With free starts the
//! start position is fitted; without, each segment's position residuals
//! have their mean removed: the offset is a free value per segment and
//! axis, eliminated in closed form (its least-squares value is the mean
//! residual).

use rayon::prelude::*;

use hydroservo::error::SimError;
use hydroservo::plant::{AxisStart, Plant, PlantVisitor};
use hydroservo::sensing::SensorModel;
use hydroservo::sim::closed_loop::valve_command;
use hydroservo::sim::replay::replay;

use super::log::Log;
use crate::scenario::Scenario;

/// Samples either side of a segment's start for its state's estimate,
/// with noisy sensors: a start pressure 0.3 bar off rings through the
/// whole segment in a drive of little damping, and 11 samples halve it.
pub const NOISY_START_HALF_WIDTH: usize = 5;

/// Position standard deviation when the scenario's sensors are ideal \[m\].
pub const IDEAL_POSITION_SIGMA: f64 = 1e-6;

/// Pressure standard deviation when the scenario's sensors are ideal \[Pa\].
pub const IDEAL_PRESSURE_SIGMA: f64 = 1e4;

/// Units of the start corrections: velocity \[m/s\], pressure A, pressure B
/// \[Pa\], position \[m\].
pub const START_UNITS: [f64; 4] = [1e-3, 1e5, 1e5, 1e-5];

/// Start corrections per axis of a segment: velocity, both pressures, position.
pub const STARTS_PER_AXIS: usize = 4;

/// The standard deviations the residuals are divided by.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Weights {
    /// Of a position sample \[m\].
    pub position: f64,
    /// Of a pressure sample \[Pa\].
    pub pressure: f64,
}

impl Weights {
    /// From the scenario's `[measurement]`: the laboratory's noise with its
    /// quantisation (`sigma^2 + Delta^2 / 12`) and its pressure noise; for
    /// ideal sensors (or a zero noise), 1 um and 0.1 bar.
    pub fn of(s: &Scenario) -> Weights {
        match &s.sensors {
            SensorModel::Laboratory(lab) => {
                let position = lab.position_variance().sqrt();
                Weights {
                    position: if position > 0.0 { position } else { IDEAL_POSITION_SIGMA },
                    pressure: if lab.pressure_noise > 0.0 { lab.pressure_noise } else { IDEAL_PRESSURE_SIGMA },
                }
            }
            SensorModel::Ideal => Weights { position: IDEAL_POSITION_SIGMA, pressure: IDEAL_PRESSURE_SIGMA },
        }
    }
}

/// One segment: samples `start..=end` of log `log`, replayed from `start`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Segment {
    /// Which log.
    pub log: usize,
    /// Its first sample, where the replay starts from the measured state.
    pub start: usize,
    /// Its last sample (the next segment's first).
    pub end: usize,
}

/// Cuts each log into segments of `intervals` sample intervals; a last
/// piece shorter than half of that joins the one before.
pub fn segments(logs: &[Log], intervals: usize) -> Vec<Segment> {
    let n = intervals.max(1);
    let mut out = Vec::new();
    for (l, log) in logs.iter().enumerate() {
        let last = log.rows() - 1;
        let mut start = 0;
        while start < last {
            let mut end = (start + n).min(last);
            if last - end < n / 2 {
                end = last;
            }
            out.push(Segment { log: l, start, end });
            start = end;
        }
    }
    out
}

/// The simulated signals of one axis over one log: the replay of each
/// segment, its first sample the measured state.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct AxisSeries {
    /// Piston position \[m\].
    pub position: Vec<f64>,
    /// Chamber A pressure \[Pa\].
    pub pressure_a: Vec<f64>,
    /// Chamber B pressure \[Pa\].
    pub pressure_b: Vec<f64>,
}

/// The logs, their segments and what is compared.
#[derive(Debug, Clone)]
pub struct Experiment {
    /// The measured logs.
    pub logs: Vec<Log>,
    /// Every log's segments, in order.
    pub segments: Vec<Segment>,
    /// The residuals' standard deviations.
    pub weights: Weights,
    /// Whether the chamber pressures are compared (every log has them).
    pub pressures: bool,
    /// Number of axes.
    pub axes: usize,
    /// Samples either side of a segment's start its state is estimated from
    /// (`m`); 0 takes the logged values as they are (velocity by the
    /// central difference).
    pub start_half_width: usize,
    /// Whether each segment's start state (velocity, pressures, position) is fitted.
    pub free_starts: bool,
}

impl Experiment {
    /// The experiment of `logs` cut into segments of `intervals`.
    pub fn new(logs: Vec<Log>, intervals: usize, weights: Weights, axes: usize, start_half_width: usize) -> Experiment {
        let pressures = logs.iter().all(|l| l.axes.iter().all(|a| a.pressure_a.is_some() && a.pressure_b.is_some()));
        let segments = segments(&logs, intervals);
        Experiment { logs, segments, weights, pressures, axes, start_half_width, free_starts: false }
    }

    /// The same with each segment's start fitted where the pressures are logged.
    pub fn with_free_starts(mut self, free: bool) -> Experiment {
        self.free_starts = free && self.pressures;
        self
    }

    /// Number of start corrections fitted: per segment and axis, velocity, both pressures and position.
    pub fn start_parameters(&self) -> usize {
        if self.free_starts { self.segments.len() * self.axes * STARTS_PER_AXIS } else { 0 }
    }

    /// The names of the start corrections, in their order.
    pub fn start_names(&self) -> Vec<String> {
        let mut out = Vec::new();
        if self.free_starts {
            for (j, seg) in self.segments.iter().enumerate() {
                for i in 1..=self.axes {
                    for what in ["v", "pA", "pB", "x"] {
                        out.push(format!(
                            "segment {} (log {}, from row {}) start {what}{i}",
                            j + 1,
                            seg.log + 1,
                            seg.start + 2
                        ));
                    }
                }
            }
        }
        out
    }

    /// The compared signals' names, in the order of a sample's residuals.
    pub fn signal_names(&self) -> Vec<String> {
        let mut names = Vec::new();
        for i in 1..=self.axes {
            names.push(format!("x{i}"));
            if self.pressures {
                names.push(format!("pA{i}"));
                names.push(format!("pB{i}"));
            }
        }
        names
    }

    /// Free values eliminated from the residuals: a position offset per
    /// segment and axis, unless the start position is fitted.
    pub fn offsets(&self) -> usize {
        if self.free_starts { 0 } else { self.segments.len() * self.axes }
    }

    /// Replays every segment through `s`'s plant, in parallel; per log, per
    /// axis. `starts` holds the start corrections ([`Experiment::start_parameters`]
    /// of them), or nothing for none.
    pub fn simulate(&self, s: &Scenario, starts: &[f64]) -> Result<Vec<Vec<AxisSeries>>, SimError> {
        replay_all(s, self, starts)
    }

    /// Per segment and signal, the unweighted residuals `measured - simulated`
    /// after a segment's first sample, position offsets removed (unless the
    /// start position is fitted); calls
    /// `each(signal, residual)` in the order of [`Experiment::residuals`].
    fn for_each_residual(&self, sim: &[Vec<AxisSeries>], mut each: impl FnMut(usize, f64)) {
        let per_axis = if self.pressures { 3 } else { 1 };
        for seg in &self.segments {
            let log = &self.logs[seg.log];
            let means: Vec<f64> = (0..self.axes)
                .map(|i| {
                    if self.free_starts {
                        return 0.0;
                    }
                    let (m, y) = (&log.axes[i].position, &sim[seg.log][i].position);
                    (seg.start + 1..=seg.end).map(|k| m[k] - y[k]).sum::<f64>() / (seg.end - seg.start) as f64
                })
                .collect();
            for k in seg.start + 1..=seg.end {
                for i in 0..self.axes {
                    let (m, y) = (&log.axes[i], &sim[seg.log][i]);
                    each(i * per_axis, m.position[k] - y.position[k] - means[i]);
                    if self.pressures {
                        let pa = m.pressure_a.as_ref().expect("pressures are compared only where logged");
                        let pb = m.pressure_b.as_ref().expect("pressures are compared only where logged");
                        each(i * per_axis + 1, pa[k] - y.pressure_a[k]);
                        each(i * per_axis + 2, pb[k] - y.pressure_b[k]);
                    }
                }
            }
        }
    }

    /// Per axis, the largest distance of a replayed position from the
    /// logged one, no offset removed \[m\].
    pub fn max_drift(&self, sim: &[Vec<AxisSeries>]) -> Vec<f64> {
        (0..self.axes)
            .map(|i| {
                self.segments
                    .iter()
                    .flat_map(|seg| {
                        let (m, y) = (&self.logs[seg.log].axes[i].position, &sim[seg.log][i].position);
                        (seg.start..=seg.end).map(move |k| (m[k] - y[k]).abs())
                    })
                    .fold(0.0, f64::max)
            })
            .collect()
    }

    /// The weighted residual vector: each residual over its signal's standard deviation.
    pub fn residuals(&self, sim: &[Vec<AxisSeries>]) -> Vec<f64> {
        let per_axis = if self.pressures { 3 } else { 1 };
        let w = self.weights;
        let mut out = Vec::new();
        self.for_each_residual(sim, |signal, r| {
            out.push(if signal % per_axis == 0 { r / w.position } else { r / w.pressure });
        });
        out
    }

    /// The RMS of each signal's residuals, in SI units, in the order of
    /// [`Experiment::signal_names`].
    pub fn rms(&self, sim: &[Vec<AxisSeries>]) -> Vec<f64> {
        let n = self.signal_names().len();
        let (mut sum, mut count) = (vec![0.0; n], vec![0usize; n]);
        self.for_each_residual(sim, |signal, r| {
            sum[signal] += r * r;
            count[signal] += 1;
        });
        sum.iter().zip(&count).map(|(s, &c)| (s / c.max(1) as f64).sqrt()).collect()
    }
}

/// The value at sample `k` of the parabola fitted to `y` over `m` samples
/// either side (fewer at a log's ends): `sum_j (3(3m^2 + 3m - 1) - 15 j^2)
/// y_{k+j} / ((2m - 1)(2m + 1)(2m + 3))`.
pub fn smoothed(y: &[f64], k: usize, half_width: usize) -> f64 {
    let m = half_width.min(k).min(y.len() - 1 - k);
    if m == 0 {
        return y[k];
    }
    let mf = m as f64;
    let norm = (2.0 * mf - 1.0) * (2.0 * mf + 1.0) * (2.0 * mf + 3.0);
    let c = |j: f64| (3.0 * (3.0 * mf * mf + 3.0 * mf - 1.0) - 15.0 * j * j) / norm;
    let mut sum = c(0.0) * y[k];
    for j in 1..=m {
        sum += c(j as f64) * (y[k + j] + y[k - j]);
    }
    sum
}

/// The velocity at sample `k` of `x`: the slope of the straight line
/// fitted over `m` samples either side (at least one).
pub fn velocity_estimate(x: &[f64], k: usize, period: f64, half_width: usize) -> f64 {
    let m = half_width.max(1).min(k).min(x.len() - 1 - k);
    if m == 0 {
        // A log's first or last sample: the one-sided difference.
        let (a, b) = if k == 0 { (0, 1) } else { (k - 1, k) };
        return (x[b] - x[a]) / period;
    }
    let (mut num, mut den) = (0.0, 0.0);
    for j in 1..=m {
        num += j as f64 * (x[k + j] - x[k - j]);
        den += 2.0 * (j * j) as f64;
    }
    num / (den * period)
}

/// One segment replayed on the concrete plant.
struct SegmentReplay<'a> {
    s: &'a Scenario,
    log: &'a Log,
    seg: Segment,
    half_width: usize,
    /// Per axis: velocity, pressure A, pressure B, position corrections (empty for none).
    correction: &'a [f64],
}

impl PlantVisitor for SegmentReplay<'_> {
    type Output = Result<Vec<AxisSeries>, SimError>;

    fn visit<P: Plant<N, A>, const N: usize, const A: usize>(self, plant: &P) -> Self::Output {
        let (s, log, seg, m) = (self.s, self.log, self.seg, self.half_width);
        let c = |i: usize, what: usize| {
            self.correction.get(i * STARTS_PER_AXIS + what).map_or(0.0, |c| c * START_UNITS[what])
        };
        let period = 1.0 / s.config.sample_rate;
        let k0 = seg.start;
        let starts: [AxisStart; A] = std::array::from_fn(|i| {
            let a = &log.axes[i];
            AxisStart {
                position: a.position[k0] + c(i, 3),
                velocity: a.velocity.as_ref().map_or_else(|| velocity_estimate(&a.position, k0, period, m), |v| v[k0])
                    + c(i, 0),
                pressure_a: a.pressure_a.as_ref().map(|p| smoothed(p, k0, m) + c(i, 1)),
                pressure_b: a.pressure_b.as_ref().map(|p| smoothed(p, k0, m) + c(i, 2)),
            }
        });
        let mut x0 = plant.start_state(log.time[k0], &starts)?;
        for i in 0..A {
            if plant.actuator(i).valve.params.spool.is_some() {
                x0[plant.axis_states(i).spool] = valve_command(log.axes[i].command[k0.saturating_sub(1)]);
            }
        }
        let commands: Vec<[f64; A]> =
            (k0..seg.end).map(|k| std::array::from_fn(|i| valve_command(log.axes[i].command[k]))).collect();
        let len = seg.end - k0 + 1;
        let mut out: Vec<AxisSeries> = (0..A)
            .map(|_| AxisSeries {
                position: Vec::with_capacity(len),
                pressure_a: Vec::with_capacity(len),
                pressure_b: Vec::with_capacity(len),
            })
            .collect();
        replay(plant, s.config.integrator, log.time[k0], period, x0, &commands, |_, signals| {
            for i in 0..A {
                out[i].position.push(signals[i].position);
                out[i].pressure_a.push(signals[i].pressure_a);
                out[i].pressure_b.push(signals[i].pressure_b);
            }
        })?;
        Ok(out)
    }
}

/// Every segment of `exp` replayed through `s`'s plant, in parallel, and
/// stitched into one series per log and axis.
fn replay_all(s: &Scenario, exp: &Experiment, starts: &[f64]) -> Result<Vec<Vec<AxisSeries>>, SimError> {
    let per_segment = exp.axes * STARTS_PER_AXIS;
    s.plant.visit(Validate)?;
    let pieces: Vec<Result<Vec<AxisSeries>, SimError>> = exp
        .segments
        .par_iter()
        .enumerate()
        .map(|(j, &seg)| {
            let correction = starts.get(j * per_segment..(j + 1) * per_segment).unwrap_or(&[]);
            s.plant.visit(SegmentReplay {
                s,
                log: &exp.logs[seg.log],
                seg,
                half_width: exp.start_half_width,
                correction,
            })
        })
        .collect();
    let nan = |n: usize| vec![f64::NAN; n];
    let mut series: Vec<Vec<AxisSeries>> = exp
        .logs
        .iter()
        .map(|l| {
            (0..exp.axes)
                .map(|_| AxisSeries { position: nan(l.rows()), pressure_a: nan(l.rows()), pressure_b: nan(l.rows()) })
                .collect()
        })
        .collect();
    for (seg, piece) in exp.segments.iter().zip(pieces) {
        for (target, p) in series[seg.log].iter_mut().zip(piece?) {
            target.position[seg.start..=seg.end].copy_from_slice(&p.position);
            target.pressure_a[seg.start..=seg.end].copy_from_slice(&p.pressure_a);
            target.pressure_b[seg.start..=seg.end].copy_from_slice(&p.pressure_b);
        }
    }
    Ok(series)
}

/// The plant's own checks, once per evaluation.
struct Validate;

impl PlantVisitor for Validate {
    type Output = Result<(), SimError>;

    fn visit<P: Plant<N, A>, const N: usize, const A: usize>(self, plant: &P) -> Self::Output {
        plant.validate()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn logs_are_cut_into_segments_that_share_their_ends() {
        let log = |rows: usize| Log { time: (0..rows).map(|k| k as f64).collect(), ..Log::default() };
        let s = segments(&[log(10), log(12)], 4);
        let ends: Vec<(usize, usize, usize)> = s.iter().map(|s| (s.log, s.start, s.end)).collect();
        // 9 intervals: the last one joins the second segment; 11: three segments.
        assert_eq!(ends, vec![(0, 0, 4), (0, 4, 9), (1, 0, 4), (1, 4, 8), (1, 8, 11)]);
    }

    /// The local slope is exact on a straight line and on a parabola.
    #[test]
    fn the_velocity_estimate_is_exact_on_a_parabola() {
        let x: Vec<f64> = (0..30).map(|k| 0.1 + 0.02 * k as f64 + 0.003 * (k * k) as f64).collect();
        for k in [0, 3, 15, 29] {
            let exact = 0.02 + 0.006 * k as f64;
            let one_sided = if k == 0 {
                0.003
            } else if k == 29 {
                -0.003
            } else {
                0.0
            };
            assert!((velocity_estimate(&x, k, 1.0, 5) - exact - one_sided).abs() < 1e-12, "{k}");
        }
    }

    /// The smoother keeps a cubic exactly and takes out a zero-mean alternation.
    #[test]
    fn the_start_smoother_is_exact_on_a_cubic() {
        let y: Vec<f64> =
            (0..30).map(|k| 1.0 + 0.5 * k as f64 - 0.02 * (k * k) as f64 + 1e-3 * (k * k * k) as f64).collect();
        for (k, m) in [(0, 5), (2, 5), (15, 5), (15, 1), (29, 5)] {
            assert!((smoothed(&y, k, m) - y[k]).abs() < 1e-10, "{k} {m}");
        }
        let noisy: Vec<f64> = y.iter().enumerate().map(|(k, v)| v + if k % 2 == 0 { 0.1 } else { -0.1 }).collect();
        assert!((smoothed(&noisy, 15, 5) - y[15]).abs() < 0.1 * 0.5, "{}", smoothed(&noisy, 15, 5) - y[15]);
    }
}
