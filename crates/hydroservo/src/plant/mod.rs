//! The plant: servo valves, cylinder chambers, friction, end stops, and the
//! two-link arm they drive.
//!
//! A plant is logic, its state a value: every model here is an immutable
//! parameter set with pure functions of the state. [`Plant`] is what the
//! simulator needs of one.

pub mod actuator;
pub mod arm;
pub mod cylinder;
pub mod friction;
pub mod kinds;
pub mod mount;
pub mod robot;
pub mod traits;
pub mod valve;

pub use kinds::AnyPlant;
pub use traits::{AxisLoad, AxisStates, Plant, PlantVisitor};
