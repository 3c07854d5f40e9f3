//! `kind = "open-loop"`: a valve command of time alone, chosen by its
//! `signal`, each signal with its own keys.

use std::path::Path;

use hydroservo::control::Controller;
use hydroservo::control::open_loop::OpenLoop;
use hydroservo::error::{require_finite, require_in};
use hydroservo::time_signal::Signal;

use super::context::AxisContext;
use crate::error::{InputError, Res};
use crate::scenario::keys::{DefaultValue::*, Key, KindSpec, Kinds, Range::*, TableSpec, si};
use crate::scenario::table::{Table, bad};

/// Builds a signal from its table.
pub type SignalKind = fn(&mut Table, &AxisContext) -> Res<Signal>;

/// A signal: its name, its formula, its keys and how it is built.
macro_rules! signal {
    ($name:expr, $doc:expr, $keys:expr, $resolve:expr $(,)?) => {
        KindSpec {
            name: $name,
            spec: TableSpec { path: "axis.NAME.control", defaults: None, doc: $doc, groups: &[$keys] },
            sub: None,
            resolve: $resolve,
        }
    };
}

/// A command in [-1, 1], the spool's travel.
const fn command(name: &'static str, default: f64, doc: &'static str) -> Key {
    Key::number(name, si(""), Depends("in [-1, 1], the spool's travel"), Si(default), doc)
}

/// The open-loop signals.
pub static SIGNAL_KINDS: Kinds<SignalKind> = Kinds {
    choose: Key::text("signal", Text("constant"), "the open-loop command u(t)"),
    what: "signal",
    kinds: &[
        signal!("constant", "u = value", &[command("value", 0.0, "the command")], |t, _| {
            Ok(Signal::Constant { value: command_in(t, "value")? })
        }),
        signal!(
            "step",
            "u = initial before time, final from then on",
            &[
                Key::number("time", si("s"), Finite, Si(0.0), "time of the step"),
                command("initial", 0.0, "command before the step"),
                command("final", 0.1, "command after the step"),
            ],
            |t, _| {
                Ok(Signal::Step {
                    time: t.number("time")?,
                    initial: command_in(t, "initial")?,
                    final_value: command_in(t, "final")?,
                })
            },
        ),
        signal!(
            "sine",
            "u = offset + amplitude sin(2 pi frequency t + phase)",
            &[
                command("amplitude", 0.1, "amplitude"),
                Key::number("frequency", si("Hz"), Depends(">= 0 and below f_s / 2"), Si(1.0), "frequency"),
                Key::number("phase_deg", si("deg"), Finite, Si(0.0), "phase"),
                command("offset", 0.0, "offset"),
            ],
            |t, ctx| {
                Ok(Signal::Sine {
                    amplitude: command_in(t, "amplitude")?,
                    frequency: below_nyquist(t, "frequency", 1.0, ctx)?,
                    phase: t.number("phase_deg")?.to_radians(),
                    offset: command_in(t, "offset")?,
                })
            },
        ),
        signal!(
            "chirp",
            "a linear chirp from f0 to f1 over sweep_time, f1 held after it",
            &[
                command("amplitude", 0.1, "amplitude"),
                Key::number("f0", si("Hz"), Depends(">= 0 and below f_s / 2"), Si(0.1), "start frequency"),
                Key::number("f1", si("Hz"), Depends(">= 0 and below f_s / 2"), Si(10.0), "end frequency"),
                Key::number("sweep_time", si("s"), Positive, Computed("the duration"), "time from f0 to f1"),
                command("offset", 0.0, "offset"),
            ],
            |t, ctx| {
                Ok(Signal::Chirp {
                    amplitude: command_in(t, "amplitude")?,
                    f0: below_nyquist(t, "f0", 0.1, ctx)?,
                    f1: below_nyquist(t, "f1", 10.0, ctx)?,
                    duration: t.number_or("sweep_time", ctx.duration)?,
                    offset: command_in(t, "offset")?,
                })
            },
        ),
        signal!(
            "csv",
            "rows t [s], u from a CSV file (two columns, an optional first row of names), linearly interpolated, the first and last held",
            &[Key::text(
                "file",
                Required,
                "the CSV file, relative to the scenario file; written absolute once resolved"
            )],
            csv_signal,
        ),
    ],
};

/// `kind = "open-loop"`: the signal of its second kind.
pub fn open_loop(t: &mut Table, ctx: &AxisContext, signal: Option<&str>) -> Res<Controller> {
    let kind = SIGNAL_KINDS.get(signal.unwrap_or("constant")).expect("the signal was chosen from its registry");
    Ok(OpenLoop { lap_compensation: 0.0, signal: (kind.resolve)(t, ctx)? }.into())
}

/// A normalised spool command in [-1, 1].
fn command_in(t: &mut Table, name: &str) -> Res<f64> {
    let default = t.declared(name);
    t.number_in(name, default, -1.0, 1.0, "(normalised spool command)")
}

/// Frequency `name` \[Hz\], >= 0 and below the Nyquist frequency of the
/// sample rate: a signal above it is sampled as a slower one.
fn below_nyquist(t: &mut Table, name: &str, default: f64, ctx: &AxisContext) -> Res<f64> {
    let f = t.number_unchecked(name, default);
    hydroservo::error::require_non_negative(&t.key_name(name), f, "Hz")?;
    let nyquist = 0.5 * ctx.sample_rate;
    if f >= nyquist {
        return Err(bad(
            &t.key_name(name),
            f,
            format!(
                "< {nyquist} Hz, the Nyquist frequency of sample_rate = {} Hz (a faster signal aliases)",
                ctx.sample_rate
            ),
        ));
    }
    Ok(f)
}

fn csv_signal(t: &mut Table, ctx: &AxisContext) -> Res<Signal> {
    let key = t.key_name("file");
    let file = t
        .optional_text("file")
        .ok_or_else(|| InputError::Message(format!("{key} is missing: the CSV file of (t, u) rows")))?;
    let path = ctx.base_dir.join(&file);
    let (times, u) = read_signal_csv(&path, &key)?;
    // The resolved scenario names the file absolutely, so that it reruns
    // from wherever it is saved.
    let written = std::fs::canonicalize(&path).map_or(file, |p| p.to_string_lossy().into_owned());
    t.set_text("file", &written);
    Ok(Signal::Table { t: times, u })
}

/// Reads the CSV file at `path` ([`parse_signal_csv`]); `key` names the
/// scenario key that gives it.
fn read_signal_csv(path: &Path, key: &str) -> Res<(Vec<f64>, Vec<f64>)> {
    let bytes =
        std::fs::read(path).map_err(|e| InputError::Message(format!("{key}: cannot read {}: {e}", path.display())))?;
    let (t, u) = parse_signal_csv(&bytes, &path.display().to_string())?;
    if t.is_empty() {
        return Err(InputError::Message(format!("{key}: {} holds no (t, u) rows", path.display())));
    }
    Ok((t, u))
}

/// Whether CSV cell `cell` starts as a number does (a sign, a digit, a
/// point and a digit, `nan`, `inf`): a row of such cells is data, however
/// mistyped, never a header.
fn looks_numeric(cell: &str) -> bool {
    let body = cell.trim_start_matches(['+', '-']);
    let lower = body.to_ascii_lowercase();
    body.starts_with(|c: char| c.is_ascii_digit())
        || (body.starts_with('.') && body[1..].starts_with(|c: char| c.is_ascii_digit()))
        || lower.starts_with("nan")
        || lower.starts_with("inf")
}

/// The `(t [s], u [-])` rows of CSV text `bytes`, from the file `origin`:
/// two numbers a row, `#` comments, and at most one header of names (a
/// first row whose cells start like numbers is data, so a typo there is
/// an error, not a header). A UTF-8 byte-order mark is skipped. Times
/// increase strictly and commands lie in [-1, 1]; every message names the
/// file, the row and the column.
pub fn parse_signal_csv(bytes: &[u8], origin: &str) -> Res<(Vec<f64>, Vec<f64>)> {
    let text = std::str::from_utf8(bytes)
        .map_err(|e| InputError::Message(format!("{origin}: not UTF-8 text ({e}): a CSV of (t, u) rows")))?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let (mut t, mut u) = (Vec::new(), Vec::new());
    for (index, rec) in reader.records().enumerate() {
        let rec = rec.map_err(|e| InputError::Message(format!("{origin}: {e}")))?;
        let row = rec.position().map_or(index as u64 + 1, csv::Position::line);
        let loc = format!("{origin}, row {row}");
        let header = index == 0 && !rec.iter().any(looks_numeric);
        if rec.len() > 2 {
            let third = match rec.get(2).unwrap_or_default() {
                "" => "an empty third column (a trailing comma?)".to_string(),
                text => format!("`{text}`, a third column,"),
            };
            return Err(InputError::Message(format!(
                "{loc}, column 3: {third} is not part of the format: two columns, t [s] and u [-]"
            )));
        }
        if header {
            continue;
        }
        if rec.len() < 2 {
            return Err(InputError::Message(format!("{loc}: expected two numbers `t, u`, found {} column", rec.len())));
        }
        let cell = |column: usize| {
            let text = rec.get(column).unwrap_or_default();
            text.parse::<f64>().map_err(|_| {
                InputError::Message(format!(
                    "{loc}, column {}: `{text}` is not a number; rows are two numbers `t, u`",
                    column + 1
                ))
            })
        };
        let (ti, ui) = (cell(0)?, cell(1)?);
        require_finite(&format!("{loc}: t"), ti, "s")?;
        require_in(&format!("{loc}: u"), ui, -1.0, 1.0, "")?;
        if let Some(&last) = t.last()
            && ti <= last
        {
            return Err(bad(&format!("{loc}: t"), ti, format!("> {last} s (times strictly increasing)")));
        }
        t.push(ti);
        u.push(ui);
    }
    Ok((t, u))
}
