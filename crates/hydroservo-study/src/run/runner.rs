//! Running a validated scenario on its concrete plant, its rows kept in
//! memory, dropped, or streamed to `trajectory.csv` as they are simulated.

use std::io::Write;
use std::time::{Duration, Instant};

use hydroservo::plant::cylinder::CavitationModel;
use hydroservo::plant::{AxisStart, Plant, PlantVisitor};
use hydroservo::sim::closed_loop::{Axis, simulate_into};

use super::error::RunError;
use super::layout::{PlantColumns, layout};
use super::metrics::Metrics;
use super::recorder::Recorder;
use super::rows::{Rows, stream_csv};
use crate::scenario::Scenario;
use crate::table::Table;

/// A finished run.
#[derive(Debug, Clone)]
pub struct RunOutput {
    /// The trajectory's columns: every `record_every`-th sample and the last.
    pub table: Table,
    /// What `metrics.json` holds, from every sample.
    pub metrics: Metrics,
    /// Wall-clock time the run took.
    pub elapsed: Duration,
}

/// Runs `s` to the end, or to the first failure, keeping its rows (every
/// `record_every`-th sample and the last) in memory.
pub fn run(s: &Scenario) -> Result<RunOutput, RunError> {
    let start = Instant::now();
    let (metrics, table) = s.plant.visit(Runner { s, target: Target::Table })?;
    Ok(RunOutput { table: table.unwrap_or_default(), metrics, elapsed: start.elapsed() })
}

/// Runs `s` for its metrics alone: no rows are kept.
pub fn run_metrics(s: &Scenario) -> Result<Metrics, RunError> {
    s.plant.visit(Runner { s, target: Target::None }).map(|(m, _)| m)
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
        let start: [AxisStart; A] = std::array::from_fn(|i| s.axes[i].start);
        let x0 = plant.start_state(0.0, &start)?;
        let columns = PlantColumns {
            supply_state: !plant.supply_states().is_empty(),
            deficits: std::array::from_fn(|i| plant.actuator(i).cylinder.cavitation.model == CavitationModel::Deficit),
        };
        let layout = layout(&axes, &s.sensors, columns);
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::csv::csv_bytes;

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
