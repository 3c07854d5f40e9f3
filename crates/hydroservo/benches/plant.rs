//! Inner-loop benchmarks: one right-hand side of each plant, one RK4 step.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use hydroservo::plant::Plant;
use hydroservo::reference;
use hydroservo::sim::integrator::rk4_step;

fn right_hand_side(c: &mut Criterion) {
    let robot = reference::robot();
    let x = robot
        .rest_state(0.0, &[0.125, 0.06])
        .expect("mid stroke is reachable");
    let mut x = x;
    x[2] = 0.1;
    x[3] = -0.05;
    let u = [0.2, -0.1];
    c.bench_function("robot right-hand side", |b| {
        b.iter(|| robot.derivatives(black_box(0.5), black_box(&x), black_box(&u)))
    });
    c.bench_function("robot RK4 step", |b| {
        b.iter(|| rk4_step(&robot, black_box(0.5), black_box(&x), black_box(&u), 1e-4))
    });
}

criterion_group!(benches, right_hand_side);
criterion_main!(benches);
