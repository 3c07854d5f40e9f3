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
use crate::plant::assembly::{ActuatorOnMass, Assembly, Robot};
use crate::plant::cylinder::CylinderParams;
use crate::plant::friction::{EndStopParams, FrictionParams};
use crate::plant::masses::{Body, Masses};
use crate::plant::mount::MountParams;
use crate::plant::supply::{ConstantSupply, Supply};
use crate::plant::three_link::{Link, ThreeLinkArm};
use crate::plant::two_link::{Payload, TwoLinkArm};
use crate::plant::valve::{SpoolParams, Valve, ValveParams};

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

/// The reference robot with its 20 kg payload and no payload step, fed at
/// a constant 120 bar.
pub fn robot() -> Robot {
    Assembly::of(
        TwoLinkArm::new(arm(), Payload { initial_mass: PAYLOAD, steps: Vec::new() }, [mount(0), mount(1)]),
        [actuator(0), actuator(1)],
        ConstantSupply(supply()),
    )
    .expect("the reference geometry reaches its whole stroke")
}

/// Cylinder, valve and friction of the three-link arm's joint `i` (0 to 2):
/// joints 1 and 2 as the reference robot's HSS 1 and 2, joint 3 a smaller
/// cylinder (5 cm^2, 80 mm stroke, 5 L/min).
pub fn three_link_actuator(i: usize) -> Actuator {
    if i < 2 {
        return actuator(i);
    }
    let mut a = actuator(1);
    a.cylinder = CylinderParams::double_rod(5.0e-4, 0.08, 2.0e-5, 2.0e-5, 1.0e9, 1.0e-13);
    a.valve = Valve::new(ValveParams { rated_flow: 5.0 * LITRE_PER_MINUTE, ..a.valve.params });
    a.friction.viscous = 400.0;
    a
}

/// Mount of the three-link arm's joint `i`: joints 1 and 2 as the reference
/// robot's, joint 3 closer in (a = 80 mm, b = 100 mm, L_min = 85 mm).
pub fn three_link_mount(i: usize) -> MountParams {
    if i < 2 { mount(i) } else { MountParams { a: 0.08, b: 0.10, phi: FRAC_PI_2, l_min: 0.085 } }
}

/// Payload of the three-link arm \[kg\].
pub const THREE_LINK_PAYLOAD: f64 = 5.0;

/// The three links: 0.6, 0.45 and 0.25 m of 15, 8 and 3 kg, centres of
/// mass at mid link, inertias of slender rods.
pub fn three_links() -> [Link; 3] {
    [(0.6, 15.0), (0.45, 8.0), (0.25, 3.0)].map(|(length, mass)| Link {
        length,
        mass,
        centre: 0.5 * length,
        inertia: mass * length * length / 12.0,
    })
}

/// The three-link arm with its payload, fed at a constant 120 bar.
pub fn three_link_robot() -> crate::plant::assembly::ThreeLinkRobot {
    Assembly::of(
        ThreeLinkArm::new(
            three_links(),
            STANDARD_GRAVITY,
            Payload { initial_mass: THREE_LINK_PAYLOAD, steps: Vec::new() },
            [three_link_mount(0), three_link_mount(1), three_link_mount(2)],
        ),
        [three_link_actuator(0), three_link_actuator(1), three_link_actuator(2)],
        ConstantSupply(supply()),
    )
    .expect("the three-link geometry reaches its whole stroke")
}

impl ActuatorOnMass {
    /// `actuator` on `mass` \[kg\] against `load_force` \[N\], no spring, fed
    /// at the reference robot's constant 120 bar.
    pub fn new(actuator: Actuator, mass: f64, load_force: f64) -> Self {
        Assembly {
            mechanism: Masses { bodies: [Body::new(mass, load_force)] },
            axes: [actuator],
            supply: ConstantSupply(supply()),
        }
    }
}
