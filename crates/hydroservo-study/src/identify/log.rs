//! A measured log: the CSV a rig's data logger (or `hydroservo run`)
//! writes, with `trajectory.csv`'s column names.
//!
//! - required: `t` \[s\], and per axis `i` (1-based) the valve command `u<i>`
//!   and the piston position `x<i>` \[m\];
//! - optional: the chamber pressures `pA<i>`, `pB<i>` \[Pa\], the supply
//!   pressure `pS` \[Pa\] and the piston velocity `v<i>` \[m/s\];
//! - a `<name>_meas` column is the measured signal and is read in place of
//!   `<name>`, so that a laboratory run's `trajectory.csv` is a log;
//! - any other column is named in a warning and ignored.
//!
//! Time must rise by the scenario's sample period at every row (to 1e-6 of
//! it); every value read must be finite. Errors name the file, the row
//! (the file's line: the header is line 1) and the column.

use std::fs;
use std::path::Path;

use crate::error::{InputError, Res};

/// Relative tolerance on each row's time step against the scenario's period.
const PERIOD_TOLERANCE: f64 = 1e-6;

/// One axis of a log.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct AxisLog {
    /// Valve command u, one per row.
    pub command: Vec<f64>,
    /// Piston position x_p \[m\].
    pub position: Vec<f64>,
    /// Piston velocity x_p' \[m/s\], where logged.
    pub velocity: Option<Vec<f64>>,
    /// Chamber A pressure \[Pa\], where logged.
    pub pressure_a: Option<Vec<f64>>,
    /// Chamber B pressure \[Pa\], where logged.
    pub pressure_b: Option<Vec<f64>>,
}

/// A log read and checked against the scenario's axes and sample rate.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Log {
    /// The file, as messages name it.
    pub name: String,
    /// Sample times \[s\], one period apart.
    pub time: Vec<f64>,
    /// One per axis, in the plant's order.
    pub axes: Vec<AxisLog>,
    /// Supply pressure p_S \[Pa\], where logged.
    pub supply_pressure: Option<Vec<f64>>,
    /// The columns that were read, in the order they were looked for.
    pub columns: Vec<String>,
    /// Columns the log has and the fit does not use, named.
    pub warnings: Vec<String>,
}

impl Log {
    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.time.len()
    }
}

/// Reads log `path` for a scenario of `axes` axes sampled at `sample_rate` \[Hz\].
pub fn read_log(path: &Path, axes: usize, sample_rate: f64) -> Res<Log> {
    let text = fs::read_to_string(path)
        .map_err(|e| InputError::Message(format!("cannot read log {}: {e}", path.display())))?;
    parse_log(&text, &path.display().to_string(), axes, sample_rate)
}

/// The column holding signal `name`: `<name>_meas` where there is one.
fn column_of(header: &[String], name: &str) -> Option<usize> {
    let measured = format!("{name}_meas");
    header.iter().position(|h| *h == measured).or_else(|| header.iter().position(|h| h == name))
}

/// Parses log `text`; `name` is the file in messages.
pub fn parse_log(text: &str, name: &str, axes: usize, sample_rate: f64) -> Res<Log> {
    let bad = |msg: String| InputError::Message(format!("log {name}: {msg}"));
    let mut reader = ::csv::ReaderBuilder::new().has_headers(true).trim(::csv::Trim::All).from_reader(text.as_bytes());
    let header: Vec<String> =
        reader.headers().map_err(|e| bad(format!("row 1: {e}")))?.iter().map(str::to_string).collect();
    let mut used: Vec<(String, usize)> = Vec::new();
    let require = |signal: String, used: &mut Vec<(String, usize)>| -> Res<usize> {
        let c = column_of(&header, &signal).ok_or_else(|| {
            bad(format!(
                "row 1: no column {signal:?} (nor {signal}_meas); a log needs t, and u<i> and x<i> for each of the scenario's {axes} axes"
            ))
        })?;
        used.push((header[c].clone(), c));
        Ok(c)
    };
    let t_col = require("t".into(), &mut used)?;
    let mut required = Vec::new();
    for i in 1..=axes {
        required.push((require(format!("u{i}"), &mut used)?, require(format!("x{i}"), &mut used)?));
    }
    let optional = |signal: String, used: &mut Vec<(String, usize)>| {
        let c = column_of(&header, &signal)?;
        used.push((header[c].clone(), c));
        Some(c)
    };
    let mut optional_cols = Vec::new();
    for i in 1..=axes {
        optional_cols.push([
            optional(format!("v{i}"), &mut used),
            optional(format!("pA{i}"), &mut used),
            optional(format!("pB{i}"), &mut used),
        ]);
    }
    let supply_col = optional("pS".into(), &mut used);
    let ignored: Vec<&str> =
        header.iter().enumerate().filter(|(c, _)| !used.iter().any(|(_, u)| u == c)).map(|(_, h)| h.as_str()).collect();
    let mut warnings = Vec::new();
    if !ignored.is_empty() {
        warnings.push(format!("log {name}: columns not used by the fit, ignored: {}", ignored.join(", ")));
    }

    let mut values: Vec<Vec<f64>> = vec![Vec::new(); header.len()];
    for (r, record) in reader.records().enumerate() {
        let row = r + 2;
        let record = record.map_err(|e| bad(format!("row {row}: {e}")))?;
        for (_, c) in &used {
            let field = record.get(*c).unwrap_or("");
            let v: f64 = field
                .parse()
                .map_err(|_| bad(format!("row {row}, column {}: {field:?} is not a number", header[*c])))?;
            if !v.is_finite() {
                return Err(bad(format!("row {row}, column {}: {field} is not finite", header[*c])));
            }
            values[*c].push(v);
        }
    }
    let time = std::mem::take(&mut values[t_col]);
    if time.len() < 2 {
        return Err(bad(format!("{} rows of data; a log needs at least 2", time.len())));
    }
    let period = 1.0 / sample_rate;
    for (k, w) in time.windows(2).enumerate() {
        let (row, step) = (k + 3, w[1] - w[0]);
        if step <= 0.0 {
            return Err(bad(format!(
                "row {row}, column t: time {} s does not rise (the row before is at {} s)",
                w[1], w[0]
            )));
        }
        if (step - period).abs() > PERIOD_TOLERANCE * period {
            return Err(bad(format!(
                "row {row}, column t: step {step} s ({} Hz) differs from the scenario's sample_rate {sample_rate} Hz (period {period} s); log every sample",
                1.0 / step
            )));
        }
    }
    let take = |values: &mut Vec<Vec<f64>>, c: usize| std::mem::take(&mut values[c]);
    let axes_out = required
        .iter()
        .zip(&optional_cols)
        .map(|(&(u, x), [v, pa, pb])| AxisLog {
            command: take(&mut values, u),
            position: take(&mut values, x),
            velocity: v.map(|c| take(&mut values, c)),
            pressure_a: pa.map(|c| take(&mut values, c)),
            pressure_b: pb.map(|c| take(&mut values, c)),
        })
        .collect();
    let supply_pressure = supply_col.map(|c| take(&mut values, c));
    let columns = used.into_iter().map(|(h, _)| h).collect();
    Ok(Log { name: name.to_string(), time, axes: axes_out, supply_pressure, columns, warnings })
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str =
        "t,u1,x1,x1_meas,pA1,extra\n0,0.1,0.5,0.51,1e6,3\n0.001,0.1,0.6,0.61,1e6,3\n0.002,0.2,0.7,0.71,2e6,3\n";

    #[test]
    fn measured_columns_take_precedence_and_extras_are_named() {
        let log = parse_log(GOOD, "a.csv", 1, 1000.0).unwrap();
        assert_eq!(log.axes[0].position, vec![0.51, 0.61, 0.71]);
        assert_eq!(log.axes[0].command, vec![0.1, 0.1, 0.2]);
        assert_eq!(log.axes[0].pressure_a, Some(vec![1e6, 1e6, 2e6]));
        assert_eq!(log.axes[0].pressure_b, None);
        assert_eq!(log.warnings.len(), 1);
        assert!(log.warnings[0].contains("x1, extra"), "{:?}", log.warnings);
    }

    fn error(text: &str, axes: usize, rate: f64) -> String {
        parse_log(text, "lab/run.csv", axes, rate).unwrap_err().to_string()
    }

    #[test]
    fn errors_name_the_file_row_and_column() {
        let e = error(GOOD, 2, 1000.0);
        assert!(e.contains("log lab/run.csv: row 1: no column \"u2\""), "{e}");
        let e = error("t,u1,x1\n0,0,0\n0.001,0,0\n0.001,0,0\n", 1, 1000.0);
        assert!(e.contains("row 4, column t: time 0.001 s does not rise"), "{e}");
        let e = error("t,u1,x1\n0,0,0\n0.001,NaN,0\n", 1, 1000.0);
        assert!(e.contains("row 3, column u1: NaN is not finite"), "{e}");
        let e = error("t,u1,x1\n0,0,0\n0.001,0,abc\n", 1, 1000.0);
        assert!(e.contains("row 3, column x1: \"abc\" is not a number"), "{e}");
        let e = error("t,u1,x1\n0,0,0\n0.002,0,0\n", 1, 1000.0);
        assert!(
            e.contains("row 3, column t: step 0.002 s (500 Hz) differs from the scenario's sample_rate 1000 Hz"),
            "{e}"
        );
        let e = error("t,u1,x1\n0,0,0\n", 1, 1000.0);
        assert!(e.contains("1 rows of data"), "{e}");
    }
}
