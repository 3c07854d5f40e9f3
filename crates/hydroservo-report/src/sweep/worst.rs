//! The worst samples of each limit: the samples that ran, ranked by the
//! largest of the metrics the limit bounds, so that an engineer sees which
//! values of the varied keys come nearest to (or past) the bound, and can
//! rerun one of them alone.

use hydroservo_study::sweep::results::Meta;
use hydroservo_study::sweep::sample::{Row, Status};
use hydroservo_study::sweep::spec::Limit;

/// One ranked sample of a limit.
#[derive(Debug, Clone, PartialEq)]
pub struct Ranked<'a> {
    /// The sample's row.
    pub row: &'a Row,
    /// The largest of the limit's metrics in it \[mm\].
    pub value: f64,
    /// The metric column that gives it.
    pub metric: String,
}

impl Ranked<'_> {
    /// Whether the sample keeps the limit (`value <= max`).
    pub fn keeps(&self, l: &Limit) -> bool {
        self.value <= l.max
    }
}

/// The `n` samples of `rows` that ran with the largest value of limit
/// `l`'s metrics, largest first (ties by sample index).
pub fn worst<'a>(meta: &Meta, rows: &'a [Row], l: &Limit, n: usize) -> Vec<Ranked<'a>> {
    let cols: Vec<usize> =
        l.metrics.iter().filter_map(|name| meta.metrics.iter().position(|m| &m.name() == name)).collect();
    let mut ranked: Vec<Ranked<'a>> = rows
        .iter()
        .filter(|r| r.status == Status::Ok)
        .filter_map(|r| {
            let (k, v) = cols
                .iter()
                .map(|&k| (k, r.metrics[k]))
                .filter(|(_, v)| !v.is_nan())
                .max_by(|a, b| a.1.total_cmp(&b.1))?;
            Some(Ranked { row: r, value: v, metric: meta.metrics[k].name() })
        })
        .collect();
    ranked.sort_by(|a, b| b.value.total_cmp(&a.value).then(a.row.sample.cmp(&b.row.sample)));
    ranked.truncate(n);
    ranked
}

#[cfg(test)]
mod tests {
    use super::*;
    use hydroservo_study::sweep::plan::{Metric, Stat};
    use hydroservo_study::sweep::results::Shard;

    fn meta() -> Meta {
        let m = |axis: &str| Metric { axis: axis.into(), window: "w".into(), stat: Stat::MaxAbsMm };
        Meta {
            name: "t".into(),
            description: String::new(),
            base: "b".into(),
            seed: 0,
            samples_per_point: 4,
            samples: 4,
            shard: Shard::WHOLE,
            first: 0,
            end: 4,
            fingerprint: String::new(),
            vary: Vec::new(),
            metrics: vec![m("a"), m("b")],
            limits: Vec::new(),
            units: Vec::new(),
            axes: vec!["a".into(), "b".into()],
            file: Some("s.toml".into()),
            preset: None,
            version: String::new(),
        }
    }

    fn row(i: u64, status: Status, a: f64, b: f64) -> Row {
        Row { sample: i, status, values: Vec::new(), metrics: vec![a, b], warnings: Vec::new() }
    }

    /// Ranked by the larger of the two metrics, failed samples left out,
    /// ties by index.
    #[test]
    fn the_worst_come_first() {
        let rows = vec![
            row(0, Status::Ok, 0.1, 0.4),
            row(1, Status::Diverged("x".into()), f64::NAN, f64::NAN),
            row(2, Status::Ok, 0.7, 0.2),
            row(3, Status::Ok, 0.4, 0.3),
        ];
        let l = Limit { name: "l".into(), metrics: vec!["a/w/max_abs_mm".into(), "b/w/max_abs_mm".into()], max: 0.5 };
        let w = worst(&meta(), &rows, &l, 5);
        let got: Vec<(u64, f64, &str)> = w.iter().map(|r| (r.row.sample, r.value, r.metric.as_str())).collect();
        assert_eq!(got, [(2, 0.7, "a/w/max_abs_mm"), (0, 0.4, "b/w/max_abs_mm"), (3, 0.4, "a/w/max_abs_mm")]);
        assert!(!w[0].keeps(&l) && w[1].keeps(&l));
        assert_eq!(worst(&meta(), &rows, &l, 1).len(), 1);
    }
}
