//! A sweep's pages: per window and statistic the CDF over the samples,
//! per varied key the sensitivities ([`figures`]), and `sweep.html`
//! ([`page`]). [`Pages`] stages them for `hydroservo_study::sweep`.

pub mod figures;
pub mod page;

use std::path::Path;

use anyhow::anyhow;
use rayon::prelude::*;

use hydroservo_study::staging::Staged;
use hydroservo_study::sweep::SweepPages;
use hydroservo_study::sweep::results::{Meta, Summary};
use hydroservo_study::sweep::sample::Row;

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
        let rendered: Vec<anyhow::Result<(Vec<u8>, String)>> =
            figs.par_iter().map(|f| Ok((f.figure.png()?, f.figure.svg()?))).collect();
        for (f, r) in figs.iter().zip(rendered) {
            let (png, svg) = r?;
            for (ext, bytes) in [("png", png.as_slice()), ("svg", svg.as_bytes())] {
                let path = dir.join(format!("{}.{ext}", f.stem));
                std::fs::write(&path, bytes).map_err(|e| anyhow!("cannot write {}: {e}", path.display()))?;
            }
        }
        staged.write(&out.join("sweep.html"), page::render(meta, summary, rows, &figs).as_bytes())?;
        Ok(())
    }
}
