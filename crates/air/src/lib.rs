//! The fire-scene air model of Liu, Liu & Tian, *Aerospace* 2024, section 3.2 (eqs 23-47):
//! a 3-D flow above the fire with buoyancy, vorticity confinement and aircraft forces, eddy
//! diffusion, semi-Lagrangian advection and a pressure projection; the hydrostatic standard
//! atmosphere; gases (O2, N2 + inert, CO2, CO, CH4, H2O, smoke) with stepwise combustion that
//! conserves every element; smoke and visibility.
//!
//! Shape (as every airattack physics crate): [`Params`] (validated once, immutable), [`State`]
//! (struct-of-arrays on the padded grid of `airattack_core::Dims3`), [`Inputs`] (the fire on the
//! ground and the aircraft forces, filled by the coupler), [`Scratch`] (work arrays) and
//! [`step()`], whose body follows the paper's Fig. 7.
//!
//! Where this model departs from the paper, and why (DESIGN.md 4.2):
//! - the pressure projection the paper drops is back (on by default; [`Formulation`] keeps
//!   the paper's version to show what it does: a resting atmosphere falls through the ground);
//! - buoyancy is g (1 - T_amb / T) against the ambient air at the same height, with potential
//!   temperature carried so rising air cools adiabatically ([`forces`]);
//! - velocities live on cell faces (a MAC grid), so the projection is exact ([`state`]);
//! - diffusion coefficients are eddy values (Smagorinsky, [`turbulence`]) and act on the
//!   departure from the ambient state, so an undisturbed inflow profile is a steady solution;
//! - MacCormack advection of the velocity is the default, the paper's plain back-trace an option,
//!   and a flux form on the staggered boxes ([`momentum`]) another, in which an aircraft's push
//!   keeps its impulse (MacCormack keeps about 0.77 of it over a 4-s step) ([`Advection`]);
//! - temperature and gases move in flux form ([`finite_volume`]) and diffuse in flux form, so
//!   gas amounts and heat are conserved exactly; the paper's back-trace loses or creates tens of
//!   percent of the fire's gas next to the ground ([`ScalarAdvection`] keeps it selectable);
//! - the missing reactions 33-35 are the standard ones, applied stepwise ([`chemistry`]);
//! - eq 38's heating toward k T is capped by the convective heat of the fuel burnt in the step
//!   ([`FireHeating`]), since eq 38 alone has no energy bound;
//! - the inflow may come from any direction, not only along +x: [`Params::set_inflow`] takes a
//!   speed and a meteorological direction (default 270 degrees, the paper's +x), the sides the
//!   ambient wind enters through take the profile of eq 46 and the others are open
//!   ([`boundary`]); it may change at run time for weather streams.
//!
//! Speed (the step runs thousands of times on 448 x 448 x 24 cells): every kernel works on
//! z-layers in parallel (rayon), rows as straight slices so that the inner loops vectorise;
//! temperature and the seven gases diffuse together in one in-place red-black pass with face
//! coefficients computed once per step ([`diffusion::diffuse_conservative_fields`]); flux-form
//! advection computes each row's face fluxes as lines ([`finite_volume::substep`]); the
//! projection's smoother and operator skip the couplings on rows where they are all 1. Results
//! are bit-identical for any thread count (no parallel float reductions of undefined order);
//! `benches/air_step.rs` measures cell-steps per second, the share of a STREAM-triad roofline
//! and the per-stage split.

pub mod advection;
pub mod atmosphere;
pub mod boundary;
pub mod chemistry;
pub mod diagnostics;
pub mod diffusion;
pub mod finite_volume;
pub mod forces;
pub mod grid;
pub mod inputs;
pub mod momentum;
pub mod params;
pub mod projection;
pub mod sampler;
pub mod sources;
pub mod state;
pub mod step;
pub mod traffic;
pub mod turbulence;
mod validate;

pub use atmosphere::{Atmosphere, InflowProfile};
pub use chemistry::{AirComposition, Chemistry, Species, NS};
pub use inputs::{CellForce, Inputs};
pub use params::{
    Advection, AirConfig, AirError, EddyViscosity, FireHeating, Formulation, InflowSides, Lateral,
    Params, ScalarAdvection,
};
pub use sampler::{sample, visibility_field, AirSample};
pub use state::{State, Totals};
pub use step::{
    step, step_observed, step_timed, Observer, Scratch, Stage, StageClock, StageTimes, StepReport,
};
pub use validate::validation_cases;
