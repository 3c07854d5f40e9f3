//! The columns of `trajectory.csv`: what each holds and how it is read off
//! a sample's record.

use hydroservo::control::ControlLaw;
use hydroservo::sensing::SensorModel;
use hydroservo::sim::closed_loop::{Axis, AxisRecord, Record};

use crate::table::Quantity;

/// One column of `trajectory.csv`: what it holds and how to read it off a record.
pub(crate) struct LayoutColumn<const A: usize> {
    pub(crate) quantity: Quantity,
    pub(crate) axis: Option<usize>,
    pub(crate) value: Box<dyn Fn(&Record<A>) -> f64 + Send + Sync>,
}

impl<const A: usize> LayoutColumn<A> {
    pub(crate) fn name(&self) -> String {
        self.quantity.column(self.axis.unwrap_or(0))
    }
}

/// What the plant adds to the columns: a supply pressure of its own, and
/// which axes' chambers keep a cavitation deficit.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PlantColumns<const A: usize> {
    pub(crate) supply_state: bool,
    pub(crate) deficits: [bool; A],
}

/// The columns of `trajectory.csv`, in order: time; true positions,
/// velocities, pressures (A and B per axis) and commands; the supply
/// pressure where the supply has a state; reference and error of the axes
/// that have one, then their reference's velocity, acceleration and jerk;
/// spool and acceleration; the chambers' cavitation
/// deficits; with laboratory sensors what the controller saw (`_meas`, or
/// `_est` for the Kalman estimator's position, velocity and acceleration);
/// the controllers' channels, one channel at a time across the axes.
pub(crate) fn layout<const A: usize>(
    axes: &[Axis; A],
    sensors: &SensorModel,
    plant: PlantColumns<A>,
) -> Vec<LayoutColumn<A>> {
    let mut cols: Vec<LayoutColumn<A>> = Vec::new();
    let mut add = |quantity, axis, value: Box<dyn Fn(&Record<A>) -> f64 + Send + Sync>| {
        cols.push(LayoutColumn { quantity, axis, value })
    };
    fn per_axis<const A: usize>(
        add: &mut impl FnMut(Quantity, Option<usize>, Box<dyn Fn(&Record<A>) -> f64 + Send + Sync>),
        quantity: Quantity,
        f: fn(&AxisRecord) -> f64,
    ) {
        for i in 0..A {
            add(quantity, Some(i), Box::new(move |r| f(&r.axes[i])));
        }
    }
    add(Quantity::Time, None, Box::new(|r| r.t));
    per_axis(&mut add, Quantity::Position, |a| a.truth.position);
    per_axis(&mut add, Quantity::Velocity, |a| a.truth.velocity);
    for i in 0..A {
        add(Quantity::PressureA, Some(i), Box::new(move |r| r.axes[i].truth.pressure_a));
        add(Quantity::PressureB, Some(i), Box::new(move |r| r.axes[i].truth.pressure_b));
    }
    per_axis(&mut add, Quantity::Command, |a| a.control.u);
    if plant.supply_state {
        add(Quantity::SupplyPressure, None, Box::new(|r| r.supply_pressure.unwrap_or(f64::NAN)));
    }
    for (i, axis) in axes.iter().enumerate() {
        if axis.reference.is_some() {
            add(Quantity::Reference, Some(i), Box::new(move |r| r.axes[i].reference.map_or(f64::NAN, |x| x.position)));
            add(Quantity::Error, Some(i), Box::new(move |r| r.axes[i].error.unwrap_or(f64::NAN)));
        }
    }
    // The reference's derivatives, as the controller got them: with the
    // measured columns they are every input of the law, so a log of every
    // sample replays it.
    for (i, axis) in axes.iter().enumerate() {
        if axis.reference.is_some() {
            let derivative = |f: fn(&hydroservo::signals::RefSample) -> f64| {
                Box::new(move |r: &Record<A>| r.axes[i].reference.as_ref().map_or(f64::NAN, f))
                    as Box<dyn Fn(&Record<A>) -> f64 + Send + Sync>
            };
            add(Quantity::ReferenceVelocity, Some(i), derivative(|x| x.velocity));
            add(Quantity::ReferenceAcceleration, Some(i), derivative(|x| x.acceleration));
            add(Quantity::ReferenceJerk, Some(i), derivative(|x| x.jerk));
        }
    }
    per_axis(&mut add, Quantity::Spool, |a| a.truth.spool);
    per_axis(&mut add, Quantity::Acceleration, |a| a.truth.acceleration);
    for i in (0..A).filter(|&i| plant.deficits[i]) {
        add(Quantity::DeficitA, Some(i), Box::new(move |r| r.axes[i].truth.deficit_a));
        add(Quantity::DeficitB, Some(i), Box::new(move |r| r.axes[i].truth.deficit_b));
    }
    if sensors.estimates_state() {
        per_axis(&mut add, Quantity::EstimatedPosition, |a| a.measured.position);
        per_axis(&mut add, Quantity::EstimatedVelocity, |a| a.measured.velocity);
        per_axis(&mut add, Quantity::EstimatedAcceleration, |a| a.measured.acceleration.unwrap_or(f64::NAN));
        per_axis(&mut add, Quantity::MeasuredPressureA, |a| a.measured.pressure_a);
        per_axis(&mut add, Quantity::MeasuredPressureB, |a| a.measured.pressure_b);
    } else if *sensors != SensorModel::Ideal {
        per_axis(&mut add, Quantity::MeasuredPosition, |a| a.measured.position);
        per_axis(&mut add, Quantity::MeasuredVelocity, |a| a.measured.velocity);
        per_axis(&mut add, Quantity::MeasuredPressureA, |a| a.measured.pressure_a);
        per_axis(&mut add, Quantity::MeasuredPressureB, |a| a.measured.pressure_b);
    }
    if plant.supply_state && *sensors != SensorModel::Ideal {
        add(
            Quantity::MeasuredSupplyPressure,
            None,
            Box::new(|r| r.axes.first().and_then(|a| a.measured.supply_pressure).unwrap_or(f64::NAN)),
        );
    }
    for name in channel_names(axes) {
        for (i, axis) in axes.iter().enumerate() {
            if let Some(j) = axis.controller.channels().iter().position(|ch| ch.name == name) {
                add(Quantity::Channel(name), Some(i), Box::new(move |r| r.axes[i].control.channels[j]));
            }
        }
    }
    cols
}

/// The channel names of all axes, each once, in order of first appearance.
fn channel_names(axes: &[Axis]) -> Vec<&'static str> {
    let mut names: Vec<&'static str> = Vec::new();
    for ch in axes.iter().flat_map(|a| a.controller.channels()) {
        if !names.contains(&ch.name) {
            names.push(ch.name);
        }
    }
    names
}
