//! SVG to PNG: a figure's SVG rasterised by resvg, its text shaped and
//! kerned with the DejaVu Sans font shipped in `assets/` (never a system
//! font), then encoded as a small PNG.
//!
//! A figure is mostly white with strokes of a few colours, so its pixels
//! take few distinct values: where they fit a 256-colour palette the PNG
//! is indexed, losslessly; otherwise the antialiasing shades are rounded
//! a little until they do (a change of at most a few levels in 255, not
//! visible on a line's edge), and only a figure that still has more
//! colours stays RGB.

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};
use std::sync::{Arc, LazyLock};

use anyhow::{Context, Result, anyhow};
use resvg::tiny_skia::{Pixmap, Transform};
use resvg::usvg::{self, FontdbResolver, fontdb};

use super::style::FONT_BYTES;

/// The family the bundled font is known by.
pub const FAMILY: &str = "DejaVu Sans";

/// Fonts for text: the bundled DejaVu Sans, also standing for the generic
/// families, so that `sans-serif` or a missing family render the same.
static FONTS: LazyLock<FontdbResolver> = LazyLock::new(|| {
    FontdbResolver::new(|| {
        let mut db = fontdb::Database::new();
        db.load_font_source(fontdb::Source::Binary(Arc::new(FONT_BYTES)));
        db.set_sans_serif_family(FAMILY);
        db.set_serif_family(FAMILY);
        db.set_monospace_family(FAMILY);
        db
    })
});

/// `svg` read with the bundled font: its text laid out as resvg draws it
/// (the boxes of [`usvg::Text::abs_bounding_box`] say where).
pub fn parse(svg: &str) -> Result<usvg::Tree> {
    let options = usvg::Options { font_family: FAMILY.to_string(), ..usvg::Options::default() };
    let resolvers = usvg::Resolvers { font: &*FONTS, ..usvg::Resolvers::default() };
    usvg::Tree::from_str(svg, &options, &resolvers).context("reading the figure's SVG")
}

/// `svg` drawn at `scale` device pixels per SVG pixel on white, as PNG bytes.
pub fn svg_to_png(svg: &str, scale: f32) -> Result<Vec<u8>> {
    let tree = parse(svg)?;
    let size = tree.size();
    let (w, h) = ((size.width() * scale).round() as u32, (size.height() * scale).round() as u32);
    let mut pixmap = Pixmap::new(w.max(1), h.max(1)).ok_or_else(|| anyhow!("no {w}×{h} image"))?;
    pixmap.fill(resvg::tiny_skia::Color::WHITE);
    resvg::render(&tree, Transform::from_scale(scale, scale), &mut pixmap.as_mut());
    encode(pixmap.data(), pixmap.width(), pixmap.height())
}

/// PNG bytes of an opaque image, RGBA (premultiplied, which opaque is
/// plain), indexed where its colours allow.
pub fn encode(rgba: &[u8], w: u32, h: u32) -> Result<Vec<u8>> {
    match palette(rgba) {
        Some((colours, indices)) => write_png(w, h, Some(&colours), &indices),
        None => {
            let rgb: Vec<u8> = rgba.chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]).collect();
            write_png(w, h, None, &rgb)
        }
    }
}

/// The image as at most 256 colours and one index per pixel: exact if it
/// has that few, else with each channel rounded to a coarser step (2, 4,
/// then 8 levels) until it does; `None` if even that has more.
fn palette(rgba: &[u8]) -> Option<(Vec<[u8; 3]>, Vec<u8>)> {
    // Each pixel's exact colour, by number; runs of one colour (most of a
    // figure is white) cost no look-up.
    let mut ids: HashMap<u32, u16, BuildHasherDefault<Mix>> = HashMap::default();
    let mut exact: Vec<[u8; 3]> = Vec::new();
    let mut of_pixel: Vec<u16> = Vec::with_capacity(rgba.len() / 4);
    let mut last = (u32::MAX, 0u16);
    for p in rgba.chunks_exact(4) {
        let key = u32::from_le_bytes([p[0], p[1], p[2], 0]);
        if key != last.0 {
            let next = u16::try_from(exact.len()).ok()?;
            let id = *ids.entry(key).or_insert_with(|| {
                exact.push([p[0], p[1], p[2]]);
                next
            });
            last = (key, id);
        }
        of_pixel.push(last.1);
    }
    'coarser: for shift in 0..=3u32 {
        let round = |c: u8| -> u8 {
            let step = 1u16 << shift;
            // To the nearest multiple of the step, 255 kept as 255.
            ((u16::from(c) + step / 2) / step * step).min(255) as u8
        };
        let mut index: HashMap<[u8; 3], u8> = HashMap::with_capacity(256);
        let mut colours: Vec<[u8; 3]> = Vec::with_capacity(256);
        let mut lut = Vec::with_capacity(exact.len());
        for c in &exact {
            let q = c.map(round);
            let i = match index.get(&q) {
                Some(i) => *i,
                None if colours.len() < 256 => {
                    index.insert(q, colours.len() as u8);
                    colours.push(q);
                    (colours.len() - 1) as u8
                }
                None => continue 'coarser,
            };
            lut.push(i);
        }
        return Some((colours, of_pixel.iter().map(|i| lut[usize::from(*i)]).collect()));
    }
    None
}

/// A hasher for the colour look-up: one multiply and a shift, where the
/// standard one spent a tenth of `reproduce`'s time.
#[derive(Default)]
struct Mix(u64);

impl Hasher for Mix {
    fn finish(&self) -> u64 {
        self.0 ^ (self.0 >> 29)
    }

    fn write(&mut self, bytes: &[u8]) {
        for b in bytes {
            self.write_u32(u32::from(*b));
        }
    }

    fn write_u32(&mut self, v: u32) {
        self.0 = (self.0 ^ u64::from(v)).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    }
}

fn write_png(w: u32, h: u32, palette: Option<&[[u8; 3]]>, data: &[u8]) -> Result<Vec<u8>> {
    let mut out = Vec::new();
    let mut enc = png::Encoder::new(&mut out, w, h);
    match palette {
        Some(p) => {
            enc.set_color(png::ColorType::Indexed);
            enc.set_palette(p.as_flattened().to_vec());
        }
        None => enc.set_color(png::ColorType::Rgb),
    }
    enc.set_depth(png::BitDepth::Eight);
    // Level 3 of 9: for these figures 4 % larger than level 6, in two
    // thirds of the time (deflate is most of the rasterising).
    enc.set_deflate_compression(png::DeflateCompression::Level(3));
    enc.set_filter(png::Filter::Adaptive);
    let mut writer = enc.write_header().context("PNG header")?;
    writer.write_image_data(data).context("PNG data")?;
    writer.finish().context("PNG end")?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rgba(rgb: &[[u8; 3]]) -> Vec<u8> {
        rgb.iter().flat_map(|p| [p[0], p[1], p[2], 255]).collect()
    }

    #[test]
    fn too_many_colours_stay_rgb() {
        let rgb: Vec<[u8; 3]> = (0..65536u32).map(|i| [(i % 256) as u8, (i / 256) as u8, (i % 7) as u8 * 40]).collect();
        assert!(palette(&rgba(&rgb)).is_none());
        let png = encode(&rgba(&rgb), 256, 256).unwrap();
        assert_eq!(png[25], 2, "colour type RGB");
    }

    #[test]
    fn few_colours_are_indexed_exactly() {
        let rgb: Vec<[u8; 3]> = (0..100u8).map(|i| [i, 255 - i, 7]).collect();
        let (colours, indices) = palette(&rgba(&rgb)).unwrap();
        assert_eq!(colours.len(), 100);
        assert!(rgb.iter().zip(&indices).all(|(p, i)| colours[*i as usize] == *p));
    }

    #[test]
    fn many_colours_are_rounded_a_little() {
        let rgb: Vec<[u8; 3]> = (0..2048u32).map(|i| [(i % 64) as u8 * 4, (i / 64) as u8, 0]).collect();
        let (colours, indices) = palette(&rgba(&rgb)).unwrap();
        assert!(colours.len() <= 256);
        for (p, i) in rgb.iter().zip(&indices) {
            let q = colours[*i as usize];
            assert!((0..3).all(|k| (i16::from(p[k]) - i16::from(q[k])).abs() <= 4), "{p:?} became {q:?}");
        }
    }

    #[test]
    fn text_renders_with_the_bundled_font() {
        let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" width="80" height="20"><text x="2" y="15" font-family="sans-serif" font-size="14">claim</text></svg>"#;
        let png = svg_to_png(svg, 2.0).unwrap();
        let decoder = png::Decoder::new(std::io::Cursor::new(png));
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!((info.width, info.height), (160, 40));
        assert!(buf.iter().any(|b| *b != buf[0]), "some text is drawn");
    }
}
