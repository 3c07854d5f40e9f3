//! C initialisers of the target forms of hydroservo-control: every number
//! the controller runs with, written so that a C compiler reads back the
//! same bits, with its unit in a comment.
//!
//! Numbers are written as the shortest decimal that reads back exactly
//! (Rust's round-trip formatting); a C compiler rounds a decimal literal
//! correctly, so `0.1` in params.h is the simulator's `0.1` to the bit.
//! Infinities and NaN are `INFINITY` and `NAN` of `<math.h>`.

use std::fmt::Write;

use hydroservo_control::aflsc::Aflsc;
use hydroservo_control::cylinder::CylinderModel;
use hydroservo_control::filter::{Biquad, ButterworthChain};
use hydroservo_control::flpc::Flpc;
use hydroservo_control::flsc::{Flsc, FlscLaw};
use hydroservo_control::kalman::Kalman;
use hydroservo_control::linear::LinearGains;
use hydroservo_control::pid::Pid;
use hydroservo_control::valve::ValveModel;
use hydroservo_control::{Law, Supply, SupplySource};

/// A double as a C literal that reads back to the same bits.
pub fn number(v: f64) -> String {
    if v.is_nan() {
        "NAN".into()
    } else if v.is_infinite() {
        if v > 0.0 { "INFINITY".into() } else { "-INFINITY".into() }
    } else {
        // `{:?}` is the shortest decimal that round-trips, with a point or
        // an exponent, so C reads it as a double.
        format!("{v:?}")
    }
}

/// `{a, b, c}`.
pub fn numbers(v: &[f64]) -> String {
    format!("{{{}}}", v.iter().map(|x| number(*x)).collect::<Vec<_>>().join(", "))
}

/// A designated initialiser being written, one field per line.
pub struct Init {
    out: String,
    depth: usize,
}

impl Init {
    /// An initialiser at indentation `depth` (four spaces each).
    pub fn new(depth: usize) -> Self {
        Init { out: "{\n".into(), depth: depth + 1 }
    }

    fn pad(&self) -> String {
        "    ".repeat(self.depth)
    }

    /// `.name = value, /* comment */`.
    pub fn field(&mut self, name: &str, value: &str, comment: &str) -> &mut Self {
        let pad = self.pad();
        if comment.is_empty() {
            let _ = writeln!(self.out, "{pad}.{name} = {value},");
        } else {
            let _ = writeln!(self.out, "{pad}.{name} = {value}, /* {comment} */");
        }
        self
    }

    /// `.name = { ... },` with the fields `f` writes.
    pub fn nested(&mut self, name: &str, f: impl FnOnce(&mut Init)) -> &mut Self {
        let mut inner = Init::new(self.depth);
        f(&mut inner);
        let pad = self.pad();
        let _ = writeln!(self.out, "{pad}.{name} = {},", inner.finish());
        self
    }

    /// The initialiser's text, `{ ... }` at this depth.
    pub fn finish(mut self) -> String {
        let pad = "    ".repeat(self.depth - 1);
        let _ = write!(self.out, "{pad}}}");
        self.out
    }
}

fn boolean(b: bool) -> &'static str {
    if b { "true" } else { "false" }
}

fn supply_source(s: SupplySource) -> &'static str {
    match s {
        SupplySource::Measured => "HS_SUPPLY_SOURCE_MEASURED",
        SupplySource::Model => "HS_SUPPLY_SOURCE_MODEL",
    }
}

fn valve(i: &mut Init, v: &ValveModel) {
    i.field("k_v", &number(v.k_v), "K_v = Q_N / sqrt(dp_N) [m^3/(s sqrt(Pa))]")
        .field("lap", &number(v.lap), "lap, fraction of spool travel (> 0 overlap)")
        .field("transition_pressure", &number(v.transition_pressure), "dp_tr [Pa]")
        .field("sqrt_transition_pressure", &number(v.sqrt_transition_pressure), "sqrt(dp_tr) [sqrt(Pa)]");
}

fn supply(i: &mut Init, s: &Supply) {
    i.field("supply_pressure", &number(s.supply_pressure), "p_S [Pa]").field(
        "tank_pressure",
        &number(s.tank_pressure),
        "p_T [Pa]",
    );
}

fn cylinder(i: &mut Init, c: &CylinderModel) {
    i.field("area_a", &number(c.area_a), "A_A [m^2]")
        .field("area_b", &number(c.area_b), "A_B [m^2]")
        .field("stroke", &number(c.stroke), "S [m]")
        .field("dead_volume_a", &number(c.dead_volume_a), "V_0A [m^3]")
        .field("dead_volume_b", &number(c.dead_volume_b), "V_0B [m^3]")
        .field("bulk_modulus", &number(c.bulk_modulus), "beta^ [Pa]")
        .field("leakage", &number(c.leakage), "C_L [m^3/(s Pa)]");
}

fn flsc_law(i: &mut Init, l: &FlscLaw) {
    i.field("gains", &numbers(&l.gains), "[k_v 1/s, k_p 1/s^2]")
        .field("lambda", &number(l.lambda), "pressure feedback [m/(s Pa)]")
        .field("area_a", &number(l.area_a), "A_A [m^2]")
        .field("area_ratio", &number(l.area_ratio), "alpha = A_B / A_A")
        .nested("valve", |v| valve(v, &l.valve))
        .nested("supply", |s| supply(s, &l.supply))
        .field("supply_source", supply_source(l.supply_source), "");
}

fn flsc(i: &mut Init, f: &Flsc) {
    i.nested("law", |l| flsc_law(l, &f.law)).field("a_hat", &numbers(&f.a_hat), "[a^1 s, a^2 -, a^3 m/s]");
}

fn aflsc(i: &mut Init, a: &Aflsc) {
    i.nested("law", |l| flsc_law(l, &a.law))
        .field("a_hat0", &numbers(&a.a_hat0), "a^(0): [s, -, m/s]")
        .field("gamma", &numbers(&a.gamma), "integral adaptation gains")
        .field("alpha", &numbers(&a.alpha), "proportional adaptation gains")
        .field("sigma", &numbers(&a.sigma), "sigma-modification [1/s]")
        .field("bounded", boolean(a.bounded), "projection onto [a_min, a_max]")
        .field("a_min", &numbers(&a.a_min), "")
        .field("a_max", &numbers(&a.a_max), "");
}

fn flpc(i: &mut Init, f: &Flpc) {
    i.field("gains", &numbers(&f.gains), "[k_a 1/s, k_v 1/s^2, k_p 1/s^3]")
        .field("k_hat", &number(f.k_hat), "K^ [N/s]")
        .field("lgh_floor", &number(f.lgh_floor), "floor of L_g h [N/s]")
        .field("mass", &number(f.mass), "M^_eq [kg]")
        .field("viscous", &number(f.viscous), "B^_t [N s/m]")
        .nested("cylinder", |c| cylinder(c, &f.cylinder))
        .nested("valve", |v| valve(v, &f.valve))
        .nested("supply", |s| supply(s, &f.supply))
        .field("supply_source", supply_source(f.supply_source), "");
}

/// The initialiser of an `HsLaw`, at indentation `depth`.
pub fn law(l: &Law, depth: usize) -> String {
    let mut i = Init::new(depth);
    match l {
        Law::Linear(g) => {
            i.field("tag", "HS_LAW_LINEAR", "").nested("linear", |x| linear(x, g));
        }
        Law::Flpc(f) => {
            i.field("tag", "HS_LAW_FLPC", "").nested("flpc", |x| flpc(x, f));
        }
        Law::Flsc(f) => {
            i.field("tag", "HS_LAW_FLSC", "").nested("flsc", |x| flsc(x, f));
        }
        Law::Aflsc(a) => {
            i.field("tag", "HS_LAW_AFLSC", "").nested("aflsc", |x| aflsc(x, a));
        }
        Law::Pid(p) => {
            i.field("tag", "HS_LAW_PID", "").nested("pid", |x| pid(x, p));
        }
    }
    i.finish()
}

fn linear(i: &mut Init, g: &LinearGains) {
    i.field("k_p", &number(g.k_p), "K_p [1/m]").field("k_ff", &number(g.k_ff), "K_ff [s/m]");
}

fn pid(i: &mut Init, p: &Pid) {
    i.field("k_p", &number(p.k_p), "K_p [1/m]")
        .field("k_i", &number(p.k_i), "K_i [1/(m s)]")
        .field("k_d", &number(p.k_d), "K_d [s/m]")
        .field("derivative_filter", &number(p.derivative_filter), "T_f [s]")
        .field("anti_windup", boolean(p.anti_windup), "");
}

/// The initialiser of an `HsBiquad`.
pub fn biquad(b: &Biquad) -> String {
    let mut i = Init::new(0);
    i.field("b", &numbers(&b.b), "[b0, b1, b2]").field("a", &numbers(&b.a), "[a1, a2]");
    i.finish()
}

/// The initialiser of an `HsButterworthChain`.
pub fn chain(c: &ButterworthChain) -> String {
    let mut i = Init::new(0);
    i.nested("position", |p| {
        p.field("b", &numbers(&c.position.b), "position filter [b0, b1, b2]").field(
            "a",
            &numbers(&c.position.a),
            "[a1, a2]",
        );
    })
    .nested("velocity", |v| {
        v.field("b", &numbers(&c.velocity.b), "velocity filter [b0, b1, b2]").field(
            "a",
            &numbers(&c.velocity.a),
            "[a1, a2]",
        );
    });
    i.finish()
}

/// The initialiser of an `HsKalman`.
pub fn kalman(k: &Kalman) -> String {
    let rows: Vec<String> = k.transition.iter().map(|r| numbers(r)).collect();
    let mut i = Init::new(0);
    i.field("transition", &format!("{{{}}}", rows.join(", ")), "F by rows").field(
        "gain",
        &numbers(&k.gain),
        "K [-, 1/s, 1/s^2]",
    );
    i.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every finite double's literal parses back to the same bits, as a C
    /// compiler's correctly rounded reading does.
    #[test]
    fn literals_read_back_to_the_same_bits() {
        for v in [0.1, 1e-8, 40.0, -3.5e300, 5e-324, f64::MIN_POSITIVE, 1.0 / 3.0, -0.0, 2.5e-13] {
            let text = number(v);
            assert!(text.contains('.') || text.contains('e'), "{text} would be an integer in C");
            assert_eq!(text.parse::<f64>().unwrap().to_bits(), v.to_bits(), "{text}");
        }
        assert_eq!(number(f64::NEG_INFINITY), "-INFINITY");
        assert_eq!(numbers(&[1.0, 0.5]), "{1.0, 0.5}");
    }

    #[test]
    fn an_initialiser_nests_with_units() {
        let text = law(&Law::Linear(LinearGains { k_p: 20.0, k_ff: 0.0 }), 1);
        assert!(text.contains(".tag = HS_LAW_LINEAR,"), "{text}");
        assert!(text.contains(".k_p = 20.0, /* K_p [1/m] */"), "{text}");
    }
}
