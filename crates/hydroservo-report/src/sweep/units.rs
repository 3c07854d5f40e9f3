//! A varied key's values as an engineer reads them: in its declared unit
//! with an SI prefix that puts them between 1 and 1000 (a bulk modulus
//! `0.56…1.04 GPa`, not `560000000…1040000000`), a pressure in `bar`, a
//! mass in `kg`, a length in `mm`.

use hydroservo_study::sweep::results::Meta;
use hydroservo_study::sweep::sample::Row;
use hydroservo_study::sweep::spec::Distribution;

use crate::format::{prefixed_unit, sig, span, unit};

/// How one varied key is shown.
#[derive(Debug, Clone, PartialEq)]
pub struct KeyUnit {
    /// The shown unit's size in the key's unit (1e9 for GPa of a key in Pa).
    pub size: f64,
    /// The shown unit, typeset (`GPa`, `m²`); empty for none.
    pub unit: String,
}

/// The values that bound a distribution, in the key's unit.
fn extent(d: &Distribution) -> Vec<f64> {
    match d {
        Distribution::Uniform { low, high } => vec![*low, *high],
        Distribution::Normal { mean, std } => vec![mean - 2.0 * std, mean + 2.0 * std],
        Distribution::LogNormal { median, sigma } => vec![median * (2.0 * sigma).exp()],
        Distribution::Choice { values } | Distribution::Grid { values } => values.clone(),
    }
}

impl KeyUnit {
    /// Key `j` of `meta`: its declared unit, prefixed for the largest
    /// value its distribution reaches.
    pub fn of(meta: &Meta, j: usize) -> KeyUnit {
        let declared = meta.units.get(j).map_or("", String::as_str);
        let max =
            extent(&meta.vary[j].distribution).iter().map(|v| v.abs()).filter(|v| v.is_finite()).fold(0.0, f64::max);
        let (size, name) = prefixed_unit(max, declared);
        KeyUnit { size, unit: unit(&name) }
    }

    /// `v` (in the key's unit) in the shown unit, 4 significant digits, no unit.
    pub fn number(&self, v: f64) -> String {
        if v.is_finite() { sig(v / self.size, 4) } else { format!("{v}") }
    }

    /// `v` with the shown unit: `0.812 GPa`.
    pub fn value(&self, v: f64) -> String {
        let n = self.number(v);
        if self.unit.is_empty() { n } else { format!("{n} {}", self.unit) }
    }

    /// The key's name with the shown unit in brackets: `hss1.cylinder.bulk_modulus [GPa]`.
    pub fn label(&self, key: &str) -> String {
        if self.unit.is_empty() { key.to_string() } else { format!("{key} [{}]", self.unit) }
    }

    /// The distribution in words, in the shown unit.
    pub fn distribution(&self, d: &Distribution) -> String {
        let list = |v: &[f64]| v.iter().map(|x| self.number(*x)).collect::<Vec<_>>().join(", ");
        let u = if self.unit.is_empty() { String::new() } else { format!(" {}", self.unit) };
        match d {
            Distribution::Uniform { low, high } => {
                format!("uniform on {}", span(low / self.size, high / self.size, &self.unit))
            }
            Distribution::Normal { mean, std } => {
                format!("normal, mean {}, std {}", self.value(*mean), self.value(*std))
            }
            Distribution::LogNormal { median, sigma } => {
                format!("log-normal, median {}, sigma of ln {}", self.value(*median), sig(*sigma, 4))
            }
            Distribution::Choice { values } => format!("one of {}{u}", list(values)),
            Distribution::Grid { values } => format!("grid: {}{u}", list(values)),
        }
    }

    /// The range of key `j`'s drawn values over `rows`, in the shown unit.
    pub fn drawn(&self, rows: &[Row], j: usize) -> String {
        let v = rows.iter().map(|r| r.values[j]).filter(|v| v.is_finite());
        match v.fold(None, |acc: Option<(f64, f64)>, x| Some(acc.map_or((x, x), |(lo, hi)| (lo.min(x), hi.max(x))))) {
            Some((lo, hi)) => span(lo / self.size, hi / self.size, &self.unit),
            None => "&ndash;".into(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bulk_modulus_reads_in_gpa() {
        let k = KeyUnit { size: 1e9, unit: "GPa".into() };
        assert_eq!(k.distribution(&Distribution::Uniform { low: 0.56e9, high: 1.04e9 }), "uniform on 0.56…1.04 GPa");
        assert_eq!(k.value(0.8123e9), "0.8123 GPa");
        assert_eq!(k.label("hss1.cylinder.bulk_modulus"), "hss1.cylinder.bulk_modulus [GPa]");
        let none = KeyUnit { size: 1.0, unit: String::new() };
        assert_eq!(none.distribution(&Distribution::Grid { values: vec![1.0, 2.0] }), "grid: 1, 2");
        assert_eq!(none.label("integrator.substeps"), "integrator.substeps");
    }
}
