//! The model worlds: each physics model with its parameters, state, inputs and scratch, placed on
//! the scenario's domain. [`fire_world`] is the fire on the whole grid; [`air_world`] the air model
//! over its [`window`] of the fire grid.

pub mod air_world;
pub mod fire_world;
pub mod window;
