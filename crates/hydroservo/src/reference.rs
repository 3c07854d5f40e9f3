//! The reference robot of model.md section 2: the default parameter set.
//!
//! | | HSS 1 | HSS 2 |
//! |---|---|---|
//! | piston area A_p | 2.0e-3 m^2 | 1.0e-3 m^2 |
//! | stroke S | 0.25 m | 0.12 m |
//! | dead volumes V_A0 = V_B0 | 5e-5 m^3 | 3e-5 m^3 |
//! | mount a, b, phi, L_min | 0.25 m, 0.30 m, pi/2, 0.25 m | 0.12 m, 0.15 m, pi/2, 0.125 m |
//! | viscous friction B_t | 2000 N s/m | 800 N s/m |
//! | rated flow Q_N at 35 bar/land | 40 L/min | 10 L/min |
//! | leakage C_L | 1e-13 m^3/(s Pa) | 1e-13 m^3/(s Pa) |
//!
//! Both: `p_S = 120 bar`, `p_T = 1 bar`, `beta = 1.0e9 Pa`, `dp_tr = 1 bar`.
//! Arm: `l1 = 0.6 m`, `l2 = 0.4 m`, `m1 = 15 kg`, `m2 = 8 kg`, `lc1 = 0.3 m`,
//! `lc2 = 0.2 m`, `I_i = m_i l_i^2 / 12`, payload 20 kg.

use std::f64::consts::FRAC_PI_2;

use crate::math::{BAR, LITRE_PER_MINUTE, STANDARD_GRAVITY};
use crate::plant::actuator::Actuator;
use crate::plant::arm::ArmParams;
use crate::plant::cylinder::CylinderParams;
use crate::plant::friction::{EndStopParams, FrictionParams};
use crate::plant::mount::MountParams;
use crate::plant::robot::{Payload, Robot};
use crate::plant::valve::{SpoolParams, Supply, Valve, ValveParams};

/// Tool payload of the reference robot \[kg\].
pub const PAYLOAD: f64 = 20.0;
/// Period of the reference sweep \[s\].
pub const SWEEP_PERIOD: f64 = 3.0;
/// Velocity scale of the Coulomb friction's tanh \[m/s\].
pub const COULOMB_VELOCITY: f64 = 1.0e-3;

/// Supply 120 bar, tank 1 bar.
pub fn supply() -> Supply {
    Supply { supply_pressure: 120.0 * BAR, tank_pressure: BAR }
}

/// The end stops of both cylinders.
pub fn end_stop() -> EndStopParams {
    EndStopParams { stiffness: 1.0e8, damping: 2.0e5 }
}

/// The laboratory's spool dynamics: 100 Hz, damping 0.7.
pub fn lab_spool() -> SpoolParams {
    SpoolParams { natural_frequency: std::f64::consts::TAU * 100.0, damping: 0.7 }
}

/// Cylinder, valve and friction of HSS `i` (0 or 1).
pub fn actuator(i: usize) -> Actuator {
    let (area, stroke, dead, viscous, flow) =
        if i == 0 { (2.0e-3, 0.25, 5.0e-5, 2000.0, 40.0) } else { (1.0e-3, 0.12, 3.0e-5, 800.0, 10.0) };
    Actuator {
        cylinder: CylinderParams::double_rod(area, stroke, dead, dead, 1.0e9, 1.0e-13),
        valve: Valve::new(ValveParams {
            rated_flow: flow * LITRE_PER_MINUTE,
            rated_drop: 35.0 * BAR,
            transition_pressure: BAR,
            lap: 0.0,
            spool: None,
        }),
        supply: supply(),
        friction: FrictionParams { viscous, coulomb: 0.0, coulomb_velocity: COULOMB_VELOCITY },
        end_stop: end_stop(),
    }
}

/// Mount of HSS `i` (0 or 1).
pub fn mount(i: usize) -> MountParams {
    if i == 0 {
        MountParams { a: 0.25, b: 0.30, phi: FRAC_PI_2, l_min: 0.25 }
    } else {
        MountParams { a: 0.12, b: 0.15, phi: FRAC_PI_2, l_min: 0.125 }
    }
}

/// The arm's links.
pub fn arm() -> ArmParams {
    let (l1, l2, m1, m2) = (0.6, 0.4, 15.0, 8.0);
    ArmParams {
        l1,
        l2,
        m1,
        m2,
        lc1: 0.3,
        lc2: 0.2,
        i1: m1 * l1 * l1 / 12.0,
        i2: m2 * l2 * l2 / 12.0,
        gravity: STANDARD_GRAVITY,
    }
}

/// The reference robot with its 20 kg payload and no payload step.
pub fn robot() -> Robot {
    Robot::new(
        arm(),
        Payload { initial_mass: PAYLOAD, steps: Vec::new() },
        [(mount(0), actuator(0)), (mount(1), actuator(1))],
    )
    .expect("the reference geometry reaches its whole stroke")
}
