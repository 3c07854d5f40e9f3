//! The trajectory as CSV text: a header row, then one row per sample, every
//! number in shortest round-trip form (`NaN`, `inf`, `-inf` for the
//! others), so that reading a file back gives the very same values.

use anyhow::{Result, anyhow};

use crate::table::Table;

/// The trajectory as CSV: a header row, then one row per sample. Numbers
/// in shortest round-trip form; `NaN`, `inf`, `-inf` for the others. The
/// same bytes as [`crate::run::run_to_csv`] streams.
///
/// Formatting the numbers is most of the time spent outside the
/// simulation, so the rows are formatted directly (no field quoting is
/// needed for numbers) and, for long tables, in parallel chunks.
pub fn csv_bytes(table: &Table) -> Result<Vec<u8>> {
    let rows = table.rows();
    let columns: Vec<&[f64]> = table.columns.iter().map(|c| c.values.as_slice()).collect();
    if columns.iter().any(|c| c.len() != rows) {
        return Err(anyhow!("writing the CSV: columns of unequal length"));
    }
    let mut out = Vec::with_capacity(rows * columns.len() * 20 + 256);
    csv_header(&mut out, table.columns.iter().map(|c| c.name.as_str()));
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get()).min(4);
    let threads = if rows >= ROWS_PER_THREAD { threads.min(rows / ROWS_PER_THREAD).max(1) } else { 1 };
    let bounds: Vec<usize> = (0..=threads).map(|k| k * rows / threads).collect();
    let chunks: Vec<Vec<u8>> = std::thread::scope(|scope| {
        let handles: Vec<_> = bounds[1..]
            .iter()
            .zip(&bounds)
            .skip(1)
            .map(|(&end, &start)| {
                let columns = &columns;
                scope.spawn(move || csv_rows(columns, start, end))
            })
            .collect();
        let mut chunks = vec![csv_rows(&columns, bounds[0], bounds[1])];
        chunks.extend(handles.into_iter().map(|h| h.join().unwrap_or_default()));
        chunks
    });
    for c in chunks {
        out.extend_from_slice(&c);
    }
    Ok(out)
}

/// Below this many rows per thread, spawning costs more than it saves.
const ROWS_PER_THREAD: usize = 1500;

fn csv_rows(columns: &[&[f64]], start: usize, end: usize) -> Vec<u8> {
    let mut out = Vec::with_capacity((end - start) * columns.len() * 20);
    let mut buf = zmij::Buffer::new();
    for r in start..end {
        csv_row(&mut out, &mut buf, columns.iter().map(|c| c[r]));
    }
    out
}

/// Appends one row: the values separated by commas, then a newline.
#[inline]
pub fn csv_row(out: &mut Vec<u8>, buf: &mut zmij::Buffer, values: impl Iterator<Item = f64>) {
    for (k, v) in values.enumerate() {
        if k > 0 {
            out.push(b',');
        }
        csv_number(out, buf, v);
    }
    out.push(b'\n');
}

/// Appends `v` in shortest round-trip form, or `NaN`, `inf`, `-inf`.
#[inline]
pub fn csv_number(out: &mut Vec<u8>, buf: &mut zmij::Buffer, v: f64) {
    // zmij prints the same shortest round-trip digits as ryu, in the same
    // form (the test below checks), about twice as fast.
    let text: &[u8] = if v.is_finite() {
        buf.format_finite(v).as_bytes()
    } else if v.is_nan() {
        b"NaN"
    } else if v > 0.0 {
        b"inf"
    } else {
        b"-inf"
    };
    out.extend_from_slice(text);
}

/// Appends the header row: the names, quoted as RFC 4180 asks when one
/// holds a comma, quote or newline.
pub fn csv_header<'a>(out: &mut Vec<u8>, names: impl Iterator<Item = &'a str>) {
    for (k, name) in names.enumerate() {
        if k > 0 {
            out.push(b',');
        }
        if name.contains([',', '"', '\n', '\r']) {
            out.push(b'"');
            out.extend_from_slice(name.replace('"', "\"\"").as_bytes());
            out.push(b'"');
        } else {
            out.extend_from_slice(name.as_bytes());
        }
    }
    out.push(b'\n');
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::table::Quantity;

    /// The same bytes as the `csv` crate writes, whichever way the rows are split.
    #[test]
    fn csv_matches_the_csv_crate() {
        for rows in [0usize, 1, 7, 5000] {
            let mut t = Table::default();
            t.push(Quantity::Time, None, (0..rows).map(|k| k as f64 * 1e-3).collect());
            let odd = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -0.0, 1e-300, 123456789.125];
            t.push(Quantity::Error, Some(0), (0..rows).map(|k| odd[k % odd.len()] * (k as f64 + 0.5)).collect());
            // Magnitudes from 1e-12 to 1e12, where the two printers' exponent forms could differ.
            t.push(
                Quantity::Position,
                Some(0),
                (0..rows).map(|k| (k as f64 * 0.37).sin() * 10f64.powi(k as i32 % 25 - 12)).collect(),
            );
            let mut w = csv::WriterBuilder::new().from_writer(Vec::new());
            w.write_record(t.columns.iter().map(|c| c.name.as_str())).unwrap();
            let mut buf = ryu::Buffer::new();
            for r in 0..rows {
                let fields: Vec<String> = t
                    .columns
                    .iter()
                    .map(|c| {
                        let v = c.values[r];
                        if v.is_finite() {
                            buf.format_finite(v).to_string()
                        } else if v.is_nan() {
                            "NaN".into()
                        } else if v > 0.0 {
                            "inf".into()
                        } else {
                            "-inf".into()
                        }
                    })
                    .collect();
                w.write_record(&fields).unwrap();
            }
            assert_eq!(csv_bytes(&t).unwrap(), w.into_inner().unwrap(), "{rows} rows");
        }
    }
}
