//! Property tests: no state in the physical range gives a non-finite
//! derivative, for the robot and for the single actuator, with and without
//! spool dynamics and friction.

use proptest::prelude::*;

use hydroservo::math::{BAR, StateVec};
use hydroservo::plant::Plant;
use hydroservo::plant::assembly::ActuatorOnMass;
use hydroservo::reference;

/// Pressures from vacuum to above supply, spool inside and a little past its
/// stops, pistons over the stroke and 1 mm into the end stops.
fn pressure() -> impl Strategy<Value = f64> {
    0.0..150.0 * BAR
}

proptest! {
    #[test]
    fn robot_derivatives_are_finite(
        x1 in -1e-3..0.251f64, x2 in -1e-3..0.121f64,
        w1 in -5.0..5.0f64, w2 in -5.0..5.0f64,
        p in proptest::array::uniform4(pressure()),
        s in proptest::array::uniform4(-1.5..1.5f64),
        u in proptest::array::uniform2(-1.0..1.0f64),
        t in 0.0..12.0f64,
        lab in any::<bool>(),
    ) {
        let mut robot = reference::robot();
        robot.mechanism.payload.steps.push((6.0, 50.0));
        if lab {
            for a in &mut robot.axes {
                let mut v = a.valve.params;
                v.spool = Some(reference::lab_spool());
                a.valve = hydroservo::plant::valve::Valve::new(v);
                a.friction.coulomb = 200.0;
            }
        }
        let x = StateVec::<12>::from([x1, x2, w1, w2, p[0], p[1], p[2], p[3], s[0], s[1] * 100.0, s[2], s[3] * 100.0]);
        let dx = robot.derivatives(t, &x, &u);
        prop_assert!(dx.iter().all(|v| v.is_finite()), "{dx:?} at {x:?}");
        let sig = robot.signals(t, &x, &u);
        prop_assert!(sig.iter().all(|s| s.acceleration.is_finite() && s.velocity.is_finite() && s.spool.abs() <= 1.0));
    }

    #[test]
    fn actuator_derivatives_are_finite(
        x in -1e-3..0.251f64, v in -2.0..2.0f64,
        pa in pressure(), pb in pressure(),
        s in -1.5..1.5f64, sd in -100.0..100.0f64,
        u in -1.0..1.0f64,
        load in -3000.0..3000.0f64,
    ) {
        let plant = ActuatorOnMass::new(reference::actuator(0), 680.0, load);
        let state = StateVec::<6>::from([x, v, pa, pb, s, sd]);
        let dx = plant.derivatives(0.0, &state, &[u]);
        prop_assert!(dx.iter().all(|v| v.is_finite()), "{dx:?} at {state:?}");
    }
}
