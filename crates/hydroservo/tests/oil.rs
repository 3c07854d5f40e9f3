//! Oil is conserved: the supply node's balance, the chambers' oil through
//! cavitation, and how long a chamber stays at the floor (docs/model.md
//! sections 11 and 12).
//!
//! ```text
//! supply:   W(p_S(T)) - W(p_S(0)) = int (Q_pump - Q_relief - sum Q_P) dt,   W = V_S p / beta + V_oil,acc(p)
//! chamber:  M(T) - M(0) = int rho(p) Q dt,   M = V exp((p - p_f) / beta) above the floor, V - D below
//! floor:    D(t) = A_A (x_p(t) - x_in) - Q_A (t - t_in)  while at the floor, so it leaves when
//!           t_out - t_in = A_A (x_out - x_in) / Q_A
//! ```
//!
//! Each identity is integrated alongside the plant by the same RK4 steps, so
//! the only error is the integration's.

use hydroservo::math::{BAR, LITRE_PER_MINUTE, StateVec};
use hydroservo::plant::actuator::Actuator;
use hydroservo::plant::assembly::Assembly;
use hydroservo::plant::cylinder::{Cavitation, CavitationModel};
use hydroservo::plant::masses::{Body, Masses};
use hydroservo::plant::supply::{
    Accumulator, ConstantSupply, PumpParams, PumpSupply, ReliefValve, Supply, SupplyModel,
};
use hydroservo::plant::{AxisStart, Plant};
use hydroservo::reference;

/// One RK4 step of the plant under `u` with `K` integrals riding along:
/// `f` gives the state's rate and the integrands at a state.
fn rk4<const N: usize, const K: usize>(
    f: &impl Fn(&StateVec<N>) -> (StateVec<N>, [f64; K]),
    x: &mut StateVec<N>,
    w: &mut [f64; K],
    h: f64,
) {
    let (k1, q1) = f(x);
    let (k2, q2) = f(&(*x + k1 * (h / 2.0)));
    let (k3, q3) = f(&(*x + k2 * (h / 2.0)));
    let (k4, q4) = f(&(*x + k3 * h));
    *x += (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0);
    for k in 0..K {
        w[k] += h / 6.0 * (q1[k] + 2.0 * (q2[k] + q3[k]) + q4[k]);
    }
}

/// The command of the runs below: open, then reverse, then partly back.
fn command(t: f64) -> f64 {
    match t {
        t if t < 0.01 => 0.0,
        t if t < 0.15 => 1.0,
        t if t < 0.30 => -1.0,
        _ => 0.3,
    }
}

fn pump(accumulator: Option<Accumulator>) -> PumpSupply {
    PumpSupply::new(PumpParams {
        // A quarter of what the valve passes wide open at 120 bar.
        pump_flow: 10.0 * LITRE_PER_MINUTE,
        volume: 0.5e-3,
        bulk_modulus: 1.0e9,
        tank_pressure: BAR,
        relief: ReliefValve {
            cracking_pressure: 120.0 * BAR,
            full_flow_pressure: 130.0 * BAR,
            full_flow: 20.0 * LITRE_PER_MINUTE,
            time_constant: 2e-3,
        },
        accumulator,
        initial_pressure: None,
    })
}

/// The supply node's oil: what it holds changes by what flows in minus
/// what the relief and the valve take, to 1e-9 of the oil the pump
/// delivered, with and without an accumulator, while p_S sags and recovers.
#[test]
fn the_supply_node_balances_its_oil() {
    let accumulator = Accumulator { precharge: 40.0 * BAR, gas_volume: 0.3e-3, polytropic_exponent: 1.4 };
    for acc in [None, Some(accumulator)] {
        let supply = pump(acc);
        let plant: Assembly<Masses<1>, PumpSupply, 1, 8> =
            Assembly::of(Masses { bodies: [Body::new(200.0, 0.0)] }, [reference::actuator(0)], supply).unwrap();
        let mut x = plant.start_state(0.0, &[AxisStart::at_rest(0.125)]).unwrap();
        let at = plant.supply_states().start;
        let p0 = x[at];
        let (h, steps) = (1e-5, 50_000);
        let mut w = [0.0; 2];
        let mut lowest = p0;
        for n in 0..steps {
            let u = [command(n as f64 * h)];
            let f = |x: &StateVec<8>| {
                let s = &x.as_slice()[at..];
                let net = supply.params().pump_flow - supply.relief_flow(s) - plant.supply_draw(x, &u);
                (plant.derivatives(0.0, x, &u), [net, supply.params().pump_flow])
            };
            rk4(&f, &mut x, &mut w, h);
            lowest = lowest.min(x[at]);
        }
        let stored = supply.stored_oil(x[at]) - supply.stored_oil(p0);
        let error = (stored - w[0]).abs() / w[1];
        eprintln!(
            "accumulator {}: p_S from {} bar down to {} bar; balance off by {error:e} of {} L pumped",
            acc.is_some(),
            p0 / BAR,
            lowest / BAR,
            w[1] * 1e3
        );
        assert!(lowest < 0.5 * p0, "p_S sagged: from {} bar to {} bar", p0 / BAR, lowest / BAR);
        assert!(error < 1e-9, "accumulator {}: balance off by {error:e} of the pumped oil", acc.is_some());
    }
}

/// A cylinder whose chamber A is pulled to the floor: zero leakage, the
/// deficit model at a floor of 0.2 bar absolute.
fn cavitating_actuator(leakage: f64) -> Actuator {
    let mut a = reference::actuator(0);
    a.cylinder.leakage = leakage;
    a.cylinder.cavitation = Cavitation { model: CavitationModel::Deficit, floor: 0.2 * BAR, air_fraction: 0.0 };
    a
}

type OnMass = Assembly<Masses<1>, ConstantSupply, 1, 6>;

fn on_mass(actuator: Actuator) -> OnMass {
    let supply = ConstantSupply(Supply { supply_pressure: 120.0 * BAR, tank_pressure: 2.0 * BAR });
    Assembly::of(Masses { bodies: [Body::new(300.0, 0.0)] }, [actuator], supply).unwrap()
}

/// Each chamber's oil changes by exactly its inflow at its density, through
/// runs in which chamber A cavitates and refills: to 1e-9 of the oil that
/// flowed through it.
#[test]
fn cavitating_chambers_conserve_their_oil() {
    let plant = on_mass(cavitating_actuator(1e-12));
    let a = plant.actuator(0);
    let (c, supply) = (a.cylinder, plant.nominal_supply());
    let cav = c.cavitation;
    let beta = c.bulk_modulus;
    // Extending fast while the valve retracts: A drains and expands.
    let start = AxisStart { position: 0.08, velocity: 0.6, pressure_a: None, pressure_b: None };
    let mut x = plant.start_state(0.0, &[start]).unwrap();
    let st = plant.axis_states(0);
    let oil = |x: &StateVec<6>| {
        let (v_a, v_b) = c.volumes(x[st.position]);
        [cav.oil(x[st.pressure_a], v_a, beta), cav.oil(x[st.pressure_b], v_b, beta)]
    };
    let m0 = oil(&x);
    let (h, steps) = (2e-6, 250_000);
    let mut w = [0.0; 4];
    let mut deepest: f64 = 0.0;
    for n in 0..steps {
        let u = [if n < 150_000 { -0.3 } else { 0.5 }];
        let f = |x: &StateVec<6>| {
            let (p_a, p_b) = c.seen_pressures(x[st.pressure_a], x[st.pressure_b]);
            let (q_a, q_b) = a.valve.flows(u[0], p_a, p_b, &supply);
            let leak = c.leakage * (p_a - p_b);
            let (into_a, into_b) = (q_a - leak, leak - q_b);
            let (rho_a, rho_b) = (cav.density(x[st.pressure_a], beta), cav.density(x[st.pressure_b], beta));
            (plant.derivatives(0.0, x, &u), [rho_a * into_a, rho_b * into_b, into_a.abs(), into_b.abs()])
        };
        rk4(&f, &mut x, &mut w, h);
        deepest = deepest.max(plant.deficits(0.0, &x)[0].0);
    }
    let m1 = oil(&x);
    assert!(deepest > 1e-6, "chamber A cavitated: a deficit of {} cm^3", deepest * 1e6);
    assert!(x[st.pressure_a] > cav.floor, "and refilled");
    for (k, chamber) in ["A", "B"].iter().enumerate() {
        let error = ((m1[k] - m0[k]) - w[k]).abs() / w[2 + k];
        eprintln!(
            "chamber {chamber}: oil off by {error:e} of {} cm^3 through it; deepest deficit {} cm^3",
            w[2 + k] * 1e6,
            deepest * 1e6
        );
        assert!(error < 1e-9, "chamber {chamber}: oil off by {error:e} of the oil through it");
    }
}

/// The time at the floor is the deficit over the refill flow. The piston
/// coasts outwards while the valve connects A to tank (2 bar): A falls to
/// the floor (0.2 bar) and fills from tank at the constant
/// `Q_A = K_v |u| sqrt(p_T - p_f)`, the pressure drop fixed while A sits at
/// the floor. Its deficit is `D = A_A (x_p - x_in) - Q_A (t - t_in)`, and A
/// leaves the floor when the oil has made it up.
#[test]
fn a_chamber_stays_at_the_floor_until_the_oil_has_refilled_it() {
    let plant = on_mass(cavitating_actuator(0.0));
    let a = plant.actuator(0);
    let c = a.cylinder;
    let u: f64 = -0.02;
    let start = AxisStart { position: 0.08, velocity: 0.4, pressure_a: None, pressure_b: None };
    let mut x = plant.start_state(0.0, &[start]).unwrap();
    let st = plant.axis_states(0);
    let k_v = a.valve.k_v();
    let q_a = k_v * u.abs() * (2.0 * BAR - c.cavitation.floor).sqrt();
    let h = 1e-6;
    let mut w = [0.0; 0];
    let f = |x: &StateVec<6>| (plant.derivatives(0.0, x, &[u]), []);
    let (mut t, mut t_in, mut x_in) = (0.0, None, 0.0);
    let mut worst: f64 = 0.0;
    let mut deepest: f64 = 0.0;
    let dwell = loop {
        let before = (t, x[st.position], x[st.pressure_a]);
        rk4(&f, &mut x, &mut w, h);
        t += h;
        let floor = c.cavitation.floor;
        // Crossing times by linear interpolation within the step.
        let crossing = |p0: f64, p1: f64| before.0 + h * (p0 - floor) / (p0 - p1);
        match t_in {
            None if x[st.pressure_a] < floor => {
                let t_c = crossing(before.2, x[st.pressure_a]);
                t_in = Some(t_c);
                x_in = before.1 + (x[st.position] - before.1) * (t_c - before.0) / h;
            }
            Some(t0) => {
                let d = plant.deficits(t, &x)[0].0;
                deepest = deepest.max(d);
                if x[st.pressure_a] >= floor {
                    let t_out = crossing(before.2, x[st.pressure_a]);
                    let x_out = before.1 + (x[st.position] - before.1) * (t_out - before.0) / h;
                    break (t_out - t0, x_out);
                }
                let by_hand = c.area_a * (x[st.position] - x_in) - q_a * (t - t0);
                worst = worst.max((d - by_hand).abs());
            }
            None => {}
        }
        assert!(t < 2.0, "chamber A never left the floor");
    };
    let (dwell, x_out) = dwell;
    let by_hand = c.area_a * (x_out - x_in) / q_a;
    eprintln!(
        "at the floor for {dwell} s, A_A (x_out - x_in) / Q_A = {by_hand} s; deepest deficit {} cm^3, Q_A = {} L/min",
        deepest * 1e6,
        q_a / LITRE_PER_MINUTE
    );
    assert!(deepest > 1e-6, "a deficit of {} cm^3", deepest * 1e6);
    assert!(dwell > 5e-3, "it sat at the floor for {dwell} s");
    assert!(worst < 1e-6 * deepest, "D against A_A (x - x_in) - Q_A (t - t_in): off by {worst:e} m^3");
    assert!(
        (dwell - by_hand).abs() < 1e-5 * dwell,
        "at the floor for {dwell} s; A_A (x_out - x_in) / Q_A = {by_hand} s"
    );
}

/// The supply's rest state passes the pump's spare flow through the relief.
#[test]
fn the_pump_supply_rests_on_its_relief() {
    let supply = pump(None);
    let mut s = [0.0; 2];
    supply.rest(0.0, &mut s).unwrap();
    assert!((supply.params().relief.static_flow(s[0]) - supply.params().pump_flow).abs() < 1e-15);
    assert!((s[0] - (120.0 * BAR + 10.0 * BAR * 0.5)).abs() < 1e-6, "{} bar", s[0] / BAR);
}
