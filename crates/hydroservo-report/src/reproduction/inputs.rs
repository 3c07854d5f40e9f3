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
    pub rate_hz: f64,
    pub rows: BTreeMap<String, (usize, usize)>,
}

/// Everything the report shows.
pub struct Inputs<'a> {
    pub scenarios: &'a BTreeMap<String, Scenario>,
    pub runs: &'a BTreeMap<String, RunOutput>,
    pub claims: &'a [Claim],
    /// hydroservo's own claims, beyond the paper.
    pub beyond: &'a [Claim],
    /// Per scenario id, its figures.
    pub run_figures: &'a BTreeMap<String, Vec<FigureRef>>,
    /// Per claim id (`"4a"`), its zoom.
    pub claim_figures: &'a BTreeMap<String, FigureRef>,
    pub comparisons: &'a [FigureRef],
    pub links: &'a Links,
    pub decimation: &'a Decimation,
    pub provenance: &'a Provenance,
    /// The reference robot and the AFLSC loop, SVG documents.
    pub robot_svg: &'a str,
    pub block_svg: &'a str,
}
