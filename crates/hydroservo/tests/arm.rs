//! The two-link arm against numbers worked out by hand from first
//! principles, and its free motion against an energy computed from the
//! Cartesian velocities of the links (not from the code's `M(q)`).
//!
//! Derivation (model.md section 1.4). Link 1 turns by `q1` from the
//! horizontal about joint 1 at the origin, link 2 by `q2` relative to link 1;
//! `s12 = sin(q1 + q2)`, `c12 = cos(q1 + q2)`. Centres of mass and tip:
//!
//! ```text
//! p_c1 = lc1 (c1, s1),   p_c2 = l1 (c1, s1) + lc2 (c12, s12),   p_tip = l1 (c1, s1) + l2 (c12, s12)
//! ```
//!
//! With `|v_c2|^2 = l1^2 q1'^2 + lc2^2 (q1' + q2')^2 + 2 l1 lc2 c2 q1' (q1' + q2')`
//! (and the same with `l2` for the tip), the kinetic energy
//! `T = 1/2 m1 |v_c1|^2 + 1/2 I1 q1'^2 + 1/2 m2 |v_c2|^2 + 1/2 I2 (q1' + q2')^2 + 1/2 m_p |v_tip|^2`
//! is `1/2 q'^T M q'` with
//!
//! ```text
//! M11 = I1 + m1 lc1^2 + I2 + m2 (l1^2 + lc2^2 + 2 l1 lc2 c2) + m_p (l1^2 + l2^2 + 2 l1 l2 c2)
//! M12 = I2 + m2 (lc2^2 + l1 lc2 c2) + m_p (l2^2 + l1 l2 c2)
//! M22 = I2 + m2 lc2^2 + m_p l2^2
//! ```
//!
//! Lagrange's equations give `c_i = sum_jk (dM_ij/dq_k - 1/2 dM_jk/dq_i) q_j' q_k'`;
//! only `dM11/dq2 = -2h`, `dM12/dq2 = -h` are non-zero, with
//! `h = (m2 lc2 + m_p l2) l1 s2`, so `c1 = -h (2 q1' q2' + q2'^2)`, `c2 = h q1'^2`.
//! The potential `V = g (m1 lc1 s1 + m2 (l1 s1 + lc2 s12) + m_p (l1 s1 + l2 s12))`
//! gives `g1 = g ((m1 lc1 + (m2 + m_p) l1) c1 + (m2 lc2 + m_p l2) c12)`,
//! `g2 = g (m2 lc2 + m_p l2) c12`.
//!
//! The reference arm: `l1 = 0.6`, `l2 = 0.4`, `m1 = 15`, `m2 = 8`, `lc1 = 0.3`,
//! `lc2 = 0.2`, `I1 = 15 * 0.36 / 12 = 0.45`, `I2 = 8 * 0.16 / 12 = 0.106667`,
//! `m_p = 20`, `g = 9.81`. The products:
//!
//! ```text
//! m1 lc1^2 = 1.35   m2 lc2^2 = 0.32   m2 l1^2 = 2.88   m_p l1^2 = 7.2   m_p l2^2 = 3.2
//! m2 l1 lc2 = 0.96  m_p l1 l2 = 4.8   m2 lc2 + m_p l2 = 9.6   m1 lc1 + (m2 + m_p) l1 = 21.3
//! M11 = 0.45 + 1.35 + 0.106667 + 2.88 + 0.32 + 7.2 + 3.2 + 2 (0.96 + 4.8) c2 = 15.506667 + 11.52 c2
//! M12 = 0.106667 + 0.32 + 3.2 + 5.76 c2 = 3.626667 + 5.76 c2
//! M22 = 3.626667,   h = 9.6 * 0.6 s2 = 5.76 s2
//! g1 = 9.81 (21.3 c1 + 9.6 c12),   g2 = 9.81 * 9.6 c12 = 94.176 c12
//! ```

use hydroservo::math::Vec2;
use hydroservo::plant::arm::{ArmParams, ArmTrig};
use hydroservo::reference;

use std::f64::consts::PI;

/// One pose with its hand-evaluated `M`, `c` at `qd` and `g`.
struct Pose {
    q: Vec2,
    qd: Vec2,
    m: [f64; 3],
    c: [f64; 2],
    g: [f64; 2],
}

/// Evaluated by hand from the expressions in the file's doc.
fn poses() -> [Pose; 3] {
    [
        // q = (0, 0): c2 = 1, s2 = 0 (stretched out horizontally). h = 0.
        // g1 = 9.81 * 30.9 = 303.129, g2 = 94.176.
        Pose {
            q: Vec2::new(0.0, 0.0),
            qd: Vec2::new(1.0, 2.0),
            m: [27.026667, 9.386667, 3.626667],
            c: [0.0, 0.0],
            g: [303.129, 94.176],
        },
        // q = (pi/6, pi/2): c2 = 0, s2 = 1, c1 = 0.866025, c12 = cos(2 pi/3) = -0.5.
        // h = 5.76; qd = (1, 2): c1 = -5.76 (4 + 4) = -46.08, c2 = 5.76.
        // g1 = 9.81 (18.446341 - 4.8) = 133.870606, g2 = -47.088.
        Pose {
            q: Vec2::new(PI / 6.0, PI / 2.0),
            qd: Vec2::new(1.0, 2.0),
            m: [15.506667, 3.626667, 3.626667],
            c: [-46.08, 5.76],
            g: [133.870606, -47.088],
        },
        // q = (-pi/4, 2 pi/3): c2 = -0.5, s2 = 0.866025, c1 = 0.707107,
        // c12 = cos(5 pi/12) = 0.258819. M11 = 15.506667 - 5.76, M12 = 3.626667 - 2.88.
        // h = 4.988306; qd = (-0.5, 1.5): 2 q1' q2' + q2'^2 = 0.75, c1 = -3.741230, c2 = 1.247077.
        // g1 = 9.81 (15.061374 + 2.484663) = 172.126626, g2 = 94.176 * 0.258819 = 24.374542.
        Pose {
            q: Vec2::new(-PI / 4.0, 2.0 * PI / 3.0),
            qd: Vec2::new(-0.5, 1.5),
            m: [9.746667, 0.746667, 3.626667],
            c: [-3.741230, 1.247077],
            g: [172.126626, 24.374542],
        },
    ]
}

fn close(actual: f64, expected: f64, what: &str) {
    // The hand numbers carry 7 significant digits.
    assert!((actual - expected).abs() <= 2e-6 * expected.abs().max(1.0), "{what}: {actual} vs hand value {expected}");
}

#[test]
fn mass_matrix_coriolis_and_gravity_match_the_hand_derivation() {
    let arm = reference::arm();
    assert_eq!(arm.gravity, 9.81);
    let m_p = reference::PAYLOAD;
    assert_eq!(m_p, 20.0);
    for (k, p) in poses().iter().enumerate() {
        let t = ArmTrig::from_angles(p.q);
        let m = arm.mass_matrix(&t, m_p);
        close(m[(0, 0)], p.m[0], &format!("pose {k} M11"));
        close(m[(0, 1)], p.m[1], &format!("pose {k} M12"));
        close(m[(1, 0)], p.m[1], &format!("pose {k} M21"));
        close(m[(1, 1)], p.m[2], &format!("pose {k} M22"));
        let c = arm.coriolis(&t, p.qd, m_p);
        close(c[0], p.c[0], &format!("pose {k} c1"));
        close(c[1], p.c[1], &format!("pose {k} c2"));
        let g = arm.gravity_torque(&t, m_p);
        close(g[0], p.g[0], &format!("pose {k} g1"));
        close(g[1], p.g[1], &format!("pose {k} g2"));
        // q'' = M^-1 (tau - c - g), with M^-1 of the hand numbers.
        let tau = Vec2::new(150.0, -20.0);
        let rhs = tau - Vec2::new(p.c[0] + p.g[0], p.c[1] + p.g[1]);
        let det = p.m[0] * p.m[2] - p.m[1] * p.m[1];
        let qdd = arm.acceleration(&t, p.qd, tau, m_p);
        close(qdd[0], (p.m[2] * rhs[0] - p.m[1] * rhs[1]) / det, &format!("pose {k} q1''"));
        close(qdd[1], (p.m[0] * rhs[1] - p.m[1] * rhs[0]) / det, &format!("pose {k} q2''"));
    }
}

#[test]
fn payload_only_loads_the_tip() {
    // Without payload M22 = I2 + m2 lc2^2 = 0.426667 and g2 = 9.81 * 1.6 c12.
    let arm = reference::arm();
    let t = ArmTrig::from_angles(Vec2::new(0.0, 0.0));
    close(arm.mass_matrix(&t, 0.0)[(1, 1)], 0.426667, "M22 without payload");
    close(arm.gravity_torque(&t, 0.0)[1], 15.696, "g2 without payload");
    // g1 = 9.81 (m1 lc1 + m2 l1 + m2 lc2) = 9.81 (4.5 + 4.8 + 1.6) = 106.929.
    close(arm.gravity_torque(&t, 0.0)[0], 106.929, "g1 without payload");
}

/// Energy of the links from the velocities of their centres of mass and of
/// the tip (the doc's `T` before it is written as `1/2 q'^T M q'`) plus `V`.
fn cartesian_energy(a: &ArmParams, m_p: f64, q: Vec2, qd: Vec2) -> f64 {
    let (s1, c1) = q[0].sin_cos();
    let (s12, c12) = (q[0] + q[1]).sin_cos();
    let w2 = qd[0] + qd[1];
    let joint2 = Vec2::new(-s1, c1) * (a.l1 * qd[0]);
    let v_c1 = Vec2::new(-s1, c1) * (a.lc1 * qd[0]);
    let v_c2 = joint2 + Vec2::new(-s12, c12) * (a.lc2 * w2);
    let v_tip = joint2 + Vec2::new(-s12, c12) * (a.l2 * w2);
    let kinetic = 0.5
        * (a.m1 * v_c1.norm_squared()
            + a.i1 * qd[0] * qd[0]
            + a.m2 * v_c2.norm_squared()
            + a.i2 * w2 * w2
            + m_p * v_tip.norm_squared());
    let y1 = a.l1 * s1;
    let potential = a.gravity * (a.m1 * a.lc1 * s1 + a.m2 * (y1 + a.lc2 * s12) + m_p * (y1 + a.l2 * s12));
    kinetic + potential
}

/// Without hydraulics and friction the arm is a double pendulum: the energy
/// of its links stays constant to RK4's accuracy over 1 s of swinging. The
/// energy is computed from the links' velocities, so a wrong `M(q)` in the
/// dynamics (`I_2` dropped from `M11`, say) shows as a drift of about 1e-3.
#[test]
fn free_arm_keeps_the_energy_of_its_links() {
    let arm = reference::arm();
    let m_p = reference::PAYLOAD;
    let (mut q, mut qd) = (Vec2::new(0.2, 0.3), Vec2::new(1.5, -2.5));
    let e0 = cartesian_energy(&arm, m_p, q, qd);
    // Both links hanging: the lowest potential, the scale of the swing.
    let e_low = cartesian_energy(&arm, m_p, Vec2::new(-PI / 2.0, 0.0), Vec2::zeros());
    let accel = |q: Vec2, qd: Vec2| arm.acceleration(&ArmTrig::from_angles(q), qd, Vec2::zeros(), m_p);
    let h = 1e-4;
    let mut worst: f64 = 0.0;
    let mut q2_range = (q[1], q[1]);
    for _ in 0..10_000 {
        let (a1, v1) = (accel(q, qd), qd);
        let (a2, v2) = (accel(q + v1 * (h / 2.0), qd + a1 * (h / 2.0)), qd + a1 * (h / 2.0));
        let (a3, v3) = (accel(q + v2 * (h / 2.0), qd + a2 * (h / 2.0)), qd + a2 * (h / 2.0));
        let (a4, v4) = (accel(q + v3 * h, qd + a3 * h), qd + a3 * h);
        q += (v1 + (v2 + v3) * 2.0 + v4) * (h / 6.0);
        qd += (a1 + (a2 + a3) * 2.0 + a4) * (h / 6.0);
        worst = worst.max((cartesian_energy(&arm, m_p, q, qd) - e0).abs() / (e0 - e_low));
        q2_range = (q2_range.0.min(q[1]), q2_range.1.max(q[1]));
    }
    // RK4 at 0.1 ms: ~1e-12; a wrong inertia term: >1e-4.
    assert!(worst < 1e-8, "relative energy drift {worst:e}");
    // The elbow really moved, so every entry of M(q) changed along the run.
    assert!(q2_range.1 - q2_range.0 > 0.5, "q2 in {q2_range:?}");
}
