//! The linearisation of a plant fed by a pump: the supply pressure is one
//! of its states, its pole the supply node's own, the axes' modes those of
//! the constant supply (docs/model.md section 12).

use hydroservo::analysis::linear_model::linearise;
use hydroservo::analysis::operating_point::operating_point;
use hydroservo::plant::Plant;
use hydroservo::reference;

/// A pump supply joins the linearisation with its pressure: at rest, the
/// valves at null draw no flow that p_S changes, so its pole is the
/// supply node's own, `-G C^-1` with `G` the relief's gradient and `C =
/// V_S / beta` the line's compliance; with first-order relief dynamics the
/// pair `s^2 + s / tau + G / (C tau)`. A relief that follows its
/// characteristic at once adds no state.
#[test]
fn the_supply_pressure_is_a_state_of_the_linearisation() {
    use hydroservo::math::{BAR, LITRE_PER_MINUTE};
    use hydroservo::plant::assembly::Assembly;
    use hydroservo::plant::masses::{Body, Masses};
    use hydroservo::plant::supply::{PumpParams, PumpSupply, ReliefValve};
    for tau in [0.0, 5e-3] {
        let supply = PumpSupply::new(PumpParams {
            pump_flow: 10.0 * LITRE_PER_MINUTE,
            volume: 1e-3,
            bulk_modulus: 1.0e9,
            tank_pressure: BAR,
            relief: ReliefValve {
                cracking_pressure: 120.0 * BAR,
                full_flow_pressure: 130.0 * BAR,
                full_flow: 20.0 * LITRE_PER_MINUTE,
                time_constant: tau,
            },
            accumulator: None,
            initial_pressure: None,
        });
        let bodies = [Body::new(680.0, 1500.0), Body::new(300.0, 0.0)];
        let plant: Assembly<Masses<2>, PumpSupply, 2, 14> =
            Assembly::of(Masses { bodies }, [reference::actuator(0), reference::actuator(1)], supply).unwrap();
        let op = operating_point(&plant, &[0.1, 0.06]).unwrap();
        let model = linearise(&plant, &op);
        let at = plant.supply_states().start;
        assert!(model.states.contains(&at), "p_S is a state: {:?}", model.states);
        assert_eq!(model.states.contains(&(at + 1)), tau > 0.0, "the relief's flow only with dynamics");
        // At rest the supply makes up the holding commands' leakage.
        let dx = plant.derivatives(0.0, &op.state, &op.commands);
        assert!(dx[at].abs() < 1e-6 * BAR, "p_S' = {} Pa/s at the operating point", dx[at]);
        let (g, c) = (supply.params().relief.gradient(), supply.params().volume / supply.params().bulk_modulus);
        let eig = hydroservo::math::eigenvalues(model.a.clone());
        let expected: Vec<nalgebra::Complex<f64>> = if tau == 0.0 {
            vec![nalgebra::Complex::new(-g / c, 0.0)]
        } else {
            // s = (-1/tau +- sqrt(1/tau^2 - 4 G / (C tau))) / 2
            let disc = nalgebra::Complex::new(1.0 / (tau * tau) - 4.0 * g / (c * tau), 0.0).sqrt();
            let m = nalgebra::Complex::new(-1.0 / tau, 0.0);
            vec![(m + disc) * 0.5, (m - disc) * 0.5]
        };
        for want in expected {
            let nearest = eig.iter().map(|l| (l - want).norm()).fold(f64::INFINITY, f64::min);
            assert!(nearest < 1e-4 * want.norm(), "tau = {tau}: pole {want} not among {eig:?}");
        }
        // The axes' own modes are the constant supply's.
        let constant: Assembly<Masses<2>, hydroservo::plant::supply::ConstantSupply, 2, 12> = Assembly::of(
            Masses { bodies },
            [reference::actuator(0), reference::actuator(1)],
            hydroservo::plant::supply::ConstantSupply(hydroservo::plant::supply::SupplyModel::nominal(&supply)),
        )
        .unwrap();
        let reference_modes = linearise(&constant, &operating_point(&constant, &[0.1, 0.06]).unwrap()).modes();
        let modes = model.modes();
        for m in &reference_modes {
            let nearest =
                modes.iter().map(|k| (k.natural_frequency / m.natural_frequency - 1.0).abs()).fold(1.0, f64::min);
            assert!(nearest < 1e-6, "mode {} rad/s moved by {nearest:e}", m.natural_frequency);
        }
    }
}
