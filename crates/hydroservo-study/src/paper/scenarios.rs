//! The paper's scenarios (model.md section 6) and the windows its claims
//! are measured over: the one table that the claims, the figures and the
//! report read.

use hydroservo::sim::metrics::Window;

/// One scenario of the paper.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperScenario {
    /// Preset name.
    pub id: &'static str,
    /// Label in legends.
    pub label: &'static str,
    /// The paper's figure, if it has one.
    pub figure: Option<&'static str>,
}

/// The scenarios of model.md section 6, in figure order.
pub const SCENARIOS: [PaperScenario; 6] = [
    PaperScenario { id: "fig2-flpc-sim", label: "FLPC, simulation (Fig. 2)", figure: Some("Fig. 2") },
    PaperScenario { id: "fig3-flsc-sim", label: "FLSC, simulation (Fig. 3)", figure: Some("Fig. 3") },
    PaperScenario { id: "fig4-flsc-lab", label: "FLSC, laboratory (Fig. 4)", figure: Some("Fig. 4") },
    PaperScenario { id: "fig6-aflsc-sim", label: "AFLSC, simulation (Fig. 6)", figure: Some("Fig. 6") },
    PaperScenario { id: "fig7-aflsc-lab", label: "AFLSC, laboratory (Fig. 7)", figure: Some("Fig. 7") },
    PaperScenario { id: "linear-sim", label: "linear P, simulation", figure: None },
];

/// The scenario with preset name `id`.
pub fn scenario(id: &str) -> Option<&'static PaperScenario> {
    SCENARIOS.iter().find(|s| s.id == id)
}

/// Legend label of a run: the paper's label, or the preset name.
pub fn label(id: &str) -> String {
    scenario(id).map_or_else(|| id.to_string(), |s| s.label.to_string())
}

/// Window of the RMS claims \[s\]: after the start-up transient.
pub const SETTLED: Window = Window { start: 1.0, end: 12.0 };
/// Window after the 50 kg payload step of Fig. 2 \[s\].
pub const AFTER_STEP: Window = Window { start: 6.0, end: 12.0 };
/// The last reference period \[s\].
pub const LAST_PERIOD: Window = Window { start: 9.0, end: 12.0 };

/// `[start, end] s`.
pub fn window_text(w: Window) -> String {
    format!("[{}, {}] s", w.start, w.end)
}

/// The statistic a claim measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stat {
    /// RMS of e.
    Rms,
    /// max |e|.
    MaxAbs,
}

/// What one claim of model.md section 7 measures: on which run, over which
/// window. `claims` holds the thresholds; this table is for drawing them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClaimWindow {
    /// The claim's id without the cylinder, e.g. `"4a"`.
    pub id: &'static str,
    /// The run it measures.
    pub scenario: &'static str,
    /// The window the statistic is taken over \[s\].
    pub window: Window,
    /// The statistic of the error e it measures.
    pub stat: Stat,
    /// The run whose statistic sets the threshold, for a claim relative to
    /// another run (claim 3: at least 5 × FLSC's RMS in simulation).
    pub reference: Option<&'static str>,
}

/// Every claim's measured run and window, in the order of model.md section 7.
pub const CLAIM_WINDOWS: [ClaimWindow; 8] = [
    ClaimWindow { id: "1a", scenario: "fig2-flpc-sim", window: SETTLED, stat: Stat::Rms, reference: None },
    ClaimWindow { id: "1b", scenario: "fig2-flpc-sim", window: AFTER_STEP, stat: Stat::MaxAbs, reference: None },
    ClaimWindow { id: "2", scenario: "fig3-flsc-sim", window: SETTLED, stat: Stat::Rms, reference: None },
    ClaimWindow {
        id: "3",
        scenario: "fig4-flsc-lab",
        window: SETTLED,
        stat: Stat::Rms,
        reference: Some("fig3-flsc-sim"),
    },
    ClaimWindow { id: "4a", scenario: "fig7-aflsc-lab", window: LAST_PERIOD, stat: Stat::MaxAbs, reference: None },
    ClaimWindow {
        id: "4b",
        scenario: "fig7-aflsc-lab",
        window: SETTLED,
        stat: Stat::Rms,
        reference: Some("fig4-flsc-lab"),
    },
    ClaimWindow {
        id: "5",
        scenario: "fig6-aflsc-sim",
        window: SETTLED,
        stat: Stat::Rms,
        reference: Some("fig3-flsc-sim"),
    },
    ClaimWindow { id: "6", scenario: "linear-sim", window: SETTLED, stat: Stat::Rms, reference: Some("fig3-flsc-sim") },
];

/// The claim windows measured on run `id`.
pub fn claim_windows(id: &str) -> impl Iterator<Item = &'static ClaimWindow> + '_ {
    CLAIM_WINDOWS.iter().filter(move |c| c.scenario == id)
}
