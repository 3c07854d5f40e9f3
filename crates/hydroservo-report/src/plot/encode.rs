//! A rasterised figure as a small PNG, quickly.
//!
//! A figure is mostly white with strokes of a few colours, so its pixels
//! take few distinct values: where they fit a 256-colour palette the PNG
//! is indexed, losslessly; otherwise the antialiasing shades are rounded
//! a little until they do (a change of at most a few levels in 255, not
//! visible on a line's edge), and only a figure that still has more
//! colours stays RGB.
//!
//! Rows are filtered against the row above (most rows repeat most of the
//! one above, which the filter turns into runs of zeros) and deflated at
//! level 2 by zlib-rs, its fast matcher: the 72 figures of `reproduce` take
//! 5.6 MB, 5 % more than at level 4 and 7 % more than adaptive filtering
//! and miniz's level 3 gave, and deflating them takes 6.5 % of
//! `reproduce`'s CPU where level 4 took 11 %.

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};
use std::sync::{Mutex, PoisonError};

use anyhow::{Context, Result};

/// PNG bytes of an opaque image, RGBA (premultiplied, which opaque is
/// plain), indexed where its colours allow.
pub fn encode(rgba: &[u8], w: u32, h: u32) -> Result<Vec<u8>> {
    SCRATCH.with(|indices| match palette_into(rgba, w as usize, indices) {
        Some(colours) => write_png(w, h, Some(&colours), indices),
        None => {
            indices.clear();
            indices.extend(rgba.chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]));
            write_png(w, h, None, indices)
        }
    })
}

/// Large buffers kept from one figure to the next: a new one costs the
/// system a page fault and a zeroing for every 4 KiB of it. At most
/// [`Pool::KEEP`] are kept, enough for every worker of a 2- or 4-core
/// machine.
pub(crate) struct Pool(Mutex<Vec<Vec<u8>>>);

impl Pool {
    const KEEP: usize = 4;

    pub(crate) const fn new() -> Self {
        Pool(Mutex::new(Vec::new()))
    }

    /// `f` given a buffer of the pool's (of any length and contents).
    pub(crate) fn with<T>(&self, f: impl FnOnce(&mut Vec<u8>) -> T) -> T {
        let mut buffer = self.0.lock().unwrap_or_else(PoisonError::into_inner).pop().unwrap_or_default();
        let out = f(&mut buffer);
        let mut kept = self.0.lock().unwrap_or_else(PoisonError::into_inner);
        if kept.len() < Self::KEEP {
            kept.push(buffer);
        }
        out
    }
}

/// The images' indices (or RGB samples) on their way to the encoder.
static SCRATCH: Pool = Pool::new();

/// [`palette_into`]'s colours and indices.
#[cfg(test)]
pub(crate) fn palette(rgba: &[u8], width: usize) -> Option<(Vec<[u8; 3]>, Vec<u8>)> {
    let mut indices = Vec::new();
    palette_into(rgba, width, &mut indices).map(|colours| (colours, indices))
}

/// The image, `width` pixels a row, as at most 256 colours, returned, and
/// one index per pixel, written to `indices`: exact if it has that few,
/// else with each channel rounded to a coarser step (2, 4, then 8 levels)
/// until it does; `None` if even that has more.
fn palette_into(rgba: &[u8], width: usize, indices: &mut Vec<u8>) -> Option<Vec<[u8; 3]>> {
    let (pixels, _) = rgba.as_chunks::<4>();
    let width = width.clamp(1, pixels.len().max(1));
    let mut ids = Ids::default();
    indices.clear();
    indices.reserve(pixels.len());
    // Most figures have few enough colours to index them in one pass;
    // the others are numbered on from where they run out.
    let Err(at) = ids.scan::<u8>(pixels, width, 0, indices) else {
        return Some(ids.exact);
    };
    let mut wide: Vec<u16> = Vec::with_capacity(pixels.len());
    wide.extend(indices.iter().map(|i| u16::from(*i)));
    ids.scan::<u16>(pixels, width, at, &mut wide).ok()?;
    let exact = ids.exact;
    'coarser: for shift in 1..=3u32 {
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
        indices.clear();
        indices.extend(wide.iter().map(|i| lut[usize::from(*i)]));
        return Some(colours);
    }
    None
}

/// The exact colours of an image's pixels, numbered in order of first
/// appearance.
#[derive(Default)]
struct Ids {
    number: HashMap<u32, u16, BuildHasherDefault<Mix>>,
    exact: Vec<[u8; 3]>,
}

impl Ids {
    /// Appends to `out` the number of each pixel's colour from `from` on;
    /// `Err` with the pixel it stopped at if a number does not fit `T`.
    fn scan<T: Copy + TryFrom<u16>>(
        &mut self,
        pixels: &[[u8; 4]],
        width: usize,
        from: usize,
        out: &mut Vec<T>,
    ) -> Result<(), usize> {
        let mut i = from;
        while i < pixels.len() {
            let row_end = ((i / width + 1) * width).min(pixels.len());
            // A row like the one above (a good third of a figure's) takes
            // its numbers.
            if i.is_multiple_of(width)
                && i >= width
                && row_end - i == width
                && pixels[i..row_end] == pixels[i - width..i]
            {
                out.extend_from_within(i - width..i);
                i = row_end;
                continue;
            }
            let p = pixels[i];
            let key = u32::from_le_bytes(p) & 0x00FF_FFFF;
            // A run of one colour (most of a figure is white) costs one
            // look-up, and is found eight pixels at a time.
            let mut end = i + 1;
            let eight = [p; 8];
            while end + 8 <= row_end && pixels[end..end + 8] == eight {
                end += 8;
            }
            while end < row_end && u32::from_le_bytes(pixels[end]) & 0x00FF_FFFF == key {
                end += 1;
            }
            let id = match self.number.get(&key) {
                Some(id) => *id,
                None => {
                    let id = u16::try_from(self.exact.len()).map_err(|_| i)?;
                    self.exact.push([p[0], p[1], p[2]]);
                    self.number.insert(key, id);
                    id
                }
            };
            out.resize(end, T::try_from(id).map_err(|_| i)?);
            i = end;
        }
        Ok(())
    }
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
    let mut out = Vec::with_capacity(data.len() / 16);
    let mut enc = png::Encoder::new(&mut out, w, h);
    match palette {
        Some(p) => {
            enc.set_color(png::ColorType::Indexed);
            enc.set_palette(p.as_flattened().to_vec());
        }
        None => enc.set_color(png::ColorType::Rgb),
    }
    enc.set_depth(png::BitDepth::Eight);
    enc.set_deflate_compression(png::DeflateCompression::Level(2));
    enc.set_filter(png::Filter::Up);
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

    fn decode(png: &[u8]) -> (png::OutputInfo, Vec<u8>) {
        let decoder = png::Decoder::new(std::io::Cursor::new(png));
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        (info, buf)
    }

    #[test]
    fn too_many_colours_stay_rgb() {
        let rgb: Vec<[u8; 3]> = (0..65536u32).map(|i| [(i % 256) as u8, (i / 256) as u8, (i % 7) as u8 * 40]).collect();
        assert!(palette(&rgba(&rgb), 256).is_none());
        let png = encode(&rgba(&rgb), 256, 256).unwrap();
        assert_eq!(png[25], 2, "colour type RGB");
        assert_eq!(decode(&png).1, rgb.as_flattened(), "losslessly");
    }

    #[test]
    fn few_colours_are_indexed_exactly() {
        // Runs of one colour, and colours that come back after others.
        let rgb: Vec<[u8; 3]> = (0..1000u32).map(|i| [(i / 7 % 100) as u8, 255 - (i / 7 % 100) as u8, 7]).collect();
        let (colours, indices) = palette(&rgba(&rgb), 100).unwrap();
        assert_eq!(colours.len(), 100);
        assert!(rgb.iter().zip(&indices).all(|(p, i)| colours[*i as usize] == *p));
        let png = encode(&rgba(&rgb), 100, 10).unwrap();
        let (info, _) = decode(&png);
        assert_eq!(info.color_type, png::ColorType::Indexed);
    }

    /// Numbered pixel by pixel, rounded as [`palette`] says.
    fn one_by_one(rgb: &[[u8; 3]]) -> Option<(Vec<[u8; 3]>, Vec<u8>)> {
        let mut exact: Vec<[u8; 3]> = Vec::new();
        let ids: Vec<usize> = rgb
            .iter()
            .map(|p| {
                exact.iter().position(|c| c == p).unwrap_or_else(|| {
                    exact.push(*p);
                    exact.len() - 1
                })
            })
            .collect();
        (0..=3u32).find_map(|shift| {
            let step = 1u16 << shift;
            let round = |c: u8| ((u16::from(c) + step / 2) / step * step).min(255) as u8;
            let mut colours: Vec<[u8; 3]> = Vec::new();
            let mut lut = Vec::new();
            for c in &exact {
                let q = c.map(round);
                lut.push(colours.iter().position(|k| *k == q).unwrap_or_else(|| {
                    colours.push(q);
                    colours.len() - 1
                }));
            }
            (colours.len() <= 256).then(|| (colours, ids.iter().map(|i| lut[*i] as u8).collect()))
        })
    }

    #[test]
    fn rows_like_the_one_above_and_a_change_of_numbering_index_as_one_by_one() {
        let (w, h) = (64usize, 60usize);
        for colours in [3u32, 200, 300, 1200] {
            // Rows repeat in threes; new colours keep coming down the image.
            let rgb: Vec<[u8; 3]> = (0..w * h)
                .map(|i| {
                    let (x, y) = ((i % w) as u32, (i / w / 3) as u32);
                    let k = (x / 2 + 32 * y) % colours;
                    [(k % 256) as u8, (k / 256 * 40) as u8, 9]
                })
                .collect();
            let distinct = rgb.iter().collect::<std::collections::HashSet<_>>().len();
            assert_eq!(distinct, colours.min(640) as usize);
            assert_eq!(palette(&rgba(&rgb), w), one_by_one(&rgb), "{colours} colours");
        }
    }

    #[test]
    fn many_colours_are_rounded_a_little() {
        let rgb: Vec<[u8; 3]> = (0..2048u32).map(|i| [(i % 64) as u8 * 4, (i / 64) as u8, 0]).collect();
        let (colours, indices) = palette(&rgba(&rgb), 64).unwrap();
        assert!(colours.len() <= 256);
        for (p, i) in rgb.iter().zip(&indices) {
            let q = colours[*i as usize];
            assert!((0..3).all(|k| (i16::from(p[k]) - i16::from(q[k])).abs() <= 4), "{p:?} became {q:?}");
        }
    }
}
