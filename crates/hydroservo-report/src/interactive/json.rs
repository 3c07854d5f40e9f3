//! A chart as compact JSON: each signal to five significant digits of its
//! largest magnitude (`d = 4 - floor(log10 max|y|)` decimals), abscissae to
//! one digit below their smallest step, NaN as `null`, and strings escaped
//! so that `</script>` cannot occur in a page that inlines them.

use std::fmt::Write;

use super::Chart;

/// `s` as a JSON string, with `<` escaped.
pub fn string(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '<' => out.push_str("\\u003c"),
            c if (c as u32) < 0x20 => {
                let _ = write!(out, "\\u{:04x}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// `v` with `decimals` decimals, trailing zeros dropped; `null` for NaN or ±∞.
fn number(out: &mut String, v: f64, decimals: usize) {
    if !v.is_finite() {
        out.push_str("null");
        return;
    }
    let start = out.len();
    let _ = write!(out, "{v:.decimals$}");
    if out[start..].contains('.') {
        let trimmed = out[start..].trim_end_matches('0').trim_end_matches('.').len();
        out.truncate(start + trimmed);
    }
    if &out[start..] == "-0" {
        out.truncate(start);
        out.push('0');
    }
}

/// Decimals that keep five significant digits of the largest |y|.
fn decimals_for(y: &[f64]) -> usize {
    let m = y.iter().filter(|v| v.is_finite()).fold(0.0f64, |m, v| m.max(v.abs()));
    if m == 0.0 { 0 } else { (4.0 - m.log10().floor()).clamp(0.0, 15.0) as usize }
}

/// Decimals one digit below the smallest step of increasing `x`.
fn decimals_for_steps(x: &[f64]) -> usize {
    let step = x.windows(2).map(|w| w[1] - w[0]).filter(|d| *d > 0.0).fold(f64::INFINITY, f64::min);
    if step.is_finite() { (1.0 - step.log10().floor()).clamp(0.0, 15.0) as usize } else { 6 }
}

fn array(out: &mut String, y: &[f64], format: impl Fn(&mut String, f64)) {
    out.push('[');
    for (k, v) in y.iter().enumerate() {
        if k > 0 {
            out.push(',');
        }
        format(out, *v);
    }
    out.push(']');
}

/// The chart's JSON: `{x_label, log_x, x, panes: [{title, y_label, series: [{label, color, dashed, y}]}]}`.
pub fn chart(c: &Chart) -> String {
    let mut out = String::with_capacity(16 * c.x.len() * (1 + c.panes.iter().map(|p| p.series.len()).sum::<usize>()));
    let _ = write!(out, "{{\"x_label\":{},\"log_x\":{},\"x\":", string(&c.x_label), c.log_x);
    if c.log_x {
        // Log abscissae span decades: significant digits, not decimals.
        array(&mut out, &c.x, |o, v| {
            if v.is_finite() {
                let _ = write!(o, "{v:.5e}");
            } else {
                o.push_str("null")
            }
        });
    } else {
        let d = decimals_for_steps(&c.x);
        array(&mut out, &c.x, |o, v| number(o, v, d));
    }
    out.push_str(",\"panes\":[");
    for (k, p) in c.panes.iter().enumerate() {
        if k > 0 {
            out.push(',');
        }
        let _ = write!(out, "{{\"title\":{},\"y_label\":{},\"series\":[", string(&p.title), string(&p.y_label));
        for (j, s) in p.series.iter().enumerate() {
            if j > 0 {
                out.push(',');
            }
            let color = format!("#{:02x}{:02x}{:02x}", s.color.0, s.color.1, s.color.2);
            let _ =
                write!(out, "{{\"label\":{},\"color\":\"{color}\",\"dashed\":{},\"y\":", string(&s.label), s.dashed);
            let d = decimals_for(&s.y);
            array(&mut out, &s.y, |o, v| number(o, v, d));
            out.push('}');
        }
        out.push_str("]}");
    }
    out.push_str("]}");
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn num(v: f64, d: usize) -> String {
        let mut s = String::new();
        number(&mut s, v, d);
        s
    }

    #[test]
    fn numbers_by_hand() {
        assert_eq!(num(1.23456789, 3), "1.235");
        assert_eq!(num(2.5, 3), "2.5");
        assert_eq!(num(100.0, 2), "100");
        assert_eq!(num(-0.00001, 2), "0");
        assert_eq!(num(f64::NAN, 2), "null");
        // max |y| = 123.4: five significant digits are two decimals.
        assert_eq!(decimals_for(&[1.0, -123.4, f64::NAN]), 2);
        assert_eq!(decimals_for(&[0.0123]), 6);
        // A 1 ms step: four decimals.
        assert_eq!(decimals_for_steps(&[0.0, 0.001, 0.002]), 4);
    }

    #[test]
    fn strings_cannot_close_a_script() {
        assert_eq!(string("a\"</script>\\\n"), "\"a\\\"\\u003c/script>\\\\\\u000a\"");
    }

    #[test]
    fn a_chart_is_valid_json() {
        use super::super::{Pane, Series};
        let c = Chart {
            x_label: "t [s]".into(),
            log_x: false,
            x: vec![0.0, 0.5],
            panes: vec![Pane {
                title: "e".into(),
                y_label: "e [mm]".into(),
                series: vec![Series {
                    label: "e1".into(),
                    color: plotters::style::RGBColor(0, 114, 178),
                    dashed: true,
                    y: vec![f64::NAN, 0.25],
                }],
            }],
        };
        let v: serde_json::Value = serde_json::from_str(&chart(&c)).unwrap();
        assert_eq!(v["x"][1], 0.5);
        assert_eq!(v["panes"][0]["series"][0]["color"], "#0072b2");
        assert!(v["panes"][0]["series"][0]["y"][0].is_null());
    }
}
