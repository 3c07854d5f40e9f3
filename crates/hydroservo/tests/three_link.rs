//! The three-link arm's dynamics against an independent derivation: the
//! mass matrix from the links' Jacobians, the Coriolis terms from its
//! Christoffel symbols, gravity as the gradient of the potential, the
//! two-link arm's closed form when link 3 vanishes, and the energy of the
//! free arm integrated in piston coordinates.
//!
//! ```text
//! p_c,i = sum_{j<i} l_j e_j + lc_i e_i,   J_c,i[:, k] = sum_{j>=k} d_j e_j^perp
//! M = sum_i (m_i J_c,i^T J_c,i + I_i J_w,i^T J_w,i) + m_p J_tip^T J_tip
//! c_i = sum_jk (dM_ij/dq_k - 1/2 dM_jk/dq_i) q_j' q_k'
//! g_i = dV/dq_i,   V = g (sum_i m_i y_c,i + m_p y_tip)
//! ```

use hydroservo::math::Vec2;
use hydroservo::plant::arm::{ArmParams, ArmTrig};
use hydroservo::plant::mechanism::Mechanism;
use hydroservo::plant::three_link::{Link, ThreeLinkArm};
use hydroservo::plant::two_link::Payload;
use hydroservo::reference;
use nalgebra::Matrix3;

fn arm(links: [Link; 3], payload: f64) -> ThreeLinkArm {
    let mounts = [0, 1, 2].map(reference::three_link_mount);
    ThreeLinkArm::new(links, 9.81, Payload { initial_mass: payload, steps: Vec::new() }, mounts)
}

/// cos and sin of the absolute link angles at joint angles `q`.
fn directions(q: [f64; 3]) -> [(f64, f64); 3] {
    let mut theta = 0.0;
    q.map(|qi| {
        theta += qi;
        (theta.cos(), theta.sin())
    })
}

/// The Jacobian (x and y rows) of a point at distances `d[j]` along links
/// `j = 0..=i` (the last is the point's own link).
fn jacobian(q: [f64; 3], d: &[f64]) -> [[f64; 3]; 2] {
    let e = directions(q);
    let mut jac = [[0.0; 3]; 2];
    for k in 0..3 {
        for (j, dj) in d.iter().enumerate().skip(k) {
            jac[0][k] += -dj * e[j].1;
            jac[1][k] += dj * e[j].0;
        }
    }
    jac
}

/// The distances along each link to link `i`'s centre, and to the tip.
fn centre_distances(links: &[Link; 3], i: usize) -> Vec<f64> {
    (0..=i).map(|j| if j == i { links[j].centre } else { links[j].length }).collect()
}

fn mass_matrix_by_jacobians(links: &[Link; 3], m_p: f64, q: [f64; 3]) -> Matrix3<f64> {
    let mut m = Matrix3::zeros();
    let mut add = |mass: f64, jac: [[f64; 3]; 2]| {
        for r in 0..3 {
            for c in 0..3 {
                m[(r, c)] += mass * (jac[0][r] * jac[0][c] + jac[1][r] * jac[1][c]);
            }
        }
    };
    for i in 0..3 {
        add(links[i].mass, jacobian(q, &centre_distances(links, i)));
    }
    add(m_p, jacobian(q, &links.map(|l| l.length)));
    for (i, link) in links.iter().enumerate() {
        // Link i turns at q_1' + ... + q_i'.
        for r in 0..=i {
            for c in 0..=i {
                m[(r, c)] += link.inertia;
            }
        }
    }
    m
}

fn potential(links: &[Link; 3], m_p: f64, g: f64, q: [f64; 3]) -> f64 {
    let e = directions(q);
    let (mut y, mut v) = (0.0, 0.0);
    for i in 0..3 {
        v += links[i].mass * (y + links[i].centre * e[i].1);
        y += links[i].length * e[i].1;
    }
    g * (v + m_p * y)
}

fn poses() -> [[f64; 3]; 4] {
    [[0.3, -0.4, 0.2], [1.1, -1.6, 0.9], [-0.2, 0.5, -1.2], [0.0, 0.0, 0.0]]
}

fn close(actual: f64, expected: f64, scale: f64, tol: f64, what: &str) {
    assert!((actual - expected).abs() <= tol * scale, "{what}: {actual} against {expected} (scale {scale})");
}

#[test]
fn mass_matrix_is_the_links_jacobians() {
    let links = reference::three_links();
    let a = arm(links, 5.0);
    for q in poses() {
        let m = a.mass_matrix(&directions(q), 5.0);
        let by_hand = mass_matrix_by_jacobians(&links, 5.0, q);
        let scale = by_hand.abs().max();
        for r in 0..3 {
            for c in 0..3 {
                close(m[(r, c)], by_hand[(r, c)], scale, 1e-12, &format!("M[{r}][{c}] at q = {q:?}"));
                close(m[(r, c)], m[(c, r)], scale, 1e-12, "symmetry");
            }
        }
        assert!(m.cholesky().is_some(), "M positive definite at {q:?}");
    }
}

#[test]
fn gravity_is_the_gradient_of_the_potential() {
    let links = reference::three_links();
    let a = arm(links, 5.0);
    let h = 1e-6;
    for q in poses() {
        let g = a.inverse_dynamics(&directions(q), [0.0; 3], [0.0; 3], 5.0, 9.81);
        for i in 0..3 {
            let (mut up, mut down) = (q, q);
            up[i] += h;
            down[i] -= h;
            let grad = (potential(&links, 5.0, 9.81, up) - potential(&links, 5.0, 9.81, down)) / (2.0 * h);
            close(g[i], grad, 100.0, 1e-7, &format!("g[{i}] at {q:?}"));
        }
    }
}

#[test]
fn coriolis_terms_are_the_christoffel_symbols_of_the_mass_matrix() {
    let links = reference::three_links();
    let a = arm(links, 5.0);
    let h = 1e-6;
    let qd = [0.7, -1.3, 2.1];
    for q in poses() {
        let c = a.inverse_dynamics(&directions(q), qd, [0.0; 3], 5.0, 0.0);
        // dM/dq_k by central differences of the independent M.
        let dm: Vec<Matrix3<f64>> = (0..3)
            .map(|k| {
                let (mut up, mut down) = (q, q);
                up[k] += h;
                down[k] -= h;
                (mass_matrix_by_jacobians(&links, 5.0, up) - mass_matrix_by_jacobians(&links, 5.0, down)) / (2.0 * h)
            })
            .collect();
        for i in 0..3 {
            let mut by_hand = 0.0;
            for j in 0..3 {
                for k in 0..3 {
                    by_hand += (dm[k][(i, j)] - 0.5 * dm[i][(j, k)]) * qd[j] * qd[k];
                }
            }
            close(c[i], by_hand, 10.0, 1e-7, &format!("c[{i}] at {q:?}"));
        }
    }
}

/// With link 3 of no length, mass or inertia, the arm is the paper's
/// two-link arm with the payload at the tip of link 2: its closed-form
/// mass matrix, Coriolis and gravity terms (model.md section 1.4).
#[test]
fn without_link_three_it_is_the_two_link_arm() {
    let two: ArmParams = reference::arm();
    let links = [
        Link { length: two.l1, mass: two.m1, centre: two.lc1, inertia: two.i1 },
        Link { length: two.l2, mass: two.m2, centre: two.lc2, inertia: two.i2 },
        Link { length: 1e-300, mass: 1e-300, centre: 0.0, inertia: 0.0 },
    ];
    let a = arm(links, reference::PAYLOAD);
    let m_p = reference::PAYLOAD;
    for q in poses() {
        let trig = ArmTrig::from_angles(Vec2::new(q[0], q[1]));
        let m2 = two.mass_matrix(&trig, m_p);
        let m3 = a.mass_matrix(&directions(q), m_p);
        let scale = m2.abs().max();
        for r in 0..2 {
            for c in 0..2 {
                close(m3[(r, c)], m2[(r, c)], scale, 1e-12, &format!("M[{r}][{c}]"));
            }
        }
        let qd = Vec2::new(0.8, -1.1);
        let qdd = Vec2::new(-2.0, 3.0);
        let tau2 = two.mass_matrix(&trig, m_p) * qdd + two.coriolis(&trig, qd, m_p) + two.gravity_torque(&trig, m_p);
        let tau3 = a.inverse_dynamics(&directions(q), [qd[0], qd[1], 0.0], [qdd[0], qdd[1], 0.0], m_p, two.gravity);
        for i in 0..2 {
            close(tau3[i], tau2[i], tau2.abs().max(), 1e-12, &format!("tau[{i}] at {q:?}"));
        }
    }
}

/// The free arm (no piston forces) keeps its kinetic plus potential energy,
/// integrated as the simulator integrates it: in piston coordinates,
/// through the mounts, by RK4 at 0.1 ms over 0.6 s.
#[test]
fn the_free_arm_keeps_its_energy_in_piston_coordinates() {
    let a = arm(reference::three_links(), 5.0);
    let strokes = [0, 1, 2].map(|i| reference::three_link_actuator(i).cylinder.stroke);
    let mut x = [0.0; 6];
    let _ = a.start(0.0, &strokes.map(|s| 0.5 * s), &[0.05, -0.03, 0.04], &mut x);
    let rates = |x: &[f64; 6]| {
        let mut dx = [0.0; 6];
        let pose = a.pose(0.0, x);
        a.rates(0.0, x, &pose, &[0.0; 3], &mut dx);
        dx
    };
    let step = |x: &[f64; 6], k: &[f64; 6], h: f64| std::array::from_fn::<f64, 6, _>(|i| x[i] + h * k[i]);
    let e0 = a.mechanical_energy(0.0, &x);
    let h = 1e-4;
    let (mut worst, mut swing): (f64, f64) = (0.0, 0.0);
    for _ in 0..6000 {
        let k1 = rates(&x);
        let k2 = rates(&step(&x, &k1, h / 2.0));
        let k3 = rates(&step(&x, &k2, h / 2.0));
        let k4 = rates(&step(&x, &k3, h));
        for i in 0..6 {
            x[i] += h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        }
        let e = a.mechanical_energy(0.0, &x);
        worst = worst.max((e - e0).abs());
        // The kinetic energy it reached: the scale of the exchange.
        let mut still = x;
        still[3..].fill(0.0);
        swing = swing.max(e - a.mechanical_energy(0.0, &still));
    }
    assert!(x.iter().all(|v| v.is_finite()), "{x:?}");
    assert!(swing > 1.0, "the arm fell and swung: {swing} J of kinetic energy");
    assert!(worst < 1e-8 * swing, "energy drift {worst:e} J against a swing of {swing} J");
}
