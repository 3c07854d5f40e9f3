//! The inner loop allocates nothing: controller steps, sensor samples and
//! the closed loop's per-sample work, counted by a global allocator.
//!
//! Allocations are counted per thread, so that the test harness's own
//! threads do not count.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use hydroservo::control::aflsc::Aflsc;
use hydroservo::control::flpc::Flpc;
use hydroservo::control::flsc::{Flsc, FlscLaw};
use hydroservo::control::linear::{Linear, LinearGains};
use hydroservo::control::linearised::LinearisedAxis;
use hydroservo::control::{AxisModel, ControlInput, ControlLaw, Controller};
use hydroservo::plant::Plant;
use hydroservo::reference;
use hydroservo::sensing::{LabSensors, SensorModel};
use hydroservo::signals::{Measurement, RefSample};
use hydroservo::sim::closed_loop::{Axis, SimConfig, simulate};
use hydroservo::sim::integrator::Integrator;
use hydroservo::time_signal::Signal;

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // A const-initialised thread-local without destructor: no allocation here.
        let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

fn axes(kind: usize) -> [Axis; 2] {
    let models = AxisModel::nominal_models(&reference::robot());
    std::array::from_fn(|i| {
        let law = FlscLaw { model: models[i], gains: [40.0, 800.0], lambda: 1e-8 };
        let controller = match kind {
            0 => Controller::Linear(Linear {
                gains: LinearGains { k_p: 4.0, k_ff: 2.3 },
                plant: LinearisedAxis::at(&models[i], 0.06),
                design_gain_margin: None,
            }),
            1 => Controller::Flpc(Flpc::new(models[i], [350.0, 41600.0, 1.74e6])),
            2 => Controller::Flsc(Flsc::new(law)),
            _ => Controller::Aflsc(Aflsc::new(law, [10.0, 1000.0, 1000.0], [0.0; 3])),
        };
        Axis { controller, reference: Some(Signal::sweep(models[i].cylinder.stroke, 3.0)) }
    })
}

#[test]
fn inner_loop_allocates_nothing() {
    // The counter sees this thread's allocations.
    let before = allocations();
    let boxed = std::hint::black_box(Box::new([0u8; 64]));
    assert_eq!(allocations(), before + 1);
    drop(boxed);

    // One controller step, for every law.
    let input = ControlInput {
        t: 0.3,
        dt: 1e-3,
        reference: Some(RefSample { position: 0.1, velocity: 0.2, acceleration: 0.3, jerk: 1.0 }),
        measured: Measurement {
            position: 0.101,
            velocity: 0.19,
            acceleration: Some(0.2),
            pressure_a: 65e5,
            pressure_b: 55e5,
            supply_pressure: None,
        },
    };
    for kind in 0..4 {
        let [axis, _] = axes(kind);
        let before = allocations();
        let mut state = axis.controller.initial_state();
        for _ in 0..1000 {
            state = axis.controller.step(&state, &input).0;
        }
        assert_eq!(allocations() - before, 0, "{} allocates", axis.controller.name());
    }

    // A whole run allocates a fixed amount up front, whatever its length.
    let robot = reference::robot();
    let lab = SensorModel::Laboratory(LabSensors::paper());
    for (kind, sensors) in [(1, SensorModel::Ideal), (3, lab.clone()), (2, lab)] {
        for integrator in [
            Integrator::Heun { substeps: 4 },
            Integrator::Ssprk3 { substeps: 4 },
            Integrator::Ab3 { substeps: 4 },
            Integrator::Rk4 { substeps: 4 },
            Integrator::Dopri5 { rtol: 1e-6 },
        ] {
            let a = axes(kind);
            let start = a.each_ref().map(|x| x.reference.as_ref().unwrap().sample(0.0).position);
            let x0 = robot.rest_state(0.0, &start).unwrap();
            let count = |duration: f64| {
                let config = SimConfig { sample_rate: 1000.0, duration, integrator, seed: 1 };
                let before = allocations();
                let out = simulate(&robot, x0, &a, &sensors, &config).unwrap();
                let n = allocations() - before;
                drop(out);
                n
            };
            let (short, long) = (count(0.1), count(0.5));
            assert_eq!(
                short,
                long,
                "{:?} with {integrator:?}: allocations grow with the run ({short} vs {long})",
                a[0].controller.name()
            );
        }
    }
}
