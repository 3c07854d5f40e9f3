//! Figures: time series in stacked panels, drawn with plotters to SVG, at
//! desktop width or at phone width with larger text, and rasterised from
//! the SVG to PNG by resvg at twice the pixels they are shown at.
//!
//! - [`figure`]: what a figure is (panels, lines, levels, bands, spans);
//! - [`render`]: drawing it to SVG, and to PNG through [`raster`];
//! - [`raster`]: SVG to PNG with the DejaVu Sans font shipped in `assets/`;
//! - [`crisp`]: the rasteriser's drawing, shapes on whole pixels filled
//!   directly;
//! - [`encode`]: the rasterised figure as a small, mostly indexed PNG;
//! - [`legend`]: each panel's legend, in a strip above its data;
//! - [`style`]: palette, dash patterns, tick labels, the pixel layout.

pub mod crisp;
pub mod encode;
pub mod figure;
pub mod legend;
pub mod raster;
pub mod render;
pub mod style;

pub use figure::{Band, Figure, Level, Line, Panel, Size, Span, min_max_decimate};
pub use render::{Drawn, png_size};
pub use style::{COLORS, Dash, GREY};
