//! What each part shows an importer: its outputs, read off the record of
//! the last sample, and its inputs, each a place in the sample it sets.
//! The closed loop's outputs are `trajectory.csv`'s columns (the run's own
//! layout); the plant's are its true signals and what its sensors read;
//! the controller's are the commands and the laws' channels.

use hydroservo::control::{ControlLaw, Controller};
use hydroservo::sensing::SensorModel;
use hydroservo::sim::closed_loop::{Axis, Record};

use super::part::Part;
use crate::run::layout::{PlantColumns, layout};
use crate::table::Quantity;

/// An output's value, read off a sample's record.
pub(crate) type ReadFn<const A: usize> = Box<dyn Fn(&Record<A>) -> f64 + Send + Sync>;

/// One output: name, unit and how to read it.
pub(crate) struct Output<const A: usize> {
    pub(crate) name: String,
    pub(crate) unit: &'static str,
    pub(crate) read: ReadFn<A>,
}

/// A measured signal of one axis, as the controller's inputs name it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum MeasuredSignal {
    Position,
    Velocity,
    Acceleration,
    PressureA,
    PressureB,
}

/// One of a reference's derivatives.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum ReferenceSignal {
    Position,
    Velocity,
    Acceleration,
    Jerk,
}

/// Where an input goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum InputSlot {
    /// Axis `i`'s valve command (plant).
    Command(usize),
    /// A measured signal of axis `i` (controller).
    Measured(usize, MeasuredSignal),
    /// The measured supply pressure (controller, on a supply with a state).
    MeasuredSupply,
    /// A derivative of axis `i`'s reference (controller).
    Reference(usize, ReferenceSignal),
}

/// The SI unit of a column of `quantity`; a channel's is its law's.
fn unit(quantity: Quantity, axes: &[Axis]) -> &'static str {
    use Quantity as Q;
    match quantity {
        Q::Time => "s",
        Q::Position | Q::Reference | Q::Error | Q::MeasuredPosition | Q::EstimatedPosition => "m",
        Q::Velocity | Q::ReferenceVelocity | Q::MeasuredVelocity | Q::EstimatedVelocity => "m/s",
        Q::Acceleration | Q::ReferenceAcceleration | Q::EstimatedAcceleration => "m/s^2",
        Q::ReferenceJerk => "m/s^3",
        Q::PressureA | Q::PressureB | Q::SupplyPressure => "Pa",
        Q::MeasuredPressureA | Q::MeasuredPressureB | Q::MeasuredSupplyPressure => "Pa",
        Q::DeficitA | Q::DeficitB => "m^3",
        Q::Command | Q::Spool => "",
        Q::Channel(name) => {
            axes.iter().flat_map(|a| a.controller.channels()).find(|c| c.name == name).map_or("", |c| c.unit)
        }
    }
}

/// Whether a column of `quantity` is among the plant part's outputs.
fn plant_shows(quantity: Quantity) -> bool {
    use Quantity as Q;
    matches!(
        quantity,
        Q::Position
            | Q::Velocity
            | Q::PressureA
            | Q::PressureB
            | Q::SupplyPressure
            | Q::Spool
            | Q::Acceleration
            | Q::DeficitA
            | Q::DeficitB
    )
}

/// The measured signals every sensor model gives (acceleration where it
/// provides one), named `<signal><i>_meas` whatever the model.
fn measured_signals(sensors: &SensorModel) -> Vec<(MeasuredSignal, &'static str, &'static str)> {
    let mut signals = vec![(MeasuredSignal::Position, "x", "m"), (MeasuredSignal::Velocity, "v", "m/s")];
    if sensors.provides().acceleration {
        signals.push((MeasuredSignal::Acceleration, "a", "m/s^2"));
    }
    signals.push((MeasuredSignal::PressureA, "pA", "Pa"));
    signals.push((MeasuredSignal::PressureB, "pB", "Pa"));
    signals
}

/// The outputs of `part`, in order.
pub(crate) fn outputs<const A: usize>(
    part: Part,
    axes: &[Axis; A],
    sensors: &SensorModel,
    plant: PlantColumns<A>,
) -> Vec<Output<A>> {
    let cols = layout(axes, sensors, plant);
    let shown = |q: Quantity| match part {
        Part::ClosedLoop => true,
        Part::Plant => plant_shows(q),
        Part::Controller => matches!(q, Quantity::Command | Quantity::Channel(_)),
    };
    let mut out: Vec<Output<A>> = cols
        .into_iter()
        .filter(|c| shown(c.quantity))
        .map(|c| Output { name: c.name(), unit: unit(c.quantity, axes), read: c.value })
        .collect();
    if part == Part::Plant {
        for (signal, stem, unit) in measured_signals(sensors) {
            for i in 0..A {
                let read: ReadFn<A> = Box::new(move |r| {
                    let m = &r.axes[i].measured;
                    match signal {
                        MeasuredSignal::Position => m.position,
                        MeasuredSignal::Velocity => m.velocity,
                        MeasuredSignal::Acceleration => m.acceleration.unwrap_or(f64::NAN),
                        MeasuredSignal::PressureA => m.pressure_a,
                        MeasuredSignal::PressureB => m.pressure_b,
                    }
                });
                out.push(Output { name: format!("{stem}{}_meas", i + 1), unit, read });
            }
        }
        if plant.supply_state {
            let read: ReadFn<A> =
                Box::new(|r| r.axes.first().and_then(|a| a.measured.supply_pressure).unwrap_or(f64::NAN));
            out.push(Output { name: "pS_meas".into(), unit: "Pa", read });
        }
    }
    out
}

/// The inputs of `part`, in order: name, unit, slot.
pub(crate) fn inputs<const A: usize>(
    part: Part,
    axes: &[Axis; A],
    sensors: &SensorModel,
    supply_state: bool,
) -> Vec<(String, &'static str, InputSlot)> {
    let mut inputs = Vec::new();
    match part {
        Part::ClosedLoop => {}
        Part::Plant => {
            for i in 0..A {
                inputs.push((Quantity::Command.column(i), "", InputSlot::Command(i)));
            }
        }
        Part::Controller => {
            for (signal, stem, unit) in measured_signals(sensors) {
                for i in 0..A {
                    inputs.push((format!("{stem}{}_meas", i + 1), unit, InputSlot::Measured(i, signal)));
                }
            }
            if supply_state {
                inputs.push(("pS_meas".into(), "Pa", InputSlot::MeasuredSupply));
            }
            let derivatives = [
                (ReferenceSignal::Position, Quantity::Reference, "m"),
                (ReferenceSignal::Velocity, Quantity::ReferenceVelocity, "m/s"),
                (ReferenceSignal::Acceleration, Quantity::ReferenceAcceleration, "m/s^2"),
                (ReferenceSignal::Jerk, Quantity::ReferenceJerk, "m/s^3"),
            ];
            for i in (0..A).filter(|&i| axes[i].reference.is_some()) {
                for (signal, quantity, unit) in derivatives {
                    inputs.push((quantity.column(i), unit, InputSlot::Reference(i, signal)));
                }
            }
        }
    }
    inputs
}

/// Whether an axis runs open loop (no law for the controller part to hold).
pub(crate) fn axis_is_open_loop(axis: &Axis) -> bool {
    matches!(axis.controller, Controller::OpenLoop(_))
}
