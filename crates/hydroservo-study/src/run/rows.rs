//! Where a run's recorded rows go: columns in memory, nowhere, or chunks
//! of rows to a writer thread that formats `trajectory.csv` while the
//! simulation goes on.

use std::io::Write;
use std::sync::mpsc::{Receiver, SyncSender, TryRecvError, sync_channel};
use std::time::Duration;

use anyhow::anyhow;

use hydroservo::sim::closed_loop::Record;

use super::error::RunError;
use super::layout::LayoutColumn;
use super::metrics::Metrics;
use crate::csv::{csv_header, csv_row};
use crate::table::Table;

/// Rows handed to the CSV writer at a time.
const CHUNK: usize = 256;

/// Rows a chunk holds once fewer than [`CHUNK`] are left: what the writer
/// has to format after the last sample is then at most this many.
const TAIL_CHUNK: usize = 32;

/// How often the idle writer looks for a chunk. Waking it at each chunk
/// instead would cost the simulation thread an interrupt to the other
/// processor per chunk, tens of microseconds each on a virtual machine; in
/// this time the simulation makes about 300 rows, well inside the channel.
const WRITER_POLL: Duration = Duration::from_micros(500);

/// Chunks in flight to the writer: enough that the simulation does not wait
/// while the writer thread starts, still a constant few hundred kilobytes.
const CHANNEL_CHUNKS: usize = 8;

/// Where the recorded rows go.
pub(crate) enum Rows<'a, const A: usize> {
    /// Into columns in memory.
    Table(&'a [LayoutColumn<A>], Vec<Vec<f64>>),
    /// Nowhere: metrics only.
    None,
    /// In chunks of rows (the columns' values, one row after another) to the
    /// CSV writer thread, which sends the emptied chunks back.
    Csv { layout: &'a [LayoutColumn<A>], chunk: Vec<f64>, full: SyncSender<Vec<f64>>, empty: Receiver<Vec<f64>> },
}

impl<const A: usize> Rows<'_, A> {
    /// Takes one row; `rows_left` more are to come.
    pub(crate) fn push(&mut self, r: &Record<A>, rows_left: usize) -> Result<(), RunError> {
        match self {
            Rows::Table(layout, cols) => {
                for (c, values) in layout.iter().zip(cols.iter_mut()) {
                    values.push((c.value)(r));
                }
            }
            Rows::None => {}
            Rows::Csv { layout, chunk, full, empty } => {
                chunk.extend(layout.iter().map(|c| (c.value)(r)));
                // Near the end the chunks shrink, so that the writer has
                // little left to format once the simulation is done.
                let size = if rows_left < CHUNK { TAIL_CHUNK } else { CHUNK };
                if chunk.len() >= size * layout.len() && rows_left > 0 {
                    let next = empty.try_recv().unwrap_or_else(|_| Vec::with_capacity(CHUNK * layout.len()));
                    // A closed channel means the writer stopped on an error,
                    // which `stream_csv` reports.
                    full.send(std::mem::replace(chunk, next))
                        .map_err(|_| RunError::Write(anyhow!("writer stopped")))?;
                }
            }
        }
        Ok(())
    }
}

/// Runs `sim` with its rows going to a writer thread that formats them into
/// `out`; the writer's error, if any, is the one reported.
pub(crate) fn stream_csv<'l, const A: usize>(
    layout: &'l [LayoutColumn<A>],
    out: &mut (dyn Write + Send),
    name: &str,
    sim: impl FnOnce(Rows<'l, A>) -> Result<(Metrics, Rows<'l, A>), RunError>,
) -> Result<(Metrics, Option<Table>), RunError> {
    let (full_tx, full_rx) = sync_channel::<Vec<f64>>(CHANNEL_CHUNKS);
    let (empty_tx, empty_rx) = std::sync::mpsc::channel::<Vec<f64>>();
    std::thread::scope(|scope| {
        let writer = scope.spawn(move || -> std::io::Result<()> {
            let mut bytes = Vec::with_capacity(CHUNK * layout.len() * 24 + 256);
            let names: Vec<String> = layout.iter().map(LayoutColumn::name).collect();
            csv_header(&mut bytes, names.iter().map(String::as_str));
            let mut number = zmij::Buffer::new();
            loop {
                let mut chunk = match full_rx.try_recv() {
                    Ok(chunk) => chunk,
                    // Polled, not woken by each send: see `WRITER_POLL`.
                    Err(TryRecvError::Empty) => {
                        std::thread::park_timeout(WRITER_POLL);
                        continue;
                    }
                    Err(TryRecvError::Disconnected) => break,
                };
                for row in chunk.chunks_exact(layout.len()) {
                    csv_row(&mut bytes, &mut number, row.iter().copied());
                }
                out.write_all(&bytes)?;
                bytes.clear();
                chunk.clear();
                let _ = empty_tx.send(chunk);
            }
            out.write_all(&bytes)?;
            out.flush()
        });
        let rows =
            Rows::Csv { layout, chunk: Vec::with_capacity(CHUNK * layout.len()), full: full_tx, empty: empty_rx };
        let result = sim(rows).and_then(|(metrics, rows)| match rows {
            Rows::Csv { chunk, full, .. } => {
                let sent = if chunk.is_empty() { Ok(()) } else { full.send(chunk) };
                drop(full);
                sent.map(|()| metrics).map_err(|_| RunError::Write(anyhow!("writer stopped")))
            }
            _ => unreachable!("the CSV target keeps its channel"),
        });
        // The simulation's sender is gone either way, so the writer ends;
        // woken now, it need not wait for its next poll.
        writer.thread().unpark();
        let written = writer.join().unwrap_or_else(|_| Err(std::io::Error::other("the CSV writer panicked")));
        match (result, written) {
            (_, Err(e)) => Err(RunError::Write(anyhow::Error::new(e).context(format!("cannot write {name}")))),
            (Err(e), Ok(())) => Err(e),
            (Ok(metrics), Ok(())) => Ok((metrics, None)),
        }
    })
}
