//! The parts against `run`: the closed loop's outputs are the trajectory's
//! columns bit for bit, and so are the plant and the controller chained
//! without a delay; rollback repeats a step bit for bit.

use std::path::Path;

use super::{Causality, Model, Part};
use crate::run::run;
use crate::scenario::{Scenario, load_preset};

fn short(preset: &str, duration: f64) -> Scenario {
    let mut s = load_preset(preset).unwrap();
    s.config.duration = duration;
    s.windows.retain(|(_, w)| w.end <= duration);
    s.record_every = 1;
    s
}

fn index(m: &Model, name: &str) -> usize {
    m.variables().iter().position(|v| v.name == name).unwrap_or_else(|| panic!("no variable {name}"))
}

#[test]
fn the_closed_loop_gives_the_trajectory_bit_for_bit() {
    let s = short("fig7-aflsc-lab", 0.2);
    let table = run(&s).unwrap().table;
    let mut m = Model::new(s.clone(), Part::ClosedLoop, Path::new(".")).unwrap();
    m.initialise().unwrap();
    let dt = m.sample_period();
    for k in 0..table.rows() {
        for c in &table.columns {
            let got = m.get(index(&m, &c.name)).unwrap();
            assert_eq!(got.to_bits(), c.values[k].to_bits(), "{} at sample {k}", c.name);
        }
        if k + 1 < table.rows() {
            m.step(k as f64 * dt, dt).unwrap();
        }
    }
}

#[test]
fn plant_and_controller_chained_give_the_trajectory() {
    // Laboratory sensors; a pump-fed supply with its pressure measured; the
    // Kalman estimator (an acceleration input).
    for preset in ["fig4-flsc-lab", "pump-servo-flsc-lab", "fig7-aflsc-lab-kalman"] {
        let s = short(preset, 0.1);
        let axes = s.axes.len();
        let table = run(&s).unwrap().table;
        let mut plant = Model::new(s.clone(), Part::Plant, Path::new(".")).unwrap();
        let mut law = Model::new(s.clone(), Part::Controller, Path::new(".")).unwrap();
        plant.initialise().unwrap();
        law.initialise().unwrap();
        let dt = plant.sample_period();
        let law_inputs: Vec<usize> =
            (0..law.variables().len()).filter(|&i| law.variables()[i].causality == Causality::Input).collect();
        for k in 0..table.rows() - 1 {
            let t = k as f64 * dt;
            for &i in &law_inputs {
                let name = &law.variables()[i].name;
                if let Some(j) = plant.variables().iter().position(|v| &v.name == name) {
                    law.set(i, plant.get(j).unwrap()).unwrap();
                }
            }
            law.step(t, dt).unwrap();
            for axis in 1..=axes {
                let u = law.get(index(&law, &format!("u{axis}"))).unwrap();
                assert_eq!(u, table.get(&format!("u{axis}")).unwrap()[k], "{preset}: u{axis} at sample {k}");
                plant.set(index(&plant, &format!("u{axis}")), u).unwrap();
            }
            plant.step(t, dt).unwrap();
            for name in ["x1".to_string(), format!("v{axes}"), "pA1".into(), format!("pB{axes}")] {
                let got = plant.get(index(&plant, &name)).unwrap();
                assert_eq!(got, table.get(&name).unwrap()[k + 1], "{preset}: {name}");
            }
        }
    }
}

#[test]
fn a_rolled_back_step_repeats_bit_for_bit_and_a_bad_step_is_refused() {
    let s = short("fig3-flsc-sim", 0.05);
    let mut m = Model::new(s, Part::ClosedLoop, Path::new(".")).unwrap();
    m.initialise().unwrap();
    let dt = m.sample_period();
    m.step(0.0, 10.0 * dt).unwrap();
    let saved = m.snapshot().unwrap();
    m.step(10.0 * dt, 20.0 * dt).unwrap();
    let first: Vec<f64> = (0..m.variables().len()).map(|i| m.get(i).unwrap()).collect();
    m.restore(&saved).unwrap();
    m.step(10.0 * dt, 20.0 * dt).unwrap();
    let again: Vec<f64> = (0..m.variables().len()).map(|i| m.get(i).unwrap()).collect();
    assert_eq!(
        first.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
        again.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
    );
    let e = m.step(30.0 * dt, 1.5 * dt).unwrap_err();
    assert!(e.contains("not a whole multiple of the internal step"), "{e}");
}

#[test]
fn the_controller_part_refuses_an_open_loop_scenario() {
    let s = load_preset("open-loop-sine").unwrap();
    let e = Model::new(s, Part::Controller, Path::new(".")).err().unwrap();
    assert!(e.contains("open-loop") && e.contains("allowed"), "{e}");
}

/// A master's exchange at every sample: the controller steps on the
/// plant's outputs at `t_k` while the plant steps on the controller's
/// outputs of the step before. That is the closed loop with each command
/// one sample late, bit for bit.
#[test]
fn plant_and_controller_exchanged_at_each_step_are_the_loop_with_commands_one_sample_late() {
    let s = short("fig3-flsc-sim", 0.05);
    let mut plant = Model::new(s.clone(), Part::Plant, Path::new(".")).unwrap();
    let mut law = Model::new(s.clone(), Part::Controller, Path::new(".")).unwrap();
    let mut delayed = Model::new(s, Part::ClosedLoop, Path::new(".")).unwrap();
    delayed.set(index(&delayed, super::COMMAND_DELAY), 1.0).unwrap();
    assert!(delayed.set(index(&delayed, super::COMMAND_DELAY), 2.0).unwrap_err().contains("allowed are 0 and 1"));
    for m in [&mut plant, &mut law, &mut delayed] {
        m.initialise().unwrap();
    }
    let dt = plant.sample_period();
    let measured: Vec<(usize, usize)> = (0..law.variables().len())
        .filter(|&i| law.variables()[i].causality == Causality::Input)
        .filter_map(|i| plant.variables().iter().position(|v| v.name == law.variables()[i].name).map(|j| (i, j)))
        .collect();
    assert!(!measured.is_empty());
    for k in 0..250 {
        let t = k as f64 * dt;
        let held: Vec<f64> = (1..=2).map(|a| law.get(index(&law, &format!("u{a}"))).unwrap()).collect();
        for &(i, j) in &measured {
            law.set(i, plant.get(j).unwrap()).unwrap();
        }
        for (a, u) in held.iter().enumerate() {
            plant.set(index(&plant, &format!("u{}", a + 1)), *u).unwrap();
        }
        law.step(t, dt).unwrap();
        plant.step(t, dt).unwrap();
        delayed.step(t, dt).unwrap();
        for name in ["x1", "v2", "pA1", "pB2"] {
            let (a, b) = (plant.get(index(&plant, name)).unwrap(), delayed.get(index(&delayed, name)).unwrap());
            assert_eq!(a.to_bits(), b.to_bits(), "{name} at sample {}", k + 1);
        }
    }
}
