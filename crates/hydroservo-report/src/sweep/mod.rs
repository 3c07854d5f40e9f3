//! A sweep's pages: per window and statistic the CDF over the samples,
//! per varied key the limited metrics against it ([`figures`], drawn by
//! the plot module and by [`scatter`]), and `sweep.html` ([`page`]) with
//! the varied keys in engineering units ([`units`]) and each limit's worst
//! samples ([`worst`]). [`Pages`] stages them for `hydroservo_study::sweep`.

pub mod figures;
pub mod page;
pub mod scatter;
pub mod units;
pub mod worst;

use std::path::Path;

use anyhow::anyhow;
use rayon::prelude::*;

use hydroservo_study::staging::Staged;
use hydroservo_study::sweep::SweepPages;
use hydroservo_study::sweep::results::{Meta, Summary};
use hydroservo_study::sweep::sample::Row;

use crate::html::FigureRef;
use crate::plot::Size;

/// `(width, height)` of a PNG, from its header \[px\].
fn png_size(png: &[u8]) -> (u32, u32) {
    let at = |k: usize| png.get(k..k + 4).and_then(|b| b.try_into().ok()).map_or(0, u32::from_be_bytes);
    (at(16), at(20))
}

/// The figures under `figures/` and `sweep.html`.
#[derive(Debug, Clone, Copy, Default)]
pub struct Pages;

impl SweepPages for Pages {
    fn stage(
        &self,
        staged: &mut Staged,
        out: &Path,
        meta: &Meta,
        summary: &Summary,
        rows: &[Row],
    ) -> anyhow::Result<()> {
        let figs = figures::figures(meta, rows);
        // A new `figures/` whole, so that no figure of an earlier sweep
        // (of a key no longer varied) stays beside this one's.
        let dir = staged.dir(&out.join("figures"))?;
        type Rendered = (Vec<u8>, Vec<u8>, String);
        let rendered: Vec<anyhow::Result<Rendered>> = figs
            .par_iter()
            .map(|f| Ok((f.drawing.png_at(Size::Desktop)?, f.drawing.png_at(Size::Phone)?, f.drawing.svg()?)))
            .collect();
        let mut refs = Vec::with_capacity(figs.len());
        for (f, r) in figs.iter().zip(rendered) {
            let (desktop, phone, svg) = r?;
            for (ext, bytes) in [("png", desktop.as_slice()), ("phone.png", phone.as_slice()), ("svg", svg.as_bytes())]
            {
                let path = dir.join(format!("{}.{ext}", f.stem));
                std::fs::write(&path, bytes).map_err(|e| anyhow!("cannot write {}: {e}", path.display()))?;
            }
            refs.push(FigureRef {
                stem: format!("figures/{}", f.stem),
                caption: f.caption.clone(),
                desktop: png_size(&desktop),
                phone: png_size(&phone),
            });
        }
        staged.write(&out.join("sweep.html"), page::render(meta, summary, rows, &refs).as_bytes())?;
        Ok(())
    }
}
