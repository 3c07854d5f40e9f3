//! Gains from closed-loop poles.
//!
//! For an error equation `e^(n) + k_{n-1} e^(n-1) + ... + k_0 e = 0` with
//! desired poles `p1..pn`, the gains are the coefficients of
//! `prod (s - p_i)`. The pair `-100 ± 40i` gives `s^2 + 200 s + 11600`, so
//! `k_v = 200` and `k_p = 11600`; adding `-150` gives
//! `s^3 + 350 s^2 + 41600 s + 1740000` (`k_a, k_v, k_p`).
//!
//! The checks here name the poles in words; the product itself is the
//! target's (`hydroservo_control::poles`), so gains designed on a rig from
//! the same poles are the same numbers.

pub use nalgebra::Complex;

use crate::error::SimError;
use hydroservo_control::poles::{MAX_ORDER, Pole};

/// Largest imaginary part, relative to the pole's magnitude, still taken as
/// a real pole.
use hydroservo_control::poles::REAL_POLE_TOLERANCE;

/// Coefficients `[k_{n-1}, ..., k_0]` of the monic polynomial with roots
/// `poles` (highest power first, leading 1 omitted). Poles must be finite,
/// strictly in the left half-plane, and complex ones must come with their
/// conjugates. `key` names the poles in errors.
pub fn characteristic_coefficients(key: &str, poles: &[Complex<f64>]) -> Result<Vec<f64>, SimError> {
    let list = || poles.iter().map(|p| format_pole(*p)).collect::<Vec<_>>().join(", ");
    if poles.is_empty() {
        return Err(SimError::invalid(key, "[]", "a non-empty list of poles"));
    }
    for p in poles {
        if !(p.re.is_finite() && p.im.is_finite()) || p.re >= 0.0 {
            return Err(SimError::invalid(
                key,
                format!("[{}]", list()),
                format!("poles with a negative real part (got {})", format_pole(*p)),
            ));
        }
    }
    // Every complex pole needs its conjugate: pair them off.
    let mut unmatched: Vec<Complex<f64>> = Vec::new();
    for p in poles.iter().filter(|p| !is_real(**p)) {
        if let Some(i) = unmatched.iter().position(|q| close(*q, p.conj())) {
            unmatched.swap_remove(i);
        } else {
            unmatched.push(*p);
        }
    }
    if let Some(p) = unmatched.first() {
        return Err(SimError::invalid(
            key,
            format!("[{}]", list()),
            format!("complete conjugate pairs ({} has no partner {})", format_pole(*p), format_pole(p.conj())),
        ));
    }
    if poles.len() > MAX_ORDER {
        return Err(SimError::invalid(
            key,
            format!("[{}]", list()),
            format!("at most {MAX_ORDER} poles (the laws' error equations are of order 2 and 3)"),
        ));
    }
    // Multiply out prod (s - p_i) as the target does; checked above, so
    // the target's own check passes.
    let target: Vec<Pole> = poles.iter().map(|p| Pole { re: p.re, im: p.im }).collect();
    let mut gains = vec![0.0; poles.len()];
    hydroservo_control::poles::gains_from_poles(&target, &mut gains)
        .map_err(|e| SimError::invalid(key, format!("[{}]", list()), format!("poles the target accepts ({e:?})")))?;
    Ok(gains)
}

fn is_real(p: Complex<f64>) -> bool {
    p.im.abs() <= REAL_POLE_TOLERANCE * p.norm().max(1.0)
}

fn close(a: Complex<f64>, b: Complex<f64>) -> bool {
    (a - b).norm() <= 1e-9 * a.norm().max(1.0)
}

/// A pole as `-100+40i`, `-100-40i` or `-150`: the form [`parse_pole`] reads.
pub fn format_pole(p: Complex<f64>) -> String {
    if p.im == 0.0 {
        format!("{}", p.re)
    } else {
        format!("{}{}{}i", p.re, if p.im < 0.0 { "-" } else { "+" }, p.im.abs())
    }
}

/// The roots of `s^n + c[0] s^(n-1) + ... + c[n-1]`, the poles that gains
/// `c` give (the eigenvalues of the companion matrix): the inverse of
/// [`characteristic_coefficients`].
pub fn roots(c: &[f64]) -> Vec<Complex<f64>> {
    let n = c.len();
    let companion = nalgebra::DMatrix::from_fn(n, n, |r, k| {
        if r == 0 {
            -c[k]
        } else if k + 1 == r {
            1.0
        } else {
            0.0
        }
    });
    crate::math::eigenvalues(companion)
}

/// Parses `-150`, `-100+40i`, `-100-40i`, `-100 - 40i` or `-20-20j`
/// (`num_complex`'s syntax); `None` unless both parts are finite.
pub fn parse_pole(text: &str) -> Option<Complex<f64>> {
    text.trim().parse::<Complex<f64>>().ok().filter(|p| p.re.is_finite() && p.im.is_finite())
}

/// The `N` gains `[k_{N-1}, ..., k_0]` of the error equation of order `N`
/// whose poles are `poles`. `key` names the poles in errors.
pub fn gains_from_poles<const N: usize>(key: &str, poles: &[Complex<f64>]) -> Result<[f64; N], SimError> {
    if poles.len() != N {
        let list = poles.iter().map(|p| format!("{:?}", format_pole(*p))).collect::<Vec<_>>().join(", ");
        return Err(SimError::invalid(
            key,
            format!("[{list}]"),
            format!("a list of {N} poles (the error equation is of order {N})"),
        ));
    }
    let k = characteristic_coefficients(key, poles)?;
    Ok(std::array::from_fn(|i| k[i]))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(re: f64, im: f64) -> Complex<f64> {
        Complex::new(re, im)
    }

    #[test]
    fn roots_invert_the_coefficients() {
        let mut r = roots(&[350.0, 41600.0, 1_740_000.0]);
        assert_eq!(r.len(), 3);
        r.sort_by(|a, b| a.im.total_cmp(&b.im));
        for (got, want) in r.iter().zip([c(-100.0, -40.0), c(-150.0, 0.0), c(-100.0, 40.0)]) {
            assert!((got - want).norm() < 1e-9, "{got} vs {want}");
        }
    }

    #[test]
    fn hand_computed_second_order() {
        let k = characteristic_coefficients("poles", &[c(-100.0, 40.0), c(-100.0, -40.0)]).unwrap();
        assert_eq!(k, vec![200.0, 11600.0]);
        let k = characteristic_coefficients("poles", &[c(-20.0, 20.0), c(-20.0, -20.0)]).unwrap();
        assert_eq!(k, vec![40.0, 800.0]);
    }

    #[test]
    fn hand_computed_third_order() {
        // (s + 150)(s^2 + 200 s + 11600) = s^3 + 350 s^2 + 41600 s + 1740000
        let k = characteristic_coefficients("poles", &[c(-150.0, 0.0), c(-100.0, 40.0), c(-100.0, -40.0)]).unwrap();
        assert_eq!(k, vec![350.0, 41600.0, 1_740_000.0]);
    }

    #[test]
    fn rejects_unstable_and_unpaired_poles() {
        let e = characteristic_coefficients("hss1.control.poles", &[c(10.0, 0.0)]).unwrap_err().to_string();
        assert!(e.contains("hss1.control.poles") && e.contains("negative real part"), "{e}");
        let e = characteristic_coefficients("p", &[c(-1.0, 2.0), c(-1.0, 2.0)]).unwrap_err().to_string();
        assert!(e.contains("conjugate"), "{e}");
        assert!(characteristic_coefficients("p", &[c(0.0, 1.0), c(0.0, -1.0)]).is_err());
        assert!(characteristic_coefficients("p", &[]).is_err());
        // A non-finite imaginary part is no pole, even with a negative real part and its "conjugate".
        for bad in [[c(-1.0, f64::INFINITY), c(-1.0, f64::NEG_INFINITY)], [c(-1.0, f64::NAN), c(-1.0, f64::NAN)]] {
            let e = characteristic_coefficients("p", &bad).unwrap_err().to_string();
            assert!(e.contains("negative real part"), "{e}");
        }
    }

    #[test]
    fn the_gains_of_an_error_equation_of_its_order() {
        // (s + 150)(s^2 + 200 s + 11600): k_a, k_v, k_p of FLPC's third-order error equation.
        let poles = [c(-150.0, 0.0), c(-100.0, 40.0), c(-100.0, -40.0)];
        assert_eq!(gains_from_poles::<3>("poles", &poles).unwrap(), [350.0, 41600.0, 1_740_000.0]);
        let e = gains_from_poles::<2>("flsc.poles", &poles).unwrap_err().to_string();
        assert!(e.contains("flsc.poles") && e.contains("a list of 2 poles"), "{e}");
    }

    #[test]
    fn realness_and_pairing_tolerances() {
        // |im| = 1e-11 on |p| = 150 is within 1e-12 |p| = 1.5e-10: a real pole, s + 150.
        assert_eq!(characteristic_coefficients("p", &[c(-150.0, 1e-11)]).unwrap(), vec![150.0]);
        // Conjugates 1e-8 apart on |p| = 107.7 pair (1e-9 |p| = 1.08e-7) ...
        assert!(characteristic_coefficients("p", &[c(-100.0, 40.0), c(-100.0, -40.0 - 1e-8)]).is_ok());
        // ... and two poles 10 apart do not, whatever their sizes.
        let e = characteristic_coefficients("p", &[c(-100.0, 40.0), c(-100.0, -30.0)]).unwrap_err().to_string();
        assert!(e.contains("conjugate"), "{e}");
    }

    #[test]
    fn parses_the_scenario_forms() {
        assert_eq!(parse_pole("-100+40i"), Some(c(-100.0, 40.0)));
        assert_eq!(parse_pole("-100 - 40i"), Some(c(-100.0, -40.0)));
        assert_eq!(parse_pole("-150"), Some(c(-150.0, 0.0)));
        assert_eq!(parse_pole("-1e2+4e1j"), Some(c(-100.0, 40.0)));
        assert_eq!(parse_pole("-2.5e-1-1i"), Some(c(-0.25, -1.0)));
        assert_eq!(parse_pole("3i"), Some(c(0.0, 3.0)));
        for bad in ["", "abc", "-1+", "--1", "1+2k", "nan"] {
            assert_eq!(parse_pole(bad), None, "{bad}");
        }
        for p in [c(-100.0, 40.0), c(-100.0, -40.0), c(-150.0, 0.0)] {
            assert_eq!(parse_pole(&format_pole(p)), Some(p));
        }
    }
}
