//! hydroservo's pages: the figures, the paper's reproduction report, and
//! the pages of `analyze` and `sweep`, drawn from the results of
//! `hydroservo-study`.
//!
//! - [`plot`]: figures as data, drawn to PNG and SVG at desktop and phone size;
//! - [`format`](mod@format), [`html`], [`style`]: numbers and units as an engineer
//!   writes them, the HTML the pages share, their stylesheet;
//! - [`interactive`]: zoomable charts drawn in the browser by the vendored uPlot;
//! - [`figures`], [`schematic`]: the reproduction's figures, the robot to
//!   scale and the AFLSC block diagram;
//! - [`reproduction`]: `report.html`; [`reproduce`]: the whole reproduction;
//! - [`analysis`]: `analysis.html` and its figures;
//! - [`sweep`]: a sweep's figures and `sweep.html`;
//! - [`identify`]: `identify.html`, with `identify.json` and `fitted.toml`.
//!
//! Modules import one way: `format` ← `plot`, `html`, `style`, `interactive` ← `figures`,
//! `schematic` ← `reproduction`, `analysis`, `sweep`, `identify` ← `reproduce`.

#![deny(missing_docs)]

pub mod analysis;
pub mod figures;
pub mod format;
pub mod html;
pub mod identify;
pub mod interactive;
pub mod plot;
pub mod reproduce;
pub mod reproduction;
pub mod schematic;
pub mod style;
pub mod sweep;
