//! Units as FMI declares them: a unit's name written as a product of SI
//! base units with exponents and a factor, `value_SI = factor * value`
//! (`bar` is kg m^-1 s^-2 with factor 1e5). The names are the scenario
//! file's (`bar`, `L/min`, `N s/m`, `m^3/(s Pa)`) and the outputs' SI ones.

/// The SI base units FMI names, in the order of [`BaseUnit::exponents`].
pub const BASE_UNITS: [&str; 8] = ["kg", "m", "s", "A", "K", "mol", "cd", "rad"];

/// A unit in SI base units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BaseUnit {
    /// Exponents of kg, m, s, A, K, mol, cd, rad.
    pub exponents: [i32; 8],
    /// `value_SI = factor * value`.
    pub factor: f64,
}

impl BaseUnit {
    const ONE: BaseUnit = BaseUnit { exponents: [0; 8], factor: 1.0 };

    fn of(kg: i32, m: i32, s: i32, factor: f64) -> BaseUnit {
        BaseUnit { exponents: [kg, m, s, 0, 0, 0, 0, 0], factor }
    }

    fn times(self, other: BaseUnit, power: i32) -> BaseUnit {
        let mut exponents = self.exponents;
        for (e, o) in exponents.iter_mut().zip(other.exponents) {
            *e += o * power;
        }
        BaseUnit { exponents, factor: self.factor * other.factor.powi(power) }
    }
}

/// One symbol of a unit name.
fn symbol(name: &str) -> Option<BaseUnit> {
    Some(match name {
        "1" => BaseUnit::ONE,
        "kg" => BaseUnit::of(1, 0, 0, 1.0),
        "m" => BaseUnit::of(0, 1, 0, 1.0),
        "s" => BaseUnit::of(0, 0, 1, 1.0),
        "N" => BaseUnit::of(1, 1, -2, 1.0),
        "Pa" => BaseUnit::of(1, -1, -2, 1.0),
        "Hz" => BaseUnit::of(0, 0, -1, 1.0),
        "bar" => BaseUnit::of(1, -1, -2, 1e5),
        "um" => BaseUnit::of(0, 1, 0, 1e-6),
        "cm" => BaseUnit::of(0, 1, 0, 1e-2),
        "L" => BaseUnit::of(0, 3, 0, 1e-3),
        "min" => BaseUnit::of(0, 0, 1, 60.0),
        "rpm" => BaseUnit::of(0, 0, -1, 1.0 / 60.0),
        // A revolution counted as a number (cm^3/rev: volume per turn).
        "rev" => BaseUnit::ONE,
        "deg" => BaseUnit { exponents: [0, 0, 0, 0, 0, 0, 0, 1], factor: std::f64::consts::PI / 180.0 },
        _ => return None,
    })
}

/// A product of symbols with exponents, `kg m^2` or `(s Pa)`.
fn product(text: &str) -> Option<BaseUnit> {
    let text = text.trim().trim_start_matches('(').trim_end_matches(')');
    text.split_whitespace().try_fold(BaseUnit::ONE, |acc, token| {
        let (name, power) = match token.split_once('^') {
            Some((name, p)) => (name, p.parse::<i32>().ok()?),
            None => (token, 1),
        };
        Some(acc.times(symbol(name)?, power))
    })
}

/// The unit called `name` in SI base units; `None` for `""` (a number) and
/// for a name this module does not know, which is then declared without a
/// unit.
pub fn base_unit(name: &str) -> Option<BaseUnit> {
    if name.is_empty() {
        return None;
    }
    match name.split_once('/') {
        Some((num, den)) => Some(product(num)?.times(product(den)?, -1)),
        None => product(name),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every unit the scenario keys and the outputs use, against its
    /// definition by hand.
    #[test]
    fn units_in_si_base_units() {
        let bar = base_unit("bar").unwrap();
        assert_eq!((bar.exponents[..3].to_vec(), bar.factor), (vec![1, -1, -2], 1e5));
        let lpm = base_unit("L/min").unwrap();
        assert_eq!(lpm.exponents[..3], [0, 3, -1]);
        assert!((lpm.factor - 1e-3 / 60.0).abs() < 1e-20);
        let kq = base_unit("m^3/(s Pa)").unwrap();
        assert_eq!(kq.exponents[..3], [-1, 4, 1]);
        assert_eq!(base_unit("N s/m").unwrap().exponents[..3], [1, 0, -1]);
        assert_eq!(base_unit("1/(m s)").unwrap().exponents[..3], [0, -1, -1]);
        assert_eq!(base_unit("kg m^2").unwrap().exponents[..3], [1, 2, 0]);
        assert_eq!(base_unit("m^2/s^5").unwrap().exponents[..3], [0, 2, -5]);
        assert_eq!(base_unit("deg").unwrap().exponents[7], 1);
        assert_eq!(base_unit(""), None);
        assert_eq!(base_unit("furlong"), None);
    }
}
