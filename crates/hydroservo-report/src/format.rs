//! Numbers, units and symbols as an engineer writes them: `350 1/s`,
//! `1.16 × 10⁴ 1/s²`, `M̂<sub>eq</sub>`, `µm`, a gain margin with its dB.

/// HTML-escapes text.
pub fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// `v` with `digits` significant digits, trailing zeros dropped: plain
/// between 10⁻⁴ and 10⁶, else `m × 10ᵏ` with `k` a multiple of three.
pub fn sig(v: f64, digits: usize) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if (1e-4..1e6).contains(&a) {
        return plain(v, digits);
    }
    let k = (a.log10().floor() / 3.0).floor() as i32 * 3;
    let m = v / 10f64.powi(k);
    // Rounding can carry the mantissa to 1000.
    let (m, k) = if plain(m, digits).trim_start_matches('-').starts_with("1000") { (m / 1e3, k + 3) } else { (m, k) };
    format!("{} × 10{}", plain(m, digits), superscript(k))
}

fn plain(v: f64, digits: usize) -> String {
    let mag = v.abs().log10().floor() as i32;
    let decimals = (digits as i32 - 1 - mag).max(0) as usize;
    let s = format!("{v:.decimals$}");
    let s = if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s };
    if s == "-0" { "0".into() } else { s }
}

/// A unit with powers and micro typeset: `m^2` → `m²`, `um` → `µm`.
pub fn unit(u: &str) -> String {
    let mut s = u.replace("^-1", "⁻¹").replace("^2", "²").replace("^3", "³").replace("^4", "⁴");
    if s == "um" || s.starts_with("um/") || s.starts_with("um ") {
        s = s.replacen("um", "µm", 1);
    }
    s
}

/// A value with its unit in engineering form; the gain margin also in dB.
pub fn quantity(name: &str, v: f64, u: &str) -> String {
    let n = sig(v, 4);
    if name == "gain margin" {
        return format!("{} ({:.1} dB)", sig(v, 3), 20.0 * v.log10());
    }
    if u.is_empty() { n } else { format!("{n}&nbsp;{}", esc(&unit(u))) }
}

const GREEK: [(&str, &str); 8] = [
    ("alpha", "α"),
    ("beta", "β"),
    ("gamma", "γ"),
    ("lambda", "λ"),
    ("zeta", "ζ"),
    ("omega", "ω"),
    ("nu", "ν"),
    ("w", "ω"),
];

/// A parameter name as a symbol in HTML: `M^_eq` → M̂<sub>eq</sub>,
/// `a^1(0)` → â<sub>1</sub>(0), `gamma_2` → γ<sub>2</sub>, `w_h` → ω<sub>h</sub>.
pub fn symbol(name: &str) -> String {
    if name.contains(' ') {
        return esc(name);
    }
    let base_end = name.find(|c: char| !c.is_ascii_alphabetic()).unwrap_or(name.len());
    let (base, mut rest) = name.split_at(base_end);
    let mut out = GREEK.iter().find(|(k, _)| *k == base).map_or_else(|| esc(base), |(_, g)| (*g).to_string());
    if let Some(r) = rest.strip_prefix('^') {
        out.push('\u{302}');
        rest = r;
    }
    let rest = rest.strip_prefix('_').unwrap_or(rest);
    let sub_end = rest.find('(').unwrap_or(rest.len());
    let (sub, tail) = rest.split_at(sub_end);
    if !sub.is_empty() {
        out.push_str(&format!("<sub>{}</sub>", esc(sub)));
    }
    out.push_str(&esc(tail));
    out
}

/// Text from the library's ASCII notation made readable: `a^1` → â₁,
/// `<=` → ≤, `+-` → ±, `m^2` → m², `um` → µm, `M_eq` → M_eq kept.
pub fn typeset(s: &str) -> String {
    s.replace("<=", "≤")
        .replace(">=", "≥")
        .replace("+-", "±")
        .replace("a^1", "â₁")
        .replace("a^2", "â₂")
        .replace("a^3", "â₃")
        .replace("a^", "â")
        .replace("m^2", "m²")
        .replace("m^3", "m³")
        .replace("s^2", "s²")
        .replace(" um", " µm")
}

/// `-3` as `⁻³`.
pub fn superscript(k: i32) -> String {
    k.to_string()
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            '0' => '⁰',
            '1' => '¹',
            '2' => '²',
            '3' => '³',
            '4' => '⁴',
            '5' => '⁵',
            '6' => '⁶',
            '7' => '⁷',
            '8' => '⁸',
            _ => '⁹',
        })
        .collect()
}

/// An axis's name as figures label it: `HSS 1` for the paper's `hss1`,
/// the name itself otherwise (`boom`).
pub fn axis_label(name: &str) -> String {
    match name.strip_prefix("hss") {
        Some(n) if !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit()) => format!("HSS {n}"),
        _ => name.to_string(),
    }
}

/// Units that take an SI prefix in tables and axes (`GPa`, `kN`, `mm`);
/// the others (`kg`, `bar`, `L/min`) are kept as the file writes them.
const PREFIXED: [&str; 7] = ["Pa", "N", "m", "s", "Hz", "W", "N/m"];

/// The prefixed unit in which values of `unit` up to `max_abs` read
/// between 1 and 1000: `(its size in unit, its name)`, e.g. `(1e9, "GPa")`
/// for a bulk modulus of 1.04e9 Pa, `(1e-3, "mm")` for 0.3 m. Lengths and
/// times take no prefix above their unit; a unit that takes none, or no
/// finite positive `max_abs`, gives `(1, unit)`.
pub fn prefixed_unit(max_abs: f64, unit: &str) -> (f64, String) {
    if !(PREFIXED.contains(&unit) && max_abs.is_finite() && max_abs > 0.0) {
        return (1.0, unit.to_string());
    }
    let up = !matches!(unit, "m" | "s");
    let k = ((max_abs.log10() / 3.0).floor() as i32 * 3).clamp(-6, if up { 9 } else { 0 });
    let prefix = match k {
        9 => "G",
        6 => "M",
        3 => "k",
        -3 => "m",
        -6 => "µ",
        _ => "",
    };
    (10f64.powi(k), format!("{prefix}{unit}"))
}

/// `lo…hi` with 3 significant digits each and the unit once: `0.56…1.04 GPa`.
pub fn span(lo: f64, hi: f64, unit: &str) -> String {
    let u = if unit.is_empty() { String::new() } else { format!(" {unit}") };
    if lo == hi { format!("{}{u}", sig(lo, 3)) } else { format!("{}…{}{u}", sig(lo, 3), sig(hi, 3)) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn engineering_form() {
        assert_eq!(sig(350.0, 4), "350");
        assert_eq!(sig(11600.0, 4), "11600");
        assert_eq!(sig(1.0e-8, 4), "10 × 10⁻⁹");
        assert_eq!(sig(1.0e9, 4), "1 × 10⁹");
        assert_eq!(sig(0.0034127, 3), "0.00341");
        assert_eq!(sig(-2.5e7, 3), "-25 × 10⁶");
        assert_eq!(sig(999_999_999.0, 3), "1 × 10⁹");
        assert_eq!(quantity("K_p", 4.2123, "1/m"), "4.212&nbsp;1/m");
        assert_eq!(quantity("gain margin", 2.0, ""), "2 (6.0 dB)");
        assert_eq!(quantity("k_v", 11600.0, "1/s^2"), "11600&nbsp;1/s²");
    }

    #[test]
    fn prefixes_put_values_between_1_and_1000() {
        assert_eq!(prefixed_unit(1.04e9, "Pa"), (1e9, "GPa".into()));
        assert_eq!(prefixed_unit(8e5, "Pa"), (1e3, "kPa".into()));
        assert_eq!(prefixed_unit(400.0, "N"), (1.0, "N".into()));
        assert_eq!(prefixed_unit(0.3, "m"), (1e-3, "mm".into()));
        assert_eq!(prefixed_unit(2e-5, "m"), (1e-6, "µm".into()));
        assert_eq!(prefixed_unit(1500.0, "m"), (1.0, "m".into()));
        assert_eq!(prefixed_unit(40.0, "kg"), (1.0, "kg".into()));
        assert_eq!(prefixed_unit(210.0, "bar"), (1.0, "bar".into()));
        assert_eq!(prefixed_unit(0.0, "Pa"), (1.0, "Pa".into()));
        assert_eq!(span(0.56, 1.04, "GPa"), "0.56…1.04 GPa");
        assert_eq!(span(0.0, 400.0, "N"), "0…400 N");
        assert_eq!(span(3.0, 3.0, ""), "3");
    }

    #[test]
    fn symbols() {
        assert_eq!(symbol("M^_eq"), "M\u{302}<sub>eq</sub>");
        assert_eq!(symbol("a^1(0)"), "a\u{302}<sub>1</sub>(0)");
        assert_eq!(symbol("gamma_2"), "γ<sub>2</sub>");
        assert_eq!(symbol("w_h"), "ω<sub>h</sub>");
        assert_eq!(symbol("lambda"), "λ");
        assert_eq!(symbol("gain margin"), "gain margin");
        assert_eq!(unit("m^3/(s Pa)"), "m³/(s Pa)");
        assert_eq!(typeset("max |e| <= 0.5 mm, a^1"), "max |e| ≤ 0.5 mm, â₁");
    }
}
