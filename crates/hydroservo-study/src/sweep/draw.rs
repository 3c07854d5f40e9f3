//! What sample `i` gets: its grid point, its drawn values and its
//! sensor-noise seed, all functions of `(seed, i)` only, so that a sample
//! is the same whichever shard, thread or order runs it.
//!
//! Sample `i` belongs to grid point `i / samples_per_point`; the first grid
//! key varies slowest. Its generator is ChaCha8 keyed by the sweep's seed
//! and `i`; it gives the noise seed first, then one value per random key in
//! the file's order (grid keys draw nothing).

use rand::{Rng, RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::Distribution as _;

use super::spec::{Distribution, SweepSpec};

/// The generator of sample `i`: the 32-byte key holds `seed`, `i` and a
/// constant tag, so distinct `(seed, i)` never share a stream.
pub fn sample_rng(seed: u64, i: u64) -> ChaCha8Rng {
    let mut key = [0u8; 32];
    key[..8].copy_from_slice(&seed.to_le_bytes());
    key[8..16].copy_from_slice(&i.to_le_bytes());
    key[16..].copy_from_slice(b"hydroservo sweep");
    ChaCha8Rng::from_seed(key)
}

/// One sample's inputs.
#[derive(Debug, Clone, PartialEq)]
pub struct Draw {
    /// The scenario's `seed` (sensor noise), in `[0, 2^63)`.
    pub noise_seed: u64,
    /// One value per varied key, in the file's order.
    pub values: Vec<f64>,
}

/// The index along each grid key of grid point `point` (`None` for keys
/// that are not grids); the last grid key varies fastest.
fn grid_coordinates(spec: &SweepSpec, mut point: u64) -> Vec<Option<usize>> {
    let mut coords = vec![None; spec.vary.len()];
    for (j, v) in spec.vary.iter().enumerate().rev() {
        if let Distribution::Grid { values } = &v.distribution {
            let n = values.len() as u64;
            coords[j] = Some((point % n) as usize);
            point /= n;
        }
    }
    coords
}

/// Sample `i`'s noise seed and values.
pub fn draw(spec: &SweepSpec, i: u64) -> Draw {
    let mut rng = sample_rng(spec.seed, i);
    let noise_seed = rng.next_u64() >> 1;
    let coords = grid_coordinates(spec, i / spec.samples_per_point);
    let values = spec
        .vary
        .iter()
        .zip(coords)
        .map(|(v, coord)| {
            let x = match &v.distribution {
                Distribution::Uniform { low, high } => low + (high - low) * rng.random::<f64>(),
                Distribution::Normal { mean, std } => {
                    rand_distr::Normal::new(*mean, *std).expect("std checked >= 0 when parsed").sample(&mut rng)
                }
                Distribution::LogNormal { median, sigma } => rand_distr::LogNormal::new(median.ln(), *sigma)
                    .expect("sigma checked >= 0 when parsed")
                    .sample(&mut rng),
                Distribution::Choice { values } => values[rng.random_range(0..values.len())],
                Distribution::Grid { values } => values[coord.unwrap_or(0)],
            };
            if v.integer { x.round() } else { x }
        })
        .collect();
    Draw { noise_seed, values }
}

/// The value at dotted `key` of `table`, if there is one.
pub fn get_key<'a>(table: &'a toml::Table, key: &str) -> Option<&'a toml::Value> {
    let mut parts = key.split('.');
    let mut value = table.get(parts.next()?)?;
    for part in parts {
        value = value.as_table()?.get(part)?;
    }
    Some(value)
}

/// Sets dotted `key` of `table` to `value`, creating the tables on the way.
pub fn set_key(table: &mut toml::Table, key: &str, value: toml::Value) -> Result<(), String> {
    let parts: Vec<&str> = key.split('.').collect();
    if parts.iter().any(|p| p.is_empty()) {
        return Err(format!("{key}: not a dotted key"));
    }
    let (last, path) = parts.split_last().expect("split gives at least one part");
    let mut t = table;
    for (k, part) in path.iter().enumerate() {
        let entry = t.entry(part.to_string()).or_insert_with(|| toml::Value::Table(toml::Table::new()));
        t = match entry {
            toml::Value::Table(inner) => inner,
            other => return Err(format!("{key}: {} is {}, not a table", parts[..=k].join("."), other.type_str())),
        };
    }
    t.insert(last.to_string(), value);
    Ok(())
}

/// `x` as the TOML value a key of this kind takes.
pub fn toml_value(x: f64, integer: bool) -> toml::Value {
    if integer { toml::Value::Integer(x as i64) } else { toml::Value::Float(x) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::spec::{Base, Vary};

    fn spec(vary: Vec<Vary>, per_point: u64) -> SweepSpec {
        SweepSpec {
            name: "t".into(),
            description: String::new(),
            base: Base::Preset("fig7-aflsc-lab".into()),
            samples_per_point: per_point,
            seed: 3,
            vary,
            limits: vec![],
        }
    }

    fn grid(key: &str, values: &[f64]) -> Vary {
        Vary { key: key.into(), distribution: Distribution::Grid { values: values.to_vec() }, integer: false }
    }

    #[test]
    fn grids_form_the_cartesian_product_first_key_slowest() {
        let s = spec(vec![grid("a", &[1.0, 2.0]), grid("b", &[10.0, 20.0, 30.0])], 2);
        assert_eq!(s.total(), 12);
        let points: Vec<Vec<f64>> = (0..12).step_by(2).map(|i| draw(&s, i).values).collect();
        let product: Vec<Vec<f64>> =
            [1.0, 2.0].iter().flat_map(|a| [10.0, 20.0, 30.0].iter().map(move |b| vec![*a, *b])).collect();
        assert_eq!(points, product);
        assert_eq!(draw(&s, 3).values, draw(&s, 2).values, "repetitions of a point share its grid values");
        assert_ne!(draw(&s, 3).noise_seed, draw(&s, 2).noise_seed);
    }

    #[test]
    fn uniform_draws_stay_in_range_and_depend_on_seed_and_index_only() {
        let u = Vary { key: "a".into(), distribution: Distribution::Uniform { low: 2.0, high: 3.0 }, integer: false };
        let s = spec(vec![u], 1000);
        let all: Vec<Draw> = (0..1000).map(|i| draw(&s, i)).collect();
        assert!(all.iter().all(|d| (2.0..=3.0).contains(&d.values[0])));
        let mean = all.iter().map(|d| d.values[0]).sum::<f64>() / 1000.0;
        assert!((mean - 2.5).abs() < 0.03, "mean {mean}");
        for i in [999, 0, 500] {
            assert_eq!(draw(&s, i), all[i as usize], "the same in any order");
        }
        let other = SweepSpec { seed: 4, ..s.clone() };
        assert_ne!(draw(&other, 0), all[0]);
    }

    #[test]
    fn keys_are_set_through_missing_tables() {
        let mut t: toml::Table = toml::from_str("[plant]\nkind = \"robot\"\n").unwrap();
        set_key(&mut t, "plant.arm.payload", toml::Value::Float(5.0)).unwrap();
        assert_eq!(get_key(&t, "plant.arm.payload"), Some(&toml::Value::Float(5.0)));
        assert!(set_key(&mut t, "plant.kind.x", toml::Value::Float(1.0)).is_err());
        assert!(set_key(&mut t, "plant..x", toml::Value::Float(1.0)).is_err());
    }
}
