//! A communication step allocates nothing: each part of fig7 (laboratory
//! sensors, AFLSC) and of the pump-fed servo stepped 1000 times (the
//! controller on the plant's signals at rest), counted by
//! a global allocator per thread (the harness's threads do not count).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::path::Path;

use hydroservo_study::fmu::{Causality, Model, Part};
use hydroservo_study::scenario::load_preset;

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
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

#[test]
fn a_communication_step_allocates_nothing() {
    for preset in ["fig7-aflsc-lab", "pump-servo-flsc-lab"] {
        for part in Part::ALL {
            let s = load_preset(preset).unwrap();
            let mut m = Model::new(s.clone(), part, Path::new(".")).unwrap();
            // The controller's measured inputs: the plant's at rest.
            let plant = Model::new(s, Part::Plant, Path::new(".")).unwrap();
            for (i, v) in m.variables().to_vec().iter().enumerate() {
                if let Some(j) =
                    plant.variables().iter().position(|p| p.name == v.name && v.causality == Causality::Input)
                {
                    m.set(i, plant.get(j).unwrap()).unwrap();
                }
            }
            m.initialise().unwrap();
            let dt = m.sample_period();
            m.step(0.0, dt).unwrap();
            let before = allocations();
            for k in 1..1000 {
                m.step(k as f64 * dt, dt).unwrap();
            }
            assert_eq!(allocations() - before, 0, "{preset}, {part}");
        }
    }
}
