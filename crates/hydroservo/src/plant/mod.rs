//! The plant: servo valves, cylinder chambers, friction, end stops (the
//! hydraulic axes), the supply they draw from, and the mechanism they move
//! (a mass per axis, the two-link arm, a three-link arm), put together by
//! [`assembly`].
//!
//! A plant is logic, its state a value: every model here is an immutable
//! parameter set with pure functions of the state. [`Plant`] is what the
//! simulator needs of one.

pub mod accumulator;
pub mod actuator;
pub mod arm;
pub mod assembly;
pub mod cylinder;
pub mod friction;
pub mod kinds;
pub mod masses;
pub mod mechanism;
pub mod mount;
pub mod supply;
pub mod three_link;
pub mod traits;
pub mod two_link;
pub mod valve;

pub use kinds::AnyPlant;
pub use traits::{AxisLoad, AxisStart, AxisStates, Plant, PlantVisitor};
