//! The memory traffic of a step: the bytes each [`Stage`]'s passes must move, each pass's arrays
//! read and written once at 4 bytes a value (a lower bound on what the memory system carries;
//! `benches/air_step.rs` sets it against a STREAM-triad bandwidth for the step's share of the
//! roofline). A model beside the step, not a count inside it: it reads the configuration and the
//! work counts the step reports (diffusion iterations, transport substeps); the projection's
//! multigrid hierarchy and its plain rows are the solver's own, so the solver counts its passes
//! itself (`Projection::last_traffic_bytes`).

use crate::chemistry::NS;
use crate::params::{Advection, Params};
use crate::step::{
    diffusion_ranges, face_ranges, scalars_in_flux_form, velocity_in_flux_form, Scratch, Stage,
    StepReport,
};
use airattack_core::Dims3;

/// Bytes each stage of the step that gave `r` had to move, indexed by [`Stage::index`]; `w` is
/// the step's work arrays, read right after it (for the projection's count).
pub fn stage_bytes(p: &Params, r: &StepReport, w: &Scratch) -> [u64; 9] {
    let mut b = [0u64; 9];
    for stage in Stage::ALL {
        b[stage.index()] = match stage {
            Stage::Forces => forces(p),
            // u, v, w and the fluid flags (1 byte) read, nu written; then nu read, three face
            // arrays written.
            Stage::EddyViscosity => bytes(p.dims, 3 + 1 + 1 + 3) + p.dims.len() as u64,
            Stage::DiffuseVelocity => diffuse_velocity(p, r.velocity_diffusion_iterations),
            Stage::AdvectVelocity => advect_velocity(p, r.velocity_substeps),
            Stage::Projection if p.projected() => w.projection().last_traffic_bytes(),
            Stage::Projection | Stage::FireSources => 0,
            Stage::DiffuseScalars => diffuse_scalars(p.dims, r.scalar_diffusion_iterations),
            Stage::AdvectScalars => advect_scalars(p, r.scalar_substeps),
            // Temperature read (the row scan; the few burning cells' gases are not counted).
            Stage::GasChemistry => bytes(p.dims, 1),
        };
    }
    b
}

/// Bytes the whole step had to move (the sum of [`stage_bytes`]).
pub fn step_bytes(p: &Params, r: &StepReport, w: &Scratch) -> u64 {
    stage_bytes(p, r, w).iter().sum()
}

/// `streams` arrays of the padded grid `d`, in bytes.
fn bytes(d: Dims3, streams: usize) -> u64 {
    (d.len() * 4 * streams) as u64
}

/// Velocity streams a back-trace reads (no v in 2-D).
fn velocity_streams(p: &Params) -> usize {
    if p.is_2d() {
        2
    } else {
        3
    }
}

/// Body forces: the buoyancy pass reads and writes w and reads theta (3); with vorticity
/// confinement, the confinement pass (7 arrays read, 7 written) and a force pass that also
/// reads and writes u and v and reads the three force arrays (10). The aircraft's few cells
/// are not counted.
fn forces(p: &Params) -> u64 {
    // The flux form's carrier: u, v, w read and copied.
    let carrier = if velocity_in_flux_form(p) {
        bytes(p.dims, 6)
    } else {
        0
    };
    carrier
        + if (p.config().vorticity_confinement_per_s as f32) > 0.0 {
            bytes(p.dims, 7 + 7) + bytes(p.dims, 10)
        } else {
            bytes(p.dims, 3)
        }
}

/// Each diffused component over `it` red-black iterations: per half-sweep the component and
/// its face viscosity read and the component written, the first reading the field for both.
fn diffuse_velocity(p: &Params, it: usize) -> u64 {
    if it == 0 {
        return 0;
    }
    let components = diffusion_ranges(p).iter().flatten().count() as u64;
    components * bytes(p.dims, 4 * 2 * it - 1)
}

/// One back-trace pass of `n` fields (the semi-Lagrangian forward pass; MacCormack adds its
/// correction, which also reads the forward results and their stencil bounds).
fn advect_group(p: &Params, n: usize) -> u64 {
    let (d, v) = (p.dims, velocity_streams(p));
    match p.config().advection.back_trace() {
        Advection::SemiLagrangian => bytes(d, v + 2 * n),
        Advection::MacCormack | Advection::FiniteVolume => {
            bytes(d, v + 4 * n) + bytes(d, v + 5 * n)
        }
    }
}

/// Each advected velocity component on its own: by the back-trace, or in flux form the speed
/// scan (u, v, w read) and per substep each component's pass (the carrier read, the component
/// read and written) and the boundary constraints (not counted: ghost faces only).
fn advect_velocity(p: &Params, substeps: usize) -> u64 {
    let components = face_ranges(p).iter().flatten().count() as u64;
    if velocity_in_flux_form(p) {
        let v = velocity_streams(p);
        return bytes(p.dims, 3) + substeps as u64 * components * bytes(p.dims, v + 2);
    }
    components * advect_group(p, 1)
}

/// The scalars' diffusion over `it` iterations: face coefficients (nu read, three face arrays
/// written; those read, the diagonal written: 8), the half-sweeps (each field's iterate read
/// and written and its right-hand side read, 3 a field, and the 4 coefficient arrays; the first
/// half-sweep reads the field for both, 2 a field), the flux form (iterate read, field read and
/// written, 3 coefficient arrays).
fn diffuse_scalars(d: Dims3, it: usize) -> u64 {
    if it == 0 {
        return 0;
    }
    let nf = 1 + NS;
    bytes(d, 8 + (3 * nf + 3) + it * 2 * (3 * nf + 4) - nf)
}

/// The scalars' advection: in flux form the speed scan (u, v, w read) and per substep the
/// velocity and every field read and written; by the back-trace temperature and the gases but
/// smoke in one group, smoke in another.
fn advect_scalars(p: &Params, substeps: usize) -> u64 {
    if scalars_in_flux_form(p) {
        let d = p.dims;
        bytes(d, 3) + substeps as u64 * bytes(d, velocity_streams(p) + 2 * (NS + 1))
    } else {
        advect_group(p, NS) + advect_group(p, 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::AirConfig;
    use crate::{step, Inputs, State};

    #[test]
    fn a_quiet_steps_traffic_is_the_sum_of_its_stages_and_counts_every_moving_stage() {
        let cfg = AirConfig {
            nx: 12,
            ny: 10,
            nz: 6,
            inflow_profile: crate::InflowProfile::Uniform,
            advection: Advection::MacCormack,
            vorticity_confinement_per_s: 0.5,
            ..AirConfig::default()
        };
        let p = Params::new(cfg, None).expect("valid config");
        let mut s = State::ambient(&p);
        let mut w = Scratch::new(&p);
        let inp = Inputs::calm(p.dims.horizontal());
        let r = step(&mut s, &p, &inp, &mut w, 1.0).expect("step");
        let b = stage_bytes(&p, &r, &w);
        assert_eq!(step_bytes(&p, &r, &w), b.iter().sum::<u64>());
        // A uniform inflow: no eddy viscosity, so both diffusions are skipped, and no fire.
        for stage in [
            Stage::DiffuseVelocity,
            Stage::DiffuseScalars,
            Stage::FireSources,
        ] {
            assert_eq!(b[stage.index()], 0, "{stage}");
        }
        let n = p.dims.len() as u64 * 4;
        // Confinement on: its pass (7 + 7) and the force pass (10).
        assert_eq!(b[Stage::Forces.index()], 24 * n);
        assert_eq!(b[Stage::GasChemistry.index()], n);
        // MacCormack on the three components, 3 velocity streams: (3 + 4) + (3 + 5) each.
        assert_eq!(b[Stage::AdvectVelocity.index()], 3 * 15 * n);
        assert!(b[Stage::Projection.index()] > 0);
        assert_eq!(
            b[Stage::AdvectScalars.index()],
            3 * n + r.scalar_substeps as u64 * (3 + 2 * (NS as u64 + 1)) * n
        );
    }
}
