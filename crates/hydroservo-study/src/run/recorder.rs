//! The sink of a run: running metrics of every sample, rows of every
//! `record_every`-th sample and the last.

use hydroservo::sim::closed_loop::{Axis, Record, RecordSink};
use hydroservo::sim::metrics::WindowAccumulator;

use super::error::RunError;
use super::metrics::{AxisInfo, AxisStats, Metrics, WindowStats, axis_info};
use super::rows::Rows;
use crate::interrupt::{self, CHECK_EVERY};
use crate::scenario::Scenario;

/// The sink of a run: running metrics of every sample, rows of every
/// `record_every`-th and the last.
pub(crate) struct Recorder<'a, const A: usize> {
    /// Per metrics window, one accumulator per axis with a reference.
    windows: Vec<[Option<WindowAccumulator>; A]>,
    /// Samples with a saturated command, per axis.
    saturated: [usize; A],
    /// Samples with either chamber at the cavitation floor, per axis.
    cavitated: [usize; A],
    every: usize,
    last: usize,
    k: usize,
    /// Rows handed on so far.
    written: usize,
    pub(crate) rows: Rows<'a, A>,
}

impl<'a, const A: usize> Recorder<'a, A> {
    pub(crate) fn new(s: &Scenario, axes: &[Axis; A], samples: usize, rows: Rows<'a, A>) -> Self {
        let windows = s
            .windows
            .iter()
            .map(|(_, w)| std::array::from_fn(|i| (axes[i].reference.is_some()).then(|| WindowAccumulator::new(*w))))
            .collect();
        Recorder {
            windows,
            saturated: [0; A],
            cavitated: [0; A],
            every: s.record_every,
            last: samples - 1,
            k: 0,
            written: 0,
            rows,
        }
    }

    pub(crate) fn metrics(&self, s: &Scenario, samples: usize, evaluations: usize) -> Metrics {
        let windows = s
            .windows
            .iter()
            .zip(&self.windows)
            .map(|((name, w), acc)| WindowStats {
                name: name.clone(),
                start_s: w.start,
                end_s: w.end,
                axes: s
                    .axes
                    .iter()
                    .zip(acc)
                    .map(|(a, acc)| {
                        let st = acc.as_ref().and_then(WindowAccumulator::stats);
                        AxisStats {
                            axis: a.name.clone(),
                            rms_m: st.map(|x| x.rms),
                            max_abs_m: st.map(|x| x.max_abs),
                            rms_mm: st.map(|x| x.rms * 1e3),
                            max_abs_mm: st.map(|x| x.max_abs * 1e3),
                            samples: st.map_or(0, |x| x.samples),
                        }
                    })
                    .collect(),
            })
            .collect();
        Metrics {
            scenario: s.name.clone(),
            samples,
            rows: self.written,
            record_every: s.record_every,
            sample_rate_hz: s.config.sample_rate,
            duration_s: s.config.duration,
            rhs_evaluations: evaluations,
            axes: s
                .axes
                .iter()
                .enumerate()
                .map(|(i, a)| AxisInfo {
                    valve_saturated_fraction: self.saturated[i] as f64 / samples as f64,
                    cavitation_s: self.cavitated[i] as f64 / s.config.sample_rate,
                    ..axis_info(&a.name, i, &a.axis.controller)
                })
                .collect(),
            windows,
        }
    }
}

impl<const A: usize> RecordSink<A> for Recorder<'_, A> {
    type Error = RunError;

    #[inline]
    fn record(&mut self, r: &Record<A>) -> Result<(), RunError> {
        if self.k.is_multiple_of(CHECK_EVERY) && interrupt::requested() {
            return Err(RunError::Interrupted);
        }
        for acc in &mut self.windows {
            for (acc, axis) in acc.iter_mut().zip(&r.axes) {
                if let (Some(acc), Some(e)) = (acc, axis.error) {
                    acc.push(r.t, e);
                }
            }
        }
        for (n, axis) in self.saturated.iter_mut().zip(&r.axes) {
            *n += usize::from(axis.control.u.abs() >= 1.0);
        }
        for (n, axis) in self.cavitated.iter_mut().zip(&r.axes) {
            *n += usize::from(axis.truth.deficit_a > 0.0 || axis.truth.deficit_b > 0.0);
        }
        if self.k.is_multiple_of(self.every) || self.k == self.last {
            self.rows.push(r, (self.last - self.k).div_ceil(self.every))?;
            self.written += 1;
        }
        self.k += 1;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use hydroservo::sim::closed_loop::AxisRecord;

    use super::*;

    /// Ten samples of one axis at 1 kHz, counted by hand: the command at
    /// its limit in samples 2, 3 and 7 (|u| = 1, one of them -1), chamber A
    /// at the floor in samples 4 and 5, chamber B in 5 and 8, both empty
    /// elsewhere. Saturated 3 of 10 samples; at the floor in samples 4, 5
    /// and 8: 3 samples of 1 ms.
    #[test]
    fn saturation_and_cavitation_are_counted_sample_by_sample() {
        let mut s = crate::scenario::load_preset("single-rod-open-loop").unwrap();
        s.config.sample_rate = 1000.0;
        assert_eq!(s.axes.len(), 1);
        let axes: [Axis; 1] = [s.axes[0].axis.clone()];
        let mut rec = Recorder::new(&s, &axes, 10, Rows::None);
        for k in 0..10 {
            let mut a = AxisRecord {
                truth: Default::default(),
                measured: Default::default(),
                reference: None,
                error: None,
                control: Default::default(),
            };
            a.control.u = match k {
                2 | 3 => 1.0,
                7 => -1.0,
                _ => 0.5,
            };
            a.truth.deficit_a = if k == 4 || k == 5 { 1e-9 } else { 0.0 };
            a.truth.deficit_b = if k == 5 || k == 8 { 2e-9 } else { 0.0 };
            rec.record(&Record { t: k as f64 * 1e-3, axes: [a], supply_pressure: None }).unwrap();
        }
        let m = rec.metrics(&s, 10, 0);
        assert_eq!(m.axes[0].valve_saturated_fraction, 0.3);
        assert_eq!(m.axes[0].cavitation_s, 0.003);
    }
}
