//! Running a validated scenario: its records become running metrics (from
//! every sample) and rows (every `record_every`-th sample and the last),
//! kept as columns in memory or streamed to `trajectory.csv` as they are
//! simulated.

use std::io::Write;
use std::sync::mpsc::{Receiver, SyncSender, TryRecvError, sync_channel};
use std::time::{Duration, Instant};

use anyhow::anyhow;
use serde::Serialize;

use hydroservo::control::{ControlLaw, Controller};
use hydroservo::error::SimError;
use hydroservo::plant::{Plant, PlantVisitor};
use hydroservo::sensing::SensorModel;
use hydroservo::sim::closed_loop::{Axis, AxisRecord, Record, RecordSink, simulate_into};
use hydroservo::sim::metrics::WindowAccumulator;
use hydroservo::sim::trajectory::Reference;

use crate::output::{csv_header, csv_row};
use crate::scenario::Scenario;
use crate::table::{Quantity, Table};

/// Error statistics of one axis in one window, in metres and millimetres.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct AxisStats {
    pub axis: String,
    pub rms_m: Option<f64>,
    pub max_abs_m: Option<f64>,
    pub rms_mm: Option<f64>,
    pub max_abs_mm: Option<f64>,
    pub samples: usize,
}

/// One metrics window.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct WindowStats {
    pub name: String,
    pub start_s: f64,
    pub end_s: f64,
    pub axes: Vec<AxisStats>,
}

/// A designed parameter of a controller, for reports.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Derived {
    pub name: String,
    pub value: f64,
    pub unit: String,
}

/// A controller channel and the column that holds it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ChannelInfo {
    pub name: String,
    pub column: String,
    pub unit: String,
    pub description: String,
}

/// One axis's description in the metrics.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct AxisInfo {
    pub axis: String,
    pub controller: String,
    pub derived: Vec<Derived>,
    pub channels: Vec<ChannelInfo>,
    /// Fraction of the samples at which the valve command was saturated (|u| = 1).
    pub valve_saturated_fraction: f64,
}

/// `metrics.json`.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Metrics {
    pub scenario: String,
    /// Samples simulated, each seen by the metrics.
    pub samples: usize,
    /// Rows of `trajectory.csv`.
    pub rows: usize,
    /// A row every this many samples, and the last.
    pub record_every: usize,
    pub sample_rate_hz: f64,
    pub duration_s: f64,
    pub rhs_evaluations: usize,
    pub axes: Vec<AxisInfo>,
    pub windows: Vec<WindowStats>,
}

/// A finished run.
#[derive(Debug, Clone)]
pub struct RunOutput {
    pub table: Table,
    pub metrics: Metrics,
    pub elapsed: Duration,
}

/// Why a streamed run stopped: the simulation, or writing its rows.
#[derive(Debug)]
pub enum RunError {
    /// The run failed (diverged, integrator, a missing signal).
    Sim(SimError),
    /// The rows could not be written.
    Write(anyhow::Error),
}

impl From<SimError> for RunError {
    fn from(e: SimError) -> Self {
        RunError::Sim(e)
    }
}

impl RunError {
    /// The simulation's error of a run that writes nothing.
    fn into_sim(self) -> SimError {
        match self {
            RunError::Sim(e) => e,
            RunError::Write(e) => unreachable!("a run into memory writes nothing: {e}"),
        }
    }
}

impl std::fmt::Display for RunError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RunError::Sim(e) => write!(f, "{e}"),
            RunError::Write(e) => write!(f, "{e:#}"),
        }
    }
}

/// Warnings on a finished run: a closed loop's valve saturated for more
/// than 10 % of it.
pub fn warnings(s: &Scenario, m: &Metrics) -> Vec<String> {
    m.axes
        .iter()
        .zip(&s.axes)
        .filter(|(a, spec)| spec.axis.reference != Reference::None && a.valve_saturated_fraction > 0.1)
        .map(|(a, _)| a)
        .map(|a| {
            format!(
                "{}: the valve command was saturated for {:.0} % of the run: the loop then runs open, \
                 and the tracking error says more about the valve's size than about the controller",
                a.axis,
                100.0 * a.valve_saturated_fraction
            )
        })
        .collect()
}

/// Runs `s` to the end, or to the first failure, keeping its rows (every
/// `record_every`-th sample and the last) in memory.
pub fn run(s: &Scenario) -> Result<RunOutput, SimError> {
    let start = Instant::now();
    let (metrics, table) = s.plant.visit(Runner { s, target: Target::Table }).map_err(RunError::into_sim)?;
    Ok(RunOutput { table: table.unwrap_or_default(), metrics, elapsed: start.elapsed() })
}

/// Runs `s` for its metrics alone: no rows are kept.
pub fn run_metrics(s: &Scenario) -> Result<Metrics, SimError> {
    s.plant.visit(Runner { s, target: Target::None }).map(|(m, _)| m).map_err(RunError::into_sim)
}

/// Runs `s`, writing `trajectory.csv`'s bytes to `csv` as the samples are
/// simulated: memory stays the same whatever the duration. The rows are
/// formatted on a second thread while the simulation goes on; `name` is
/// the file in messages. Returns the metrics and the time it all took.
pub fn run_to_csv(s: &Scenario, csv: &mut (dyn Write + Send), name: &str) -> Result<(Metrics, Duration), RunError> {
    let start = Instant::now();
    let (metrics, _) = s.plant.visit(Runner { s, target: Target::Csv(csv, name) })?;
    Ok((metrics, start.elapsed()))
}

/// Where a run's rows go.
enum Target<'a> {
    Table,
    None,
    Csv(&'a mut (dyn Write + Send), &'a str),
}

/// Runs a scenario on its concrete plant.
struct Runner<'a> {
    s: &'a Scenario,
    target: Target<'a>,
}

impl PlantVisitor for Runner<'_> {
    type Output = Result<(Metrics, Option<Table>), RunError>;

    fn visit<P: Plant<N, A>, const N: usize, const A: usize>(self, plant: &P) -> Self::Output {
        let s = self.s;
        let axes: [Axis; A] = std::array::from_fn(|i| s.axes[i].axis.clone());
        let start: [f64; A] = std::array::from_fn(|i| s.axes[i].initial_position);
        let x0 = plant.rest_state(0.0, &start)?;
        let layout = layout(&axes, &s.sensors);
        let samples = s.config.intervals() + 1;
        let sim = |rows| {
            let mut rec = Recorder::new(s, &axes, samples, rows);
            let end = simulate_into(plant, x0, &axes, &s.sensors, &s.config, &mut rec)?;
            Ok::<_, RunError>((rec.metrics(s, end.samples, end.evaluations), rec.rows))
        };
        match self.target {
            Target::Table => {
                let rows = samples.div_ceil(s.record_every) + 1;
                let (metrics, cols) = sim(Rows::Table(&layout, vec![Vec::with_capacity(rows); layout.len()]))?;
                let Rows::Table(_, cols) = cols else { unreachable!("the table target keeps its columns") };
                let mut table = Table::default();
                for (c, values) in layout.iter().zip(cols) {
                    table.push(c.quantity, c.axis, values);
                }
                Ok((metrics, Some(table)))
            }
            Target::None => Ok((sim(Rows::None)?.0, None)),
            Target::Csv(out, name) => stream_csv(&layout, out, name, sim),
        }
    }
}

/// One column of `trajectory.csv`: what it holds and how to read it off a record.
struct LayoutColumn<const A: usize> {
    quantity: Quantity,
    axis: Option<usize>,
    value: Box<dyn Fn(&Record<A>) -> f64 + Send + Sync>,
}

impl<const A: usize> LayoutColumn<A> {
    fn name(&self) -> String {
        self.quantity.column(self.axis.unwrap_or(0))
    }
}

/// Rows handed to the CSV writer at a time.
const CHUNK: usize = 256;

/// Rows a chunk holds once fewer than [`CHUNK`] are left: what the writer
/// has to format after the last sample is then at most this many.
const TAIL_CHUNK: usize = 32;

/// How often the idle writer looks for a chunk. Waking it at each chunk
/// instead would cost the simulation thread an interrupt to the other
/// processor per chunk, tens of microseconds each on a virtual machine; in
/// this time the simulation makes about 300 rows, well inside the channel.
const WRITER_POLL: Duration = Duration::from_micros(500);

/// Chunks in flight to the writer: enough that the simulation does not wait
/// while the writer thread starts, still a constant few hundred kilobytes.
const CHANNEL_CHUNKS: usize = 8;

/// Where the recorded rows go.
enum Rows<'a, const A: usize> {
    /// Into columns in memory.
    Table(&'a [LayoutColumn<A>], Vec<Vec<f64>>),
    /// Nowhere: metrics only.
    None,
    /// In chunks of rows (the columns' values, one row after another) to the
    /// CSV writer thread, which sends the emptied chunks back.
    Csv { layout: &'a [LayoutColumn<A>], chunk: Vec<f64>, full: SyncSender<Vec<f64>>, empty: Receiver<Vec<f64>> },
}

impl<const A: usize> Rows<'_, A> {
    /// Takes one row; `rows_left` more are to come.
    fn push(&mut self, r: &Record<A>, rows_left: usize) -> Result<(), RunError> {
        match self {
            Rows::Table(layout, cols) => {
                for (c, values) in layout.iter().zip(cols.iter_mut()) {
                    values.push((c.value)(r));
                }
            }
            Rows::None => {}
            Rows::Csv { layout, chunk, full, empty } => {
                chunk.extend(layout.iter().map(|c| (c.value)(r)));
                // Near the end the chunks shrink, so that the writer has
                // little left to format once the simulation is done.
                let size = if rows_left < CHUNK { TAIL_CHUNK } else { CHUNK };
                if chunk.len() >= size * layout.len() && rows_left > 0 {
                    let next = empty.try_recv().unwrap_or_else(|_| Vec::with_capacity(CHUNK * layout.len()));
                    // A closed channel means the writer stopped on an error,
                    // which `stream_csv` reports.
                    full.send(std::mem::replace(chunk, next))
                        .map_err(|_| RunError::Write(anyhow!("writer stopped")))?;
                }
            }
        }
        Ok(())
    }
}

/// The sink of a run: running metrics of every sample, rows of every
/// `record_every`-th and the last.
struct Recorder<'a, const A: usize> {
    /// Per metrics window, one accumulator per axis with a reference.
    windows: Vec<[Option<WindowAccumulator>; A]>,
    /// Samples with a saturated command, per axis.
    saturated: [usize; A],
    every: usize,
    last: usize,
    k: usize,
    /// Rows handed on so far.
    written: usize,
    rows: Rows<'a, A>,
}

impl<'a, const A: usize> Recorder<'a, A> {
    fn new(s: &Scenario, axes: &[Axis; A], samples: usize, rows: Rows<'a, A>) -> Self {
        let windows = s
            .windows
            .iter()
            .map(|(_, w)| {
                std::array::from_fn(|i| (axes[i].reference != Reference::None).then(|| WindowAccumulator::new(*w)))
            })
            .collect();
        Recorder { windows, saturated: [0; A], every: s.record_every, last: samples - 1, k: 0, written: 0, rows }
    }

    fn metrics(&self, s: &Scenario, samples: usize, evaluations: usize) -> Metrics {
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
        if self.k.is_multiple_of(self.every) || self.k == self.last {
            self.rows.push(r, (self.last - self.k).div_ceil(self.every))?;
            self.written += 1;
        }
        self.k += 1;
        Ok(())
    }
}

/// Runs `sim` with its rows going to a writer thread that formats them into
/// `out`; the writer's error, if any, is the one reported.
fn stream_csv<'l, const A: usize>(
    layout: &'l [LayoutColumn<A>],
    out: &mut (dyn Write + Send),
    name: &str,
    sim: impl FnOnce(Rows<'l, A>) -> Result<(Metrics, Rows<'l, A>), RunError>,
) -> Result<(Metrics, Option<Table>), RunError> {
    let (full_tx, full_rx) = sync_channel::<Vec<f64>>(CHANNEL_CHUNKS);
    let (empty_tx, empty_rx) = std::sync::mpsc::channel::<Vec<f64>>();
    std::thread::scope(|scope| {
        let writer = scope.spawn(move || -> std::io::Result<()> {
            let mut bytes = Vec::with_capacity(CHUNK * layout.len() * 24 + 256);
            let names: Vec<String> = layout.iter().map(LayoutColumn::name).collect();
            csv_header(&mut bytes, names.iter().map(String::as_str));
            let mut number = zmij::Buffer::new();
            loop {
                let mut chunk = match full_rx.try_recv() {
                    Ok(chunk) => chunk,
                    // Polled, not woken by each send: see `WRITER_POLL`.
                    Err(TryRecvError::Empty) => {
                        std::thread::park_timeout(WRITER_POLL);
                        continue;
                    }
                    Err(TryRecvError::Disconnected) => break,
                };
                for row in chunk.chunks_exact(layout.len()) {
                    csv_row(&mut bytes, &mut number, row.iter().copied());
                }
                out.write_all(&bytes)?;
                bytes.clear();
                chunk.clear();
                let _ = empty_tx.send(chunk);
            }
            out.write_all(&bytes)?;
            out.flush()
        });
        let rows =
            Rows::Csv { layout, chunk: Vec::with_capacity(CHUNK * layout.len()), full: full_tx, empty: empty_rx };
        let result = sim(rows).and_then(|(metrics, rows)| match rows {
            Rows::Csv { chunk, full, .. } => {
                let sent = if chunk.is_empty() { Ok(()) } else { full.send(chunk) };
                drop(full);
                sent.map(|()| metrics).map_err(|_| RunError::Write(anyhow!("writer stopped")))
            }
            _ => unreachable!("the CSV target keeps its channel"),
        });
        // The simulation's sender is gone either way, so the writer ends;
        // woken now, it need not wait for its next poll.
        writer.thread().unpark();
        let written = writer.join().unwrap_or_else(|_| Err(std::io::Error::other("the CSV writer panicked")));
        match (result, written) {
            (_, Err(e)) => Err(RunError::Write(anyhow::Error::new(e).context(format!("cannot write {name}")))),
            (Err(e), Ok(())) => Err(e),
            (Ok(metrics), Ok(())) => Ok((metrics, None)),
        }
    })
}

/// The columns of `trajectory.csv`, in order: time; true positions,
/// velocities, pressures (A and B per axis) and commands; reference and
/// error of the axes that have one; spool and acceleration; with
/// laboratory sensors what the controller saw (`_meas`, or `_est` for the
/// Kalman estimator's position, velocity and acceleration); the controllers' channels,
/// one channel at a time across the axes.
fn layout<const A: usize>(axes: &[Axis; A], sensors: &SensorModel) -> Vec<LayoutColumn<A>> {
    let mut cols: Vec<LayoutColumn<A>> = Vec::new();
    let mut add = |quantity, axis, value: Box<dyn Fn(&Record<A>) -> f64 + Send + Sync>| {
        cols.push(LayoutColumn { quantity, axis, value })
    };
    fn per_axis<const A: usize>(
        add: &mut impl FnMut(Quantity, Option<usize>, Box<dyn Fn(&Record<A>) -> f64 + Send + Sync>),
        quantity: Quantity,
        f: fn(&AxisRecord) -> f64,
    ) {
        for i in 0..A {
            add(quantity, Some(i), Box::new(move |r| f(&r.axes[i])));
        }
    }
    add(Quantity::Time, None, Box::new(|r| r.t));
    per_axis(&mut add, Quantity::Position, |a| a.truth.position);
    per_axis(&mut add, Quantity::Velocity, |a| a.truth.velocity);
    for i in 0..A {
        add(Quantity::PressureA, Some(i), Box::new(move |r| r.axes[i].truth.pressure_a));
        add(Quantity::PressureB, Some(i), Box::new(move |r| r.axes[i].truth.pressure_b));
    }
    per_axis(&mut add, Quantity::Command, |a| a.control.u);
    for (i, axis) in axes.iter().enumerate() {
        if axis.reference.range().is_some() {
            add(Quantity::Reference, Some(i), Box::new(move |r| r.axes[i].reference.map_or(f64::NAN, |x| x.position)));
            add(Quantity::Error, Some(i), Box::new(move |r| r.axes[i].error.unwrap_or(f64::NAN)));
        }
    }
    per_axis(&mut add, Quantity::Spool, |a| a.truth.spool);
    per_axis(&mut add, Quantity::Acceleration, |a| a.truth.acceleration);
    if sensors.estimates_state() {
        per_axis(&mut add, Quantity::EstimatedPosition, |a| a.measured.position);
        per_axis(&mut add, Quantity::EstimatedVelocity, |a| a.measured.velocity);
        per_axis(&mut add, Quantity::EstimatedAcceleration, |a| a.measured.acceleration.unwrap_or(f64::NAN));
        per_axis(&mut add, Quantity::MeasuredPressureA, |a| a.measured.pressure_a);
        per_axis(&mut add, Quantity::MeasuredPressureB, |a| a.measured.pressure_b);
    } else if *sensors != SensorModel::Ideal {
        per_axis(&mut add, Quantity::MeasuredPosition, |a| a.measured.position);
        per_axis(&mut add, Quantity::MeasuredVelocity, |a| a.measured.velocity);
        per_axis(&mut add, Quantity::MeasuredPressureA, |a| a.measured.pressure_a);
        per_axis(&mut add, Quantity::MeasuredPressureB, |a| a.measured.pressure_b);
    }
    for name in channel_names(axes) {
        for (i, axis) in axes.iter().enumerate() {
            if let Some(j) = axis.controller.channels().iter().position(|ch| ch.name == name) {
                add(Quantity::Channel(name), Some(i), Box::new(move |r| r.axes[i].control.channels[j]));
            }
        }
    }
    cols
}

/// The channel names of all axes, each once, in order of first appearance.
fn channel_names(axes: &[Axis]) -> Vec<&'static str> {
    let mut names: Vec<&'static str> = Vec::new();
    for ch in axes.iter().flat_map(|a| a.controller.channels()) {
        if !names.contains(&ch.name) {
            names.push(ch.name);
        }
    }
    names
}

fn axis_info(name: &str, axis: usize, controller: &Controller) -> AxisInfo {
    AxisInfo {
        axis: name.to_string(),
        controller: controller.name().to_string(),
        derived: controller
            .parameters()
            .into_iter()
            .map(|p| Derived { name: p.name, value: p.value, unit: p.unit.to_string() })
            .collect(),
        channels: controller
            .channels()
            .iter()
            .map(|ch| ChannelInfo {
                name: ch.name.to_string(),
                column: Quantity::Channel(ch.name).column(axis),
                unit: ch.unit.to_string(),
                description: ch.description.to_string(),
            })
            .collect(),
        valve_saturated_fraction: 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::csv_bytes;

    /// The streamed CSV has the bytes of the table in memory, thinned or not,
    /// and both carry the same metrics.
    #[test]
    fn the_streamed_csv_is_the_table_in_memory() {
        for (preset, every) in [("fig7-aflsc-lab-kalman", 1), ("fig4-flsc-lab", 3), ("single-rod-pid-step", 1000)] {
            let mut s = crate::scenario::load_preset(preset).unwrap();
            s.config.duration = 1.0;
            for (_, w) in &mut s.windows {
                w.start = w.start.min(0.5);
                w.end = w.end.min(1.0);
            }
            s.record_every = every;
            let table = run(&s).unwrap();
            let mut streamed = Vec::new();
            let (metrics, _) = run_to_csv(&s, &mut streamed, "memory").unwrap();
            assert_eq!(streamed, csv_bytes(&table.table).unwrap(), "{preset}");
            assert_eq!(metrics, table.metrics, "{preset}");
            assert_eq!(metrics.rows, table.table.rows(), "{preset}");
            assert_eq!(metrics, run_metrics(&s).unwrap(), "{preset}");
            assert_eq!(table.table.time().last(), Some(&1.0), "{preset}: the last row is the end");
        }
    }

    /// A writer that fails stops the run with its error, naming the file.
    #[test]
    fn a_failing_writer_stops_the_run_and_is_named() {
        struct Full;
        impl Write for Full {
            fn write(&mut self, _: &[u8]) -> std::io::Result<usize> {
                Err(std::io::Error::other("no space left on device"))
            }
            fn flush(&mut self) -> std::io::Result<()> {
                Ok(())
            }
        }
        let s = crate::scenario::load_preset("open-loop-sine").unwrap();
        let e = run_to_csv(&s, &mut Full, "o/trajectory.csv").unwrap_err().to_string();
        assert!(e.contains("cannot write o/trajectory.csv") && e.contains("no space left"), "{e}");
    }
}
