//! Exact ray casting of the boolean tree: each primitive gives its ray intervals, each
//! boolean node combines its children's. (Being built; see `interval`.)

pub mod interval;

pub use interval::{Crossing, Interval, Intervals, Ray};
