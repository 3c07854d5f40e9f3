//! The sweep's files: `sweep.json` (what was run, which shard),
//! `samples.csv` (one row per sample in sample order) and `summary.json`
//! (percentiles of every metric over the samples that ran, and the limits'
//! pass fractions).
//!
//! Numbers are written in shortest round-trip form, so reading a
//! `samples.csv` back gives the very same values: a merge of shards
//! recomputes a summary identical to the unsharded run's.

use anyhow::{Context, Result, anyhow, bail};
use serde::{Deserialize, Serialize};

use super::plan::{Metric, Plan};
use super::sample::{Row, Status};
use super::spec::{Limit, Vary};
use crate::run::metrics::VALVE_SATURATION_WARNING;

/// Which part of a sweep a directory holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// `I` of `--shard I/N`.
    pub index: u64,
    /// `N`.
    pub count: u64,
}

impl Shard {
    /// The whole sweep.
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    /// Parses `I/N` with `0 <= I < N`.
    pub fn parse(text: &str) -> Result<Shard, String> {
        let (i, n) = text.split_once('/').ok_or_else(|| format!("--shard {text}: expected I/N, e.g. 0/4"))?;
        let parse = |s: &str| s.trim().parse::<u64>().map_err(|_| format!("--shard {text}: expected I/N, e.g. 0/4"));
        let (index, count) = (parse(i)?, parse(n)?);
        if count == 0 || index >= count {
            return Err(format!("--shard {text}: needs 0 <= I < N"));
        }
        Ok(Shard { index, count })
    }

    /// The samples `[first, end)` of this shard of `total`: contiguous
    /// blocks, so shards concatenate in order.
    pub fn range(self, total: u64) -> (u64, u64) {
        let at = |k: u64| (u128::from(k) * u128::from(total) / u128::from(self.count)) as u64;
        (at(self.index), at(self.index + 1))
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// `sweep.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Meta {
    /// The sweep's name: `sweep.name`, or the sweep file's stem (a built-in
    /// sweep's own name) when it gives none.
    pub name: String,
    /// `sweep.description`; empty when the file gives none.
    pub description: String,
    /// The base scenario's name: the preset's, or its file's stem.
    pub base: String,
    /// `sweep.seed` (0 by default): each sample's values and sensor-noise seed
    /// are drawn from it and the sample's index alone.
    pub seed: u64,
    /// `sweep.samples`: samples per grid point (in all, without grids).
    pub samples_per_point: u64,
    /// All samples of the sweep (every shard).
    pub samples: u64,
    /// The shard this directory holds, `index` 0 of `count` 1 for the whole sweep.
    pub shard: Shard,
    /// The samples in this directory: `[first, end)`.
    pub first: u64,
    /// The end of that range, exclusive.
    pub end: u64,
    /// Hash of the sweep file's and the base scenario's texts (FNV-1a, 16 hex
    /// digits): `sweep-merge` merges only shards that share it.
    pub fingerprint: String,
    /// The varied keys, in the file's order: `samples.csv`'s columns after
    /// `status`.
    pub vary: Vec<Vary>,
    /// The metric columns of `samples.csv`, after the varied keys: windows
    /// outer, then axes, then statistics.
    pub metrics: Vec<Metric>,
    /// The `[[sweep.limit]]` bounds, in the file's order.
    pub limits: Vec<Limit>,
    /// The unit each varied key is written in, in `vary`'s order (`Pa`,
    /// `bar`, `kg`; empty for none). Absent from an earlier `sweep.json`.
    #[serde(default)]
    pub units: Vec<String>,
    /// The base scenario's axes, in the plant's order: the warning columns
    /// of `samples.csv` after `detail`, two per axis. Absent from an
    /// earlier `sweep.json`, whose `samples.csv` has no warning columns.
    #[serde(default)]
    pub axes: Vec<String>,
    /// The sweep file as the command line gave it; `None` for a built-in
    /// sweep or a sweep given as text.
    #[serde(default)]
    pub file: Option<String>,
    /// The built-in sweep's name, `None` for a file.
    #[serde(default)]
    pub preset: Option<String>,
    /// The hydroservo version that ran the sweep.
    #[serde(default)]
    pub version: String,
}

impl Meta {
    /// The `sweep.json` of shard `shard` of `plan`.
    pub fn new(plan: &Plan, shard: Shard) -> Meta {
        let samples = plan.spec.total();
        let (first, end) = shard.range(samples);
        Meta {
            name: plan.spec.name.clone(),
            description: plan.spec.description.clone(),
            base: plan.base_name.clone(),
            seed: plan.spec.seed,
            samples_per_point: plan.spec.samples_per_point,
            samples,
            shard,
            first,
            end,
            fingerprint: plan.fingerprint.clone(),
            vary: plan.spec.vary.clone(),
            metrics: plan.metrics.clone(),
            limits: plan.spec.limits.clone(),
            units: plan.units.clone(),
            axes: plan.axes.clone(),
            file: None,
            preset: None,
            version: env!("CARGO_PKG_VERSION").to_string(),
        }
    }

    /// The command that reruns sample `i` alone into `sample-I`, when the
    /// sweep came from a file or a built-in sweep.
    pub fn rerun_command(&self, i: u64) -> Option<String> {
        Some(format!("hydroservo sweep {} --sample {i} --out sample-{i}", self.source_args()?))
    }

    /// What names the sweep on the command line, as shell words: the file,
    /// or `--preset NAME`; `None` for a sweep given as text.
    pub fn source_args(&self) -> Option<String> {
        match (&self.file, &self.preset) {
            (Some(file), _) => Some(shell_word(file)),
            (None, Some(preset)) => Some(format!("--preset {}", shell_word(preset))),
            (None, None) => None,
        }
    }

    /// `sweep.json`'s text: pretty-printed, with a final newline.
    pub fn json(&self) -> Result<String> {
        Ok(format!("{}\n", serde_json::to_string_pretty(self).context("serialising sweep.json")?))
    }
}

/// `s` as one word of a POSIX shell: as it is when it needs no quoting,
/// else in single quotes.
fn shell_word(s: &str) -> String {
    let plain = !s.is_empty() && s.bytes().all(|b| b.is_ascii_alphanumeric() || b"-_./+,:=@%".contains(&b));
    if plain { s.to_string() } else { format!("'{}'", s.replace('\'', "'\\''")) }
}

fn number(buf: &mut ryu::Buffer, v: f64) -> &str {
    if v.is_finite() {
        buf.format_finite(v)
    } else if v.is_nan() {
        "NaN"
    } else if v > 0.0 {
        "inf"
    } else {
        "-inf"
    }
}

/// The header of `samples.csv`: `sample`, `status`, the varied keys, the
/// metrics, `detail` (why a sample failed), then the warning columns
/// ([`warning_columns`]).
pub fn header(meta: &Meta) -> Vec<String> {
    let mut h = vec!["sample".to_string(), "status".to_string()];
    h.extend(meta.vary.iter().map(|v| v.key.clone()));
    h.extend(meta.metrics.iter().map(Metric::name));
    h.push("detail".into());
    h.extend(warning_columns(meta));
    h
}

/// The columns after `detail`, added after the others so that a reader of
/// the earlier columns reads on: per axis `AXIS/valve_saturated_fraction`
/// and `AXIS/cavitation_s`, then `diverged` (`true` or `false`).
pub fn warning_columns(meta: &Meta) -> Vec<String> {
    if meta.axes.is_empty() {
        return Vec::new();
    }
    let mut h: Vec<String> =
        meta.axes.iter().flat_map(|a| [format!("{a}/valve_saturated_fraction"), format!("{a}/cavitation_s")]).collect();
    h.push("diverged".into());
    h
}

/// Writes `samples.csv` to `out`, row by row.
pub fn write_csv<W: std::io::Write>(meta: &Meta, rows: &[Row], out: W) -> Result<()> {
    let mut w = csv::WriterBuilder::new().from_writer(out);
    w.write_record(header(meta))?;
    let mut buf = ryu::Buffer::new();
    for r in rows {
        w.write_field(r.sample.to_string())?;
        w.write_field(r.status.name())?;
        for v in r.values.iter().chain(&r.metrics) {
            w.write_field(number(&mut buf, *v))?;
        }
        w.write_field(r.status.detail())?;
        if !meta.axes.is_empty() {
            for v in &r.warnings {
                w.write_field(number(&mut buf, *v))?;
            }
            w.write_field(if r.diverged() { "true" } else { "false" })?;
        }
        w.write_record(None::<&[u8]>)?;
    }
    w.flush().context("writing samples.csv")
}

/// Reads `samples.csv` back; its header must be the one `meta` gives.
pub fn read_csv(meta: &Meta, bytes: &[u8]) -> Result<Vec<Row>> {
    let mut r = csv::ReaderBuilder::new().from_reader(bytes);
    let expected = header(meta);
    let got: Vec<String> = r.headers()?.iter().map(str::to_string).collect();
    if got != expected {
        bail!("the header is not this sweep's: {}", got.join(","));
    }
    let (nv, nm) = (meta.vary.len(), meta.metrics.len());
    let mut rows = Vec::new();
    for (line, rec) in r.records().enumerate() {
        let rec = rec?;
        let bad = || anyhow!("row {}: unreadable", line + 1);
        let sample = rec.get(0).and_then(|s| s.parse().ok()).ok_or_else(bad)?;
        let status =
            Status::parse(rec.get(1).ok_or_else(bad)?, rec.get(2 + nv + nm).ok_or_else(bad)?).ok_or_else(bad)?;
        let nums = (2..2 + nv + nm).map(|k| rec.get(k).and_then(|s| s.parse::<f64>().ok())).collect::<Option<Vec<_>>>();
        let mut nums = nums.ok_or_else(bad)?;
        let metrics = nums.split_off(nv);
        let at = 3 + nv + nm;
        let warnings = (at..at + 2 * meta.axes.len())
            .map(|k| rec.get(k).and_then(|s| s.parse::<f64>().ok()))
            .collect::<Option<Vec<_>>>()
            .ok_or_else(bad)?;
        rows.push(Row { sample, status, values: nums, metrics, warnings });
    }
    Ok(rows)
}

/// Percentiles and mean of one metric over the samples that ran.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MetricSummary {
    /// The metric's column, `axis/window/stat` (`hss1/whole run/rms_mm`).
    pub metric: String,
    /// Samples with a finite value.
    pub n: usize,
    /// 5th percentile of those values, interpolated between the order
    /// statistics \[mm\]; `None` when `n` is 0.
    pub p5: Option<f64>,
    /// Median (50th percentile) of those values \[mm\]; `None` when `n` is 0.
    pub p50: Option<f64>,
    /// 95th percentile of those values, interpolated between the order
    /// statistics \[mm\]; `None` when `n` is 0.
    pub p95: Option<f64>,
    /// Largest of those values \[mm\]; `None` when `n` is 0.
    pub max: Option<f64>,
    /// Mean of those values \[mm\]; `None` when `n` is 0.
    pub mean: Option<f64>,
}

/// How many samples keep a limit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LimitSummary {
    /// The limit's name, as in the sweep file.
    pub name: String,
    /// Its bound on each metric \[mm\].
    pub max: f64,
    /// The metric columns it bounds.
    pub metrics: Vec<String>,
    /// Samples that ran and keep the bound on every metric.
    pub kept: u64,
    /// `kept / samples` (failed samples do not keep it).
    pub fraction: f64,
    /// Per metric: samples that keep the bound on it alone.
    pub kept_per_metric: Vec<(String, u64)>,
}

/// How many samples each warning column flags.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WarningCounts {
    /// Samples with an axis's valve saturated for more than 10 % of the run
    /// (`AXIS/valve_saturated_fraction > 0.1`, as `run` warns).
    pub valve_saturated: u64,
    /// Samples with an axis's chamber at the cavitation floor at any
    /// sample (`AXIS/cavitation_s > 0`).
    pub cavitated: u64,
    /// Samples whose run stopped on a diverged state (`diverged` true).
    pub diverged: u64,
}

/// `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// The sweep's name.
    pub sweep: String,
    /// Samples summarised: every row of the directory's `samples.csv`.
    pub samples: u64,
    /// Samples that ran to the end.
    pub ok: u64,
    /// Samples whose run stopped on a diverged state.
    pub diverged: u64,
    /// Samples not run: a drawn value outside its physical range.
    pub invalid: u64,
    /// Samples that did not run to the end, `diverged + invalid`.
    pub failed: u64,
    /// One per metric column, in `samples.csv`'s order.
    pub metrics: Vec<MetricSummary>,
    /// One per `[[sweep.limit]]`, in the file's order.
    pub limits: Vec<LimitSummary>,
    /// The samples each warning column of `samples.csv` flags.
    pub warnings: WarningCounts,
}

/// Linear interpolation between the order statistics (`sorted` non-empty).
pub fn percentile(sorted: &[f64], q: f64) -> f64 {
    let h = (sorted.len() - 1) as f64 * q;
    let (lo, hi) = (h.floor() as usize, h.ceil() as usize);
    sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
}

fn summarise_metric(metric: String, values: impl Iterator<Item = f64>) -> MetricSummary {
    let mut v: Vec<f64> = values.filter(|x| x.is_finite()).collect();
    let n = v.len();
    let mean = (n > 0).then(|| v.iter().sum::<f64>() / n as f64);
    v.sort_by(f64::total_cmp);
    let p = |q| (n > 0).then(|| percentile(&v, q));
    MetricSummary { metric, n, p5: p(0.05), p50: p(0.5), p95: p(0.95), max: v.last().copied(), mean }
}

/// Whether row `r` keeps the bound on the metric at column `k`.
fn keeps(r: &Row, k: usize, max: f64) -> bool {
    r.status == Status::Ok && r.metrics[k] <= max
}

fn warning_counts(meta: &Meta, rows: &[Row]) -> WarningCounts {
    let any =
        |f: &dyn Fn(&Row, usize) -> bool| rows.iter().filter(|r| (0..meta.axes.len()).any(|i| f(r, i))).count() as u64;
    WarningCounts {
        valve_saturated: any(&|r, i| r.saturated(i) > VALVE_SATURATION_WARNING),
        cavitated: any(&|r, i| r.cavitation_s(i) > 0.0),
        diverged: rows.iter().filter(|r| r.diverged()).count() as u64,
    }
}

/// The summary of `rows` (all samples of `meta`'s directory).
pub fn summarise(meta: &Meta, rows: &[Row]) -> Summary {
    let count = |name: &str| rows.iter().filter(|r| r.status.name() == name).count() as u64;
    let samples = rows.len() as u64;
    let metrics = meta
        .metrics
        .iter()
        .enumerate()
        .map(|(k, m)| summarise_metric(m.name(), rows.iter().filter(|r| r.status == Status::Ok).map(|r| r.metrics[k])))
        .collect();
    let limits = meta
        .limits
        .iter()
        .map(|l| {
            let cols: Vec<usize> =
                l.metrics.iter().filter_map(|name| meta.metrics.iter().position(|m| &m.name() == name)).collect();
            let kept = rows.iter().filter(|r| cols.iter().all(|&k| keeps(r, k, l.max))).count() as u64;
            LimitSummary {
                name: l.name.clone(),
                max: l.max,
                metrics: l.metrics.clone(),
                kept,
                fraction: if samples > 0 { kept as f64 / samples as f64 } else { 0.0 },
                kept_per_metric: cols
                    .iter()
                    .map(|&k| (meta.metrics[k].name(), rows.iter().filter(|r| keeps(r, k, l.max)).count() as u64))
                    .collect(),
            }
        })
        .collect();
    Summary {
        sweep: meta.name.clone(),
        samples,
        ok: count("ok"),
        diverged: count("diverged"),
        invalid: count("invalid"),
        failed: samples - count("ok"),
        metrics,
        limits,
        warnings: warning_counts(meta, rows),
    }
}

impl Summary {
    /// `summary.json`'s text: pretty-printed, with a final newline.
    pub fn json(&self) -> Result<String> {
        Ok(format!("{}\n", serde_json::to_string_pretty(self).context("serialising summary.json")?))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_tile_the_samples() {
        for total in [0, 1, 7, 200, 1001] {
            for n in 1..6 {
                let ranges: Vec<(u64, u64)> = (0..n).map(|i| Shard { index: i, count: n }.range(total)).collect();
                assert_eq!(ranges[0].0, 0);
                assert_eq!(ranges[n as usize - 1].1, total);
                assert!(ranges.windows(2).all(|w| w[0].1 == w[1].0));
            }
        }
        assert!(Shard::parse("3/3").is_err() && Shard::parse("1/0").is_err() && Shard::parse("x").is_err());
        assert_eq!(Shard::parse("2/5"), Ok(Shard { index: 2, count: 5 }));
    }

    #[test]
    fn percentiles_interpolate_between_order_statistics() {
        let v: Vec<f64> = (0..=100).map(f64::from).collect();
        assert_eq!(percentile(&v, 0.05), 5.0);
        assert_eq!(percentile(&v, 0.5), 50.0);
        assert_eq!(percentile(&[1.0, 2.0], 0.5), 1.5);
        assert_eq!(percentile(&[4.0], 0.95), 4.0);
    }

    #[test]
    fn shell_words_are_quoted_only_when_they_must_be() {
        assert_eq!(shell_word("sweeps/fig7.toml"), "sweeps/fig7.toml");
        assert_eq!(shell_word("my sweep.toml"), "'my sweep.toml'");
        assert_eq!(shell_word("it's.toml"), "'it'\\''s.toml'");
    }
}
