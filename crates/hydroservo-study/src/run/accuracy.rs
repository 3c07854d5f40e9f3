//! How accurately a fixed-step method integrates a scenario's plant, and
//! the cheapest method that meets an accuracy target.
//!
//! The error is the integrator's alone. The scenario runs once, closed
//! loop, with the reference method (RK4 with ten times the candidate's
//! steps per sample); its valve commands `u_k` are then replayed through
//! the plant, held over each sample as the loop holds them, by the
//! reference and by the candidate from the same start state:
//!
//! ```text
//! e_x = max_k,i |x_i(t_k) - x_i_ref(t_k)|,   e_p = max_k,i |p_i(t_k) - p_i_ref(t_k)|
//! ```
//!
//! over every sample, axis and chamber. Comparing two closed-loop runs
//! instead would measure the loop's sensitivity, not the integrator: a
//! laboratory sensor's 1 um quantisation turns a nanometre of difference
//! into a whole level and a different command from then on, and an
//! adaptive law carries that to the end (fig7-aflsc-lab's RK4 with 5 and
//! with 50 substeps differ by 11 um that way, while its plant integration
//! differs by far less).
//!
//! [`cheapest`] searches each method's fewest steps per sample that meet a
//! target and ranks the methods by right-hand sides per sample.

use hydroservo::plant::{AxisStart, Plant, PlantVisitor};
use hydroservo::sim::closed_loop::valve_command;
use hydroservo::sim::integrator::Integrator;
use hydroservo::sim::replay::replay;

use super::error::RunError;
use super::runner::run;
use crate::scenario::Scenario;

/// The largest differences from the reference over a whole run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Accuracy {
    /// The method measured.
    pub method: Integrator,
    /// The reference it was measured against.
    pub reference: Integrator,
    /// Largest piston position difference \[m\].
    pub position: f64,
    /// Largest chamber pressure difference \[Pa\].
    pub pressure: f64,
}

/// What a method must meet: the issue's defaults are 1 um and 0.01 bar.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Target {
    /// Largest allowed position difference \[m\].
    pub position: f64,
    /// Largest allowed pressure difference \[Pa\].
    pub pressure: f64,
}

impl Default for Target {
    fn default() -> Self {
        Target { position: 1e-6, pressure: 1e3 }
    }
}

impl Accuracy {
    /// Whether the differences are within `target`.
    pub fn meets(&self, target: Target) -> bool {
        self.position <= target.position && self.pressure <= target.pressure
    }
}

/// RK4 with ten times `method`'s steps per sample.
pub fn reference_for(method: Integrator) -> anyhow::Result<Integrator> {
    match method.substeps() {
        Some(n) => Ok(Integrator::Rk4 { substeps: 10 * n }),
        None => Err(anyhow::anyhow!(
            "integrator.method = \"{}\": its accuracy is measured for the fixed-step methods \
             \"heun\", \"ssprk3\" and \"rk4\"",
            method.name()
        )),
    }
}

/// The valve commands of `s` run closed loop with `reference`, one per
/// sample interval and axis, as the plant saw them.
fn commands(s: &Scenario, reference: Integrator) -> anyhow::Result<Vec<Vec<f64>>> {
    let mut r = s.clone();
    r.config.integrator = reference;
    r.record_every = 1;
    let out = run(&r)?;
    let intervals = r.config.intervals();
    (0..s.axes.len())
        .map(|i| {
            let u = out
                .table
                .get(&format!("u{}", i + 1))
                .ok_or_else(|| anyhow::anyhow!("the run has no column u{}: nothing to replay", i + 1))?;
            Ok(u[..intervals].iter().map(|&u| valve_command(u)).collect())
        })
        .collect()
}

/// The integration error of `method` on `s` (see the module doc).
pub fn accuracy(s: &Scenario, method: Integrator) -> anyhow::Result<Accuracy> {
    let reference = reference_for(method)?;
    let u = commands(s, reference)?;
    accuracy_on(s, method, reference, &u)
}

fn accuracy_on(s: &Scenario, method: Integrator, reference: Integrator, u: &[Vec<f64>]) -> anyhow::Result<Accuracy> {
    let (position, pressure) = s.plant.visit(Compare { s, method, reference, u })?;
    Ok(Accuracy { method, reference, position, pressure })
}

/// Replays the commands with both methods and keeps the largest differences.
struct Compare<'a> {
    s: &'a Scenario,
    method: Integrator,
    reference: Integrator,
    u: &'a [Vec<f64>],
}

impl PlantVisitor for Compare<'_> {
    type Output = Result<(f64, f64), RunError>;

    fn visit<P: Plant<N, A>, const N: usize, const A: usize>(self, plant: &P) -> Self::Output {
        let s = self.s;
        let start: [AxisStart; A] = std::array::from_fn(|i| s.axes[i].start);
        let x0 = plant.start_state(0.0, &start)?;
        let commands: Vec<[f64; A]> =
            (0..self.u.first().map_or(0, Vec::len)).map(|k| std::array::from_fn(|i| self.u[i][k])).collect();
        let period = 1.0 / s.config.sample_rate;
        // The reference's signals per sample: position, pressure A, pressure B per axis.
        let mut truth = Vec::with_capacity((commands.len() + 1) * A);
        replay(plant, self.reference, 0.0, period, x0, &commands, |_, sig| {
            truth.extend(sig.iter().map(|c| [c.position, c.pressure_a, c.pressure_b]));
        })?;
        let (mut position, mut pressure) = (0.0_f64, 0.0_f64);
        let replayed = replay(plant, self.method, 0.0, period, x0, &commands, |k, sig| {
            for (c, t) in sig.iter().zip(&truth[k * A..(k + 1) * A]) {
                position = position.max((c.position - t[0]).abs());
                pressure = pressure.max((c.pressure_a - t[1]).abs()).max((c.pressure_b - t[2]).abs());
            }
        });
        // A method whose step is too long for the plant diverges: its error
        // is unbounded, which is an answer, not a failure of the measurement.
        match replayed {
            Ok(_) => Ok((position, pressure)),
            Err(_) => Ok((f64::INFINITY, f64::INFINITY)),
        }
    }
}

/// A method and its fewest steps per sample that meet the target.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Choice {
    /// The method with those steps.
    pub accuracy: Accuracy,
    /// Right-hand-side evaluations per sample: the cost.
    pub evaluations_per_sample: usize,
}

/// The largest number of steps per sample [`cheapest`] tries.
const MOST_SUBSTEPS: usize = 1000;

/// For each fixed-step method, the fewest steps per sample whose error on
/// `s` is within `target`, cheapest first. Steps are searched upward from
/// one, doubling until the target is met (a step too long for the plant's
/// fastest mode diverges, an infinite error) and then bisecting: the error
/// falls with the step on every plant tried, so the first that meets it is
/// the fewest. RK4 is searched first; a method is then searched only up to
/// the cost of the cheapest found so far, and left out when it does not
/// meet the target within it (or within 1000 steps).
pub fn cheapest(s: &Scenario, target: Target) -> anyhow::Result<Vec<Choice>> {
    let mut choices: Vec<Choice> = Vec::new();
    for method in [
        Integrator::Rk4 { substeps: 1 },
        Integrator::Ssprk3 { substeps: 1 },
        Integrator::Ab3 { substeps: 1 },
        Integrator::Heun { substeps: 1 },
    ] {
        let make = |n| method.with_substeps(n).expect("a fixed-step method");
        let cost = |n: usize| make(n).evaluations_per_sample().expect("a fixed-step method");
        let budget = choices.iter().map(|c| c.evaluations_per_sample).min().unwrap_or(usize::MAX);
        // The cost grows with the steps: the most within the budget.
        let most = (1..=MOST_SUBSTEPS).take_while(|&n| cost(n) <= budget).last().unwrap_or(0);
        if most == 0 {
            continue;
        }
        let mut cache: Vec<(usize, Accuracy)> = Vec::new();
        let mut measure = |n: usize| -> anyhow::Result<Accuracy> {
            if let Some((_, a)) = cache.iter().find(|(m, _)| *m == n) {
                return Ok(*a);
            }
            let a = accuracy(s, make(n))?;
            cache.push((n, a));
            Ok(a)
        };
        let (mut low, mut high) = (0, 1);
        while !measure(high)?.meets(target) {
            if high == most {
                break;
            }
            low = high;
            high = (2 * high).min(most);
        }
        if !measure(high)?.meets(target) {
            continue;
        }
        while high - low > 1 {
            let mid = (low + high) / 2;
            if measure(mid)?.meets(target) { high = mid } else { low = mid }
        }
        choices.push(Choice { accuracy: measure(high)?, evaluations_per_sample: cost(high) });
    }
    choices.sort_by_key(|c| c.evaluations_per_sample);
    Ok(choices)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::load_preset;

    fn short(preset: &str, duration: f64) -> Scenario {
        let mut s = load_preset(preset).unwrap();
        s.config.duration = duration;
        for (_, w) in &mut s.windows {
            w.start = w.start.min(0.5 * duration);
            w.end = w.end.min(duration);
        }
        s
    }

    /// The commands are those the plant saw: replayed with the run's own
    /// method they give the run's positions and pressures bit for bit, and
    /// a method measured against itself has no error.
    #[test]
    fn the_replayed_commands_give_the_runs_own_trajectory() {
        for preset in ["fig7-aflsc-lab", "pump-servo-step", "single-rod-pid-step"] {
            let s = short(preset, 0.5);
            let method = Integrator::Rk4 { substeps: 3 };
            let u = commands(&s, method).unwrap();
            assert_eq!(accuracy_on(&s, method, method, &u).unwrap().position, 0.0, "{preset}");
            assert_eq!(accuracy_on(&s, method, method, &u).unwrap().pressure, 0.0, "{preset}");
            let mut r = s.clone();
            r.config.integrator = method;
            r.record_every = 1;
            let run = run(&r).unwrap();
            let x1 = run.table.get("x1").unwrap();
            let p_a1 = run.table.get("pA1").unwrap();
            let x0 = s.plant.visit(StartOf(&s)).unwrap();
            let mut k_seen = 0;
            s.plant
                .visit(Replayed {
                    s: &s,
                    method,
                    u: &u,
                    x0: &x0,
                    visit: &mut |k, x, p| {
                        assert_eq!((x, p), (x1[k], p_a1[k]), "{preset}: sample {k}");
                        k_seen = k;
                    },
                })
                .unwrap();
            assert_eq!(k_seen, s.config.intervals(), "{preset}: every sample compared");
        }
    }

    /// RK4's error on a smooth open-loop run falls 16-fold per halving of
    /// the step (within a factor of 2 either way), and `cheapest` gives, for
    /// each method, steps that meet the target where one fewer does not.
    #[test]
    fn errors_fall_with_the_step_and_the_cheapest_is_the_fewest() {
        let s = short("open-loop-sine", 1.0);
        let e = |n| accuracy(&s, Integrator::Rk4 { substeps: n }).unwrap().pressure;
        let ratio = e(1) / e(2);
        assert!((8.0..32.0).contains(&ratio), "RK4 pressure error ratio {ratio}");
        let target = Target { position: 1e-9, pressure: 1.0 };
        let choices = cheapest(&s, target).unwrap();
        assert!(!choices.is_empty());
        assert!(choices.windows(2).all(|w| w[0].evaluations_per_sample <= w[1].evaluations_per_sample));
        for c in &choices {
            assert!(c.accuracy.meets(target), "{c:?}");
            let n = c.accuracy.method.substeps().unwrap();
            assert_eq!(Some(c.evaluations_per_sample), c.accuracy.method.evaluations_per_sample());
            if n > 1 {
                let fewer = c.accuracy.method.with_substeps(n - 1).unwrap();
                assert!(!accuracy(&s, fewer).unwrap().meets(target), "{fewer:?} meets it too");
            }
        }
    }

    /// The adaptive method has no steps to choose: said, with the methods that do.
    #[test]
    fn the_adaptive_method_is_refused_with_the_fixed_step_ones_named() {
        let s = short("open-loop-sine", 0.1);
        let err = accuracy(&s, Integrator::Dopri5 { rtol: 1e-6 }).unwrap_err().to_string();
        assert!(err.contains("\"dopri5\"") && err.contains("\"heun\", \"ssprk3\" and \"rk4\""), "{err}");
    }

    struct StartOf<'a>(&'a Scenario);
    impl PlantVisitor for StartOf<'_> {
        type Output = Result<Vec<f64>, RunError>;
        fn visit<P: Plant<N, A>, const N: usize, const A: usize>(self, plant: &P) -> Self::Output {
            let start: [AxisStart; A] = std::array::from_fn(|i| self.0.axes[i].start);
            Ok(plant.start_state(0.0, &start)?.iter().copied().collect())
        }
    }

    /// The first axis's position and pressure A at each sample of a replay.
    struct Replayed<'a, F: FnMut(usize, f64, f64)> {
        s: &'a Scenario,
        method: Integrator,
        u: &'a [Vec<f64>],
        x0: &'a [f64],
        visit: &'a mut F,
    }
    impl<F: FnMut(usize, f64, f64)> PlantVisitor for Replayed<'_, F> {
        type Output = Result<(), RunError>;
        fn visit<P: Plant<N, A>, const N: usize, const A: usize>(self, plant: &P) -> Self::Output {
            let x0 = hydroservo::math::StateVec::<N>::from_iterator(self.x0.iter().copied());
            let commands: Vec<[f64; A]> = (0..self.u[0].len()).map(|k| std::array::from_fn(|i| self.u[i][k])).collect();
            let period = 1.0 / self.s.config.sample_rate;
            replay(plant, self.method, 0.0, period, x0, &commands, |k, sig| {
                (self.visit)(k, sig[0].position, sig[0].pressure_a)
            })?;
            Ok(())
        }
    }
}
