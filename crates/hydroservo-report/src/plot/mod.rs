//! Figures: time series in stacked panels, drawn with plotters to PNG and
//! SVG, at desktop width or at phone width with larger text.
//!
//! - [`figure`]: what a figure is (panels, lines, levels, bands, spans);
//! - [`render`]: drawing it, with the DejaVu Sans font shipped in `assets/`;
//! - [`legend`]: each panel's legend, in a strip above its data;
//! - [`style`]: palette, dash patterns, tick labels, the pixel layout.

pub mod figure;
pub mod legend;
pub mod render;
pub mod style;

pub use figure::{Band, Figure, Level, Line, Panel, Size, Span, min_max_decimate};
pub use style::{COLORS, Dash, GREY};
