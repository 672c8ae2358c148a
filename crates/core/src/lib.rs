//! Shared foundation of airattack: grid indexing with a ghost border, terrain height grids,
//! local ENU <-> WGS84 conversion, physical constants, the simulation clock and the
//! validation-case types every model crate reports through.
//!
//! Nothing here knows about fire, air or aircraft; those crates depend on this one and never on
//! each other (see ARCHITECTURE.md).

pub mod clock;
pub mod consts;
pub mod geo;
pub mod grid;
pub mod terrain;
pub mod units;
pub mod validate;

pub use grid::{Dims2, Dims3};
pub use terrain::Terrain;
