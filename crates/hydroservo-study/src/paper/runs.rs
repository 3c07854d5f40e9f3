//! The runs the claims are checked on: the paper's scenarios and those of
//! hydroservo's own claims beyond it, in parallel, each handed as it
//! finishes to the caller (which writes its files and draws its figures on
//! the same worker), and every claim evaluated on them.
//!
//! A reproduction's `trajectory.csv` keeps every k-th sample (about
//! [`CSV_RATE_HZ`]): metrics, claims and figures use every sample, in memory.

use std::collections::BTreeMap;
use std::path::Path;

use anyhow::anyhow;
use rayon::prelude::*;

use super::beyond;
use super::claims::{self, Claim};
use super::scenarios::SCENARIOS;
use crate::error::{Error, Res};
use crate::progress::Progress;
use crate::run::{RunOutput, run, stage_run};
use crate::scenario::{Scenario, load_preset};
use crate::staging::Staged;
use crate::table::{Column, Quantity, Table};
use crate::workers::pool;

/// Rate of the rows a reproduction writes to each `trajectory.csv` \[Hz\]:
/// above twice the 80 Hz laboratory limit cycle, and small enough that the
/// whole output stays well under 20 MB.
pub const CSV_RATE_HZ: f64 = 200.0;

/// Rows of `trajectory.csv` at most for a run beyond the paper, which has
/// no figures of its own: the 60 s run would otherwise write 12,000.
pub const BEYOND_ROWS: usize = 600;

/// The presets the claims are measured on: the paper's, then those beyond it.
pub fn claim_presets() -> impl Iterator<Item = &'static str> {
    SCENARIOS.iter().map(|p| p.id).chain(beyond::SCENARIOS)
}

/// The claim presets, validated, by name.
pub fn claim_scenarios() -> Res<BTreeMap<String, Scenario>> {
    claim_presets().map(|id| Ok((id.to_string(), load_preset(id)?))).collect()
}

/// Runs every scenario on `jobs` worker threads (one per core for `None`).
/// `after` gets each finished run on the worker that ran it and returns
/// what is kept of it; the first failure in name order is the one reported.
///
/// The runs start longest first, each worker taking the next as it comes
/// free: started in name order, the 60 s run beyond the paper began near
/// the end and ran alone while the other core waited for it.
pub fn run_all<T: Send>(
    scenarios: &BTreeMap<String, Scenario>,
    jobs: Option<usize>,
    progress: &dyn Progress,
    after: impl Fn(&Scenario, RunOutput) -> anyhow::Result<T> + Sync,
) -> Result<BTreeMap<String, T>, Error> {
    let pool = pool(jobs)?;
    let mut longest_first: Vec<(&String, &Scenario)> = scenarios.iter().collect();
    longest_first.sort_by(|a, b| right_hand_sides(b.1).total_cmp(&right_hand_sides(a.1)));
    let mut results: Vec<(String, anyhow::Result<T>)> = pool.install(|| {
        longest_first
            .into_iter()
            .par_bridge()
            .map(|(id, s)| {
                let done = run(s).map_err(|e| anyhow!("scenario {}: {e}", s.name)).and_then(|r| after(s, r));
                progress.advance();
                progress.message(id);
                (id.clone(), done)
            })
            .collect()
    });
    results.sort_by(|a, b| a.0.cmp(&b.0));
    results.into_iter().map(|(id, r)| r.map(|t| (id, t)).map_err(Error::Run)).collect()
}

/// A run's cost in right-hand sides of its plant, to order the runs by:
/// samples times evaluations per sample, the adaptive method counted at
/// its six per step and one step per sample (its fewest).
fn right_hand_sides(s: &Scenario) -> f64 {
    let c = &s.config;
    let per_sample = c.integrator.evaluations_per_sample().unwrap_or(6);
    c.duration * c.sample_rate * per_sample as f64
}

/// Every claim, the paper's first, then those beyond it.
pub fn evaluate_all(runs: &BTreeMap<String, RunOutput>) -> anyhow::Result<Vec<Claim>> {
    let mut all = claims::evaluate(runs)?;
    all.extend(beyond::evaluate(runs)?);
    Ok(all)
}

/// Every `every`-th row of `table`, from the first. A reproduction's
/// thinned table goes without the reference's derivatives: they serve a
/// replay of the controller, which needs every sample (`hydroservo run`
/// writes them).
pub fn decimate(table: &Table, every: usize) -> Table {
    let every = every.max(1);
    let replay_only = |q: Quantity| {
        matches!(q, Quantity::ReferenceVelocity | Quantity::ReferenceAcceleration | Quantity::ReferenceJerk)
    };
    Table {
        columns: table
            .columns
            .iter()
            .filter(|c| every == 1 || !replay_only(c.quantity))
            .map(|c| Column {
                name: c.name.clone(),
                quantity: c.quantity,
                axis: c.axis,
                values: c.values.iter().copied().step_by(every).collect(),
            })
            .collect(),
    }
}

/// Rows to skip for [`CSV_RATE_HZ`] at `sample_rate`.
pub fn csv_stride(sample_rate: f64) -> usize {
    (sample_rate / CSV_RATE_HZ).round().max(1.0) as usize
}

/// Stages a reproduction's files of run `result` of `s` in `dir`: its
/// thinned `trajectory.csv`, `metrics.json` and `scenario.toml`. Returns
/// the rows written.
pub fn stage_run_files(staged: &mut Staged, dir: &Path, s: &Scenario, result: &RunOutput) -> anyhow::Result<usize> {
    let mut stride = csv_stride(s.config.sample_rate);
    if beyond::SCENARIOS.contains(&s.name.as_str()) {
        stride = stride.max(result.table.rows().div_ceil(BEYOND_ROWS));
    }
    // Thinned straight from the run's table: no copy of its every sample.
    let thin =
        RunOutput { table: decimate(&result.table, stride), metrics: result.metrics.clone(), elapsed: result.elapsed };
    stage_run(staged, dir, s, &thin)?;
    Ok(thin.table.rows())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::table::Quantity;

    #[test]
    fn decimation_keeps_every_kth_row_from_the_first() {
        let mut t = Table::default();
        t.push(Quantity::Time, None, (0..=10).map(f64::from).collect());
        t.push(Quantity::Error, Some(0), (0..=10).map(|k| f64::from(k) * 2.0).collect());
        let d = decimate(&t, 5);
        assert_eq!(d.time(), &[0.0, 5.0, 10.0]);
        assert_eq!(d.axis(Quantity::Error, 0).unwrap(), &[0.0, 10.0, 20.0]);
        assert_eq!(d.columns[1].name, "e1");
        assert_eq!(csv_stride(5000.0), 25);
        assert_eq!(csv_stride(1000.0), 5);
        assert_eq!(csv_stride(100.0), 1);
    }

    #[test]
    fn runs_are_costed_by_their_right_hand_sides() {
        let all = claim_scenarios().unwrap();
        // fig7: 12 s at 1 kHz, RK4 with 5 substeps, 4 x 5 per sample.
        assert_eq!(right_hand_sides(&all["fig7-aflsc-lab"]), 12.0 * 1000.0 * 20.0);
        // fig3: 12 s at 5 kHz, Heun with one step, 2 per sample.
        assert_eq!(right_hand_sides(&all["fig3-flsc-sim"]), 12.0 * 5000.0 * 2.0);
        // The 60 s run beyond the paper is the longest: it starts first.
        let longest = all.iter().max_by(|a, b| right_hand_sides(a.1).total_cmp(&right_hand_sides(b.1))).unwrap();
        assert_eq!(longest.0, "fig7-aflsc-lab-60s");
    }
}
