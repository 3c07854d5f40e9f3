//! What the paper says about each of its figures, quoted from its text,
//! with the numbers it gives: the left column of "the paper beside us".

/// One of the paper's figures.
pub struct PaperFigure {
    /// `"Fig. 2"`.
    pub figure: &'static str,
    /// The scenario that reruns it, if one does.
    pub scenario: Option<&'static str>,
    /// The paper's caption, verbatim.
    pub caption: &'static str,
    /// Sentences of its text about the figure, verbatim.
    pub words: &'static [&'static str],
    /// The numbers its text gives for the figure, in our notation.
    pub numbers: &'static str,
    /// Which error the paper's figure can show.
    pub error_shown: &'static str,
}

/// Figures 1 to 7 of the paper.
pub const FIGURES: [PaperFigure; 7] = [
    PaperFigure {
        figure: "Fig. 1",
        scenario: None,
        caption: "3D illustration of the hydraulic servo robot used as test case.",
        words: &[
            "The system considered in this paper is a two degrees-of-freedom rotary arm manipulator with a high-frequency servo valve controlled hydraulic cylinder driving each link.",
        ],
        numbers: "none: the paper gives no dimension, mass or valve size.",
        error_shown: "",
    },
    PaperFigure {
        figure: "Fig. 2",
        scenario: Some("fig2-flpc-sim"),
        caption: "Simulated errors of HSS 1 and HSS 2 using the FLPC. A mass step of 50 [kg] is applied after 6 [s].",
        words: &[
            "The errors are plotted when applying a sinusoidal reference input for both the two cylinders, making these move from one end position to the other and back in three seconds.",
            "a stepwise increase in the tool centre point mass by 50 [kg] has no significant influence on the resulting position tracking error response.",
        ],
        numbers: "+50 kg at t = 6 s; period 3 s; no error values.",
        error_shown: "simulated, so the true error",
    },
    PaperFigure {
        figure: "Fig. 3",
        scenario: Some("fig3-flsc-sim"),
        caption: "Simulated errors of HSS 1 and HSS 2 using the FLSC.",
        words: &[
            "Adjusting the controller parameters based on pole placement, with the desired pole locations being σ = −100 ± 40i, simulated position tracking errors are shown in Figure 3.",
            "The controller showed very good performance in the simulation",
        ],
        numbers: "poles −100 ± 40i; no error values.",
        error_shown: "simulated, so the true error",
    },
    PaperFigure {
        figure: "Fig. 4",
        scenario: Some("fig4-flsc-lab"),
        caption: "Errors of HSS 1 and HSS 2 using the FLSC on the laboratory setup.",
        words: &[
            "Implementation of the algorithm showed sensitivity to noise in both the position and pressure signals, why both of these had to be filtered using second-order digitally implemented filters.",
            "the poles were placed as σ = −20 ± 20i, which degraded the performance of the controller.",
            "the measured tracking errors are approximately an order of magnitude larger than the simulated due to the readjusted controller parameters.",
        ],
        numbers: "poles −20 ± 20i; second-order filters; “approximately an order of magnitude” (about 10×) above Fig. 3.",
        error_shown: "measured in the laboratory, so the error of the filtered sensor signal",
    },
    PaperFigure {
        figure: "Fig. 5",
        scenario: None,
        caption: "Block diagram of the system using the AFLSC.",
        words: &["A schematic illustration of the implementation is shown in fig. 5."],
        numbers: "none.",
        error_shown: "",
    },
    PaperFigure {
        figure: "Fig. 6",
        scenario: Some("fig6-aflsc-sim"),
        caption: "Simulated errors of HSS 1 and HSS 2 using the AFLSC.",
        words: &["As seen from the results the performance of the AFLSC is very good"],
        numbers: "no error values.",
        error_shown: "simulated, so the true error",
    },
    PaperFigure {
        figure: "Fig. 7",
        scenario: Some("fig7-aflsc-lab"),
        caption: "Errors of HSS 1 and HSS 2 using the AFLSC on the laboratory setup.",
        words: &[
            "the steady-state errors on both cylinder pistons are limited to ±0.5 mm.",
            "From the position tracking errors, shown in fig. 7, it may be seen that it is very chattered, due to the velocity signal being obtained by differentiating the position signal and filtering.",
        ],
        numbers: "steady-state |e| ≤ 0.5 mm on both cylinders.",
        error_shown: "measured in the laboratory, so the error of the filtered sensor signal",
    },
];
