//! Everything the reproduction's report shows.

use std::collections::BTreeMap;

use hydroservo_study::paper::Claim;
use hydroservo_study::run::RunOutput;
use hydroservo_study::scenario::Scenario;

use super::provenance::Provenance;
use crate::html::{FigureRef, Links};

/// Measured within this fraction of its threshold, a claim is flagged thin.
pub const THIN_MARGIN: f64 = 0.10;

/// How the trajectories were decimated for `trajectory.csv`: per run, the
/// rows written and the samples simulated.
#[derive(Debug, Clone)]
pub struct Decimation {
    /// The rate the rows were thinned to \[Hz\].
    pub rate_hz: f64,
    /// Per scenario id, `(rows written, samples simulated)`.
    pub rows: BTreeMap<String, (usize, usize)>,
}

/// Everything the report shows.
pub struct Inputs<'a> {
    /// The claim scenarios, validated, by preset id.
    pub scenarios: &'a BTreeMap<String, Scenario>,
    /// Their runs, by preset id.
    pub runs: &'a BTreeMap<String, RunOutput>,
    /// The paper's claims, per cylinder.
    pub claims: &'a [Claim],
    /// hydroservo's own claims, beyond the paper.
    pub beyond: &'a [Claim],
    /// Per scenario id, its figures.
    pub run_figures: &'a BTreeMap<String, Vec<FigureRef>>,
    /// Per claim id (`"4a"`), its zoom.
    pub claim_figures: &'a BTreeMap<String, FigureRef>,
    /// The comparison figures (every figure but the claims' zooms), in order.
    pub comparisons: &'a [FigureRef],
    /// How the page refers to its figures and files.
    pub links: &'a Links,
    /// How each run's `trajectory.csv` was thinned.
    pub decimation: &'a Decimation,
    /// What produced the report.
    pub provenance: &'a Provenance,
    /// The reference robot and the AFLSC loop, SVG documents.
    pub robot_svg: &'a str,
    /// The AFLSC loop's block diagram, an SVG document.
    pub block_svg: &'a str,
}
