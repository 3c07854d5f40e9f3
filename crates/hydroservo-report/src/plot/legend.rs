//! The legend of a panel: entries for its lines, levels, bands and shaded
//! windows, laid out in the strip above the plotting area so that no entry
//! covers data.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::figure::{Band, Level, Line, Panel, Span};
use super::style::{Dash, FONT, GREY, Layout};

/// A legend entry: what its swatch looks like and its text.
pub enum Entry<'a> {
    /// A line and its dash pattern.
    Line(&'a Line, Dash),
    /// A horizontal level.
    Level(&'a Level),
    /// A horizontal band.
    Band(&'a Band),
    /// A shaded time window.
    Span(&'a Span),
}

impl Entry<'_> {
    /// The entry's text.
    pub fn label(&self) -> &str {
        match self {
            Entry::Line(l, _) => &l.label,
            Entry::Level(l) => &l.label,
            Entry::Band(b) => &b.label,
            Entry::Span(s) => &s.label,
        }
    }
}

/// The legend entries of panel `p`: its lines, levels, bands and shaded
/// windows in that order, those with an empty label left out.
pub fn legend_entries(p: &Panel) -> Vec<Entry<'_>> {
    let mut v: Vec<Entry> = p
        .lines
        .iter()
        .enumerate()
        .filter(|(_, l)| !l.label.is_empty())
        .map(|(k, l)| Entry::Line(l, p.dash(k)))
        .collect();
    v.extend(p.levels.iter().filter(|l| !l.label.is_empty()).map(Entry::Level));
    v.extend(p.bands.iter().filter(|b| !b.label.is_empty()).map(Entry::Band));
    v.extend(p.spans.iter().filter(|s| !s.label.is_empty()).map(Entry::Span));
    v
}

/// Draws `entries` in the legend strip `strip`, at the places and on the
/// rows that `layout` gives them.
pub fn draw_legend<DB: DrawingBackend>(
    strip: &DrawingArea<DB, Shift>,
    entries: &[Entry],
    layout: &Layout,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let font = (FONT, layout.font(16)).into_font().color(&BLACK);
    let swatch = layout.px(30) as i32;
    let row_h = layout.legend_line() as i32;
    let labels: Vec<&str> = entries.iter().map(Entry::label).collect();
    let (places, _) = layout.legend_places(&labels);
    for (e, (x, row, lines)) in entries.iter().zip(places) {
        let (x, y) = (x as i32, layout.px(6) as i32 + row as i32 * row_h);
        let mid = y + row_h / 2 - layout.px(2) as i32;
        let h = layout.px(7) as i32;
        match e {
            Entry::Line(l, dash) => swatch_line(strip, (x, mid), swatch, l.color, l.width.max(2), *dash, layout)?,
            Entry::Level(l) => swatch_line(strip, (x, mid), swatch, l.color, 2, l.dash, layout)?,
            Entry::Band(b) => {
                strip.draw(&Rectangle::new([(x, mid - h), (x + swatch, mid + h)], b.color.mix(0.3).filled()))?
            }
            Entry::Span(_) => {
                strip.draw(&Rectangle::new([(x, mid - h), (x + swatch, mid + h)], GREY.mix(0.25).filled()))?
            }
        }
        for (k, line) in lines.into_iter().enumerate() {
            let pos = (x + swatch + layout.px(8) as i32, y + layout.px(2) as i32 + k as i32 * row_h);
            strip.draw(&Text::new(line, pos, font.clone()))?;
        }
    }
    Ok(())
}

fn swatch_line<DB: DrawingBackend>(
    strip: &DrawingArea<DB, Shift>,
    (x, y): (i32, i32),
    len: i32,
    color: RGBColor,
    width: u32,
    dash: Dash,
    layout: &Layout,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let style = color.stroke_width(layout.px(width));
    match dash.pattern() {
        None => strip.draw(&PathElement::new(vec![(x, y), (x + len, y)], style)),
        Some((on, off)) => {
            let (on, off) = (layout.px(on) as i32, layout.px(off) as i32);
            let mut a = x;
            while a < x + len {
                strip.draw(&PathElement::new(vec![(a, y), ((a + on).min(x + len), y)], style))?;
                a += on + off;
            }
            Ok(())
        }
    }
}
