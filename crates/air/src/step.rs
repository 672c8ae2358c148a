//! One step of the air model in the paper's order (Fig. 7): velocity first - forces, diffusion,
//! advection, each followed by the boundary constraints - then the projection, then
//! temperature and gases in the new velocity field.
//!
//! The fire sources and the scalar diffusion run beside the velocity's advection and
//! projection (`rayon::join`): they read nothing those write and write nothing those read
//! (the diffusion reads no ghost value and no velocity; the scalars' boundary constraints, which
//! do read the velocity, wait for both), so the result is the paper's order bit for bit, and the
//! compute-bound back-trace overlaps the memory-bound relaxation (on the benchmark's grown plume
//! the step took 0.73-0.85 s instead of 0.90-0.96 s, alternated).
//!
//! The projection runs once per step, after advection (Stam 1999 projects before and after
//! advecting; projecting only at the end advects with the forced, not yet solenoidal velocity,
//! an O(dt^2) difference, and halves the solver's cost).
//!
//! The step is the algorithm only: each [`Stage`] runs inside an [`Observer`], a no-op for
//! [`step`]; [`step_timed`] records each stage's wall time. The bytes a stage moves are a model
//! of its passes in the `traffic` module, from the work counts in [`StepReport`].

use crate::advection::{maccormack, semi_lagrangian};
use crate::chemistry::{Species, NS};
use crate::diffusion::{diffuse, iterations};
use crate::forces;
use crate::grid::{Range3, Vel, CENTRE, U_FACE, V_FACE, W_FACE};
use crate::inputs::Inputs;
use crate::params::{Advection, AirError, Lateral, Params, ScalarAdvection};
use crate::projection::{Projection, ProjectionReport};
use crate::sources::{self, HeatAdded};
use crate::state::State;
use airattack_core::Dims3;

/// Work arrays of a step, reused from step to step.
#[derive(Clone, Debug)]
pub struct Scratch {
    projection: Projection,
    hat: Vec<Vec<f32>>,
    out: Vec<Vec<f32>>,
    bounds: Vec<Vec<f32>>,
    diff: Vec<Vec<f32>>,
    conf: [Vec<f32>; 3],
    mag: Vec<f32>,
    nu: Vec<f32>,
    nu_face: Vec<Vec<f32>>,
    nu_max: f32,
    nu_layer_max: Vec<f32>,
    face: [Vec<f32>; 4],
    /// The velocity the previous step's projection left, the flux form's carrier (empty for
    /// the back-trace).
    carrier: [Vec<f32>; 3],
}

impl Scratch {
    /// Work arrays for grids of `params`.
    pub fn new(params: &Params) -> Self {
        let d = params.dims;
        let conf = params.config().vorticity_confinement_per_s > 0.0;
        let z = || if conf { d.zeros() } else { Vec::new() };
        Self {
            projection: Projection::new(params),
            hat: Vec::new(),
            out: Vec::new(),
            bounds: Vec::new(),
            diff: Vec::new(),
            conf: [z(), z(), z()],
            mag: z(),
            nu: d.zeros(),
            nu_face: vec![d.zeros(), d.zeros(), d.zeros()],
            nu_max: 0.0,
            nu_layer_max: Vec::new(),
            face: Default::default(),
            carrier: Default::default(),
        }
    }

    /// The eddy viscosity of the last step at cell centres, m^2/s (padded layout).
    pub fn eddy_viscosity_m2_s(&self) -> &[f32] {
        &self.nu
    }

    /// The projection solver (for its own traffic count, read by the `traffic` module).
    pub(crate) fn projection(&self) -> &Projection {
        &self.projection
    }

    fn ensure(&mut self, d: Dims3, n: usize) {
        for v in [&mut self.hat, &mut self.out] {
            while v.len() < n {
                v.push(d.zeros());
            }
        }
    }
}

/// What a step did.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct StepReport {
    /// The projection (default if it did not run).
    pub projection: ProjectionReport,
    /// Heat added by each source.
    pub heat: HeatAdded,
    /// Net amount of each species that entered through the domain's boundaries, mol (flux-form
    /// scalar advection only; zero otherwise).
    pub boundary_inflow_mol: [f64; NS],
    /// Advection substeps of the scalars (flux form; zero for the back-trace).
    pub scalar_substeps: usize,
    /// Advection substeps of the velocity (flux form, `Advection::FiniteVolume`; zero for the
    /// back-trace).
    pub velocity_substeps: usize,
    /// Red-black iterations of the velocity's diffusion (each component the same; 0: skipped).
    pub velocity_diffusion_iterations: usize,
    /// Red-black iterations of the scalars' diffusion (0: skipped).
    pub scalar_diffusion_iterations: usize,
}

/// The stages of a step, in the paper's order (Fig. 7). Each boundary constraint belongs to
/// the stage it follows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Stage {
    /// Body forces (eqs 25-30, with the previous step's temperature).
    Forces,
    /// The eddy viscosity, the nu of eq 24 (Smagorinsky), at centres and faces.
    EddyViscosity,
    /// The velocity's diffusion, nu laplacian(u) of eq 24.
    DiffuseVelocity,
    /// The velocity's advection, -(u . grad) u of eq 24 (back-trace).
    AdvectVelocity,
    /// The pressure projection (the pressure term of eq 23).
    Projection,
    /// The fire's heat and gases (eqs 36-38, wood combustion).
    FireSources,
    /// The scalars' diffusion, the kappa laplacian of eqs 31-32.
    DiffuseScalars,
    /// The scalars' advection, -(u . grad) of eqs 31-32.
    AdvectScalars,
    /// Gas-phase reactions 33-35, their heat by eq 39.
    GasChemistry,
}

impl Stage {
    /// Every stage, in step order.
    pub const ALL: [Stage; 9] = [
        Stage::Forces,
        Stage::EddyViscosity,
        Stage::DiffuseVelocity,
        Stage::AdvectVelocity,
        Stage::Projection,
        Stage::FireSources,
        Stage::DiffuseScalars,
        Stage::AdvectScalars,
        Stage::GasChemistry,
    ];

    /// The stage's name, as the bench prints it.
    pub fn name(self) -> &'static str {
        match self {
            Stage::Forces => "forces",
            Stage::EddyViscosity => "eddy viscosity",
            Stage::DiffuseVelocity => "diffuse velocity",
            Stage::AdvectVelocity => "advect velocity",
            Stage::Projection => "projection",
            Stage::FireSources => "fire sources",
            Stage::DiffuseScalars => "diffuse scalars",
            Stage::AdvectScalars => "advect scalars",
            Stage::GasChemistry => "gas chemistry",
        }
    }

    /// The stage's place in [`Stage::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }
}

impl std::fmt::Display for Stage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Watches the stages of a step: [`step_observed`] runs each stage's work inside
/// [`Observer::stage`]. The two halves of the step that run side by side share it, hence `&self`
/// and `Sync`.
pub trait Observer: Sync {
    /// Run `work`, part of `stage` (a stage may come in more than one call), and return its
    /// result.
    fn stage<R>(&self, stage: Stage, work: impl FnOnce() -> R) -> R;
}

/// No observation: the stages run as plain calls ([`step`]).
impl Observer for () {
    #[inline(always)]
    fn stage<R>(&self, _: Stage, work: impl FnOnce() -> R) -> R {
        work()
    }
}

/// Wall time of each stage of a step, s, indexed by [`Stage`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StageTimes(pub [f64; 9]);

impl std::ops::Index<Stage> for StageTimes {
    type Output = f64;

    fn index(&self, stage: Stage) -> &f64 {
        &self.0[stage.index()]
    }
}

/// An [`Observer`] that adds up each stage's wall time.
#[derive(Debug, Default)]
pub struct StageClock(std::sync::Mutex<StageTimes>);

impl StageClock {
    /// The times added up so far.
    pub fn times(&self) -> StageTimes {
        *self.0.lock().unwrap_or_else(|e| e.into_inner())
    }
}

impl Observer for StageClock {
    fn stage<R>(&self, stage: Stage, work: impl FnOnce() -> R) -> R {
        let t = std::time::Instant::now();
        let r = work();
        let secs = t.elapsed().as_secs_f64();
        self.0.lock().unwrap_or_else(|e| e.into_inner()).0[stage.index()] += secs;
        r
    }
}

/// Advance the air by `dt` seconds.
pub fn step(
    s: &mut State,
    p: &Params,
    inp: &Inputs,
    w: &mut Scratch,
    dt: f64,
) -> Result<StepReport, AirError> {
    step_observed(s, p, inp, w, dt, &())
}

/// [`step`], also returning each stage's wall time (for the bench and the profile example).
pub fn step_timed(
    s: &mut State,
    p: &Params,
    inp: &Inputs,
    w: &mut Scratch,
    dt: f64,
) -> Result<(StepReport, StageTimes), AirError> {
    let clock = StageClock::default();
    let report = step_observed(s, p, inp, w, dt, &clock)?;
    Ok((report, clock.times()))
}

/// [`step`], each stage's work run inside `o`.
pub fn step_observed<O: Observer>(
    s: &mut State,
    p: &Params,
    inp: &Inputs,
    w: &mut Scratch,
    dt: f64,
    o: &O,
) -> Result<StepReport, AirError> {
    check_step(p, inp, dt)?;
    let t_end = s.time_s + dt;
    let nonfinite = |field| AirError::NonFinite {
        field,
        time_s: t_end,
    };
    let mut report = StepReport::default();
    // 1. The velocity: forces, eddy viscosity, diffusion.
    o.stage(Stage::Forces, || add_forces(s, p, inp, w, dt as f32));
    o.stage(Stage::EddyViscosity, || eddy_viscosity(s, p, w));
    report.velocity_diffusion_iterations =
        o.stage(Stage::DiffuseVelocity, || diffuse_velocity(s, p, w, dt));
    // 2. The velocity's advection and projection, and beside them (rayon::join) the fire
    // sources and the scalar diffusion, which the paper's order puts after them: neither half
    // reads what the other writes (the velocity half takes u, v, w and psi; the scalar half
    // temperature, the gases and the eddy viscosity, and the diffusion reads no ghost value,
    // every edge face being closed), so the result is the same bits as in sequence, while the
    // compute-bound advection overlaps the memory-bound diffusion.
    let mut half = ScalarHalf::take(s, w);
    let (velocity, scalars) = rayon::join(
        || velocity_half(s, p, w, dt, o),
        || scalar_half(&mut half, p, inp, dt, o),
    );
    half.put_back(s, w);
    (report.projection, report.velocity_substeps) = velocity.map_err(nonfinite)?;
    (report.heat, report.scalar_diffusion_iterations) = scalars;
    // The scalars' boundary constraint needs the new velocity: after both halves.
    o.stage(Stage::DiffuseScalars, || s.apply_scalar_boundary(p));
    // 3. Temperature and gases in the new velocity: advection, then the gas-phase reactions.
    if !o.stage(Stage::AdvectScalars, || {
        advect_scalars(s, p, w, dt, &mut report)
    }) {
        return Err(nonfinite("temperature or gas"));
    }
    report.heat.gas_combustion_j = o
        .stage(Stage::GasChemistry, || gas_chemistry(s, p))
        .ok_or_else(|| nonfinite("temperature"))?;
    s.time_s = t_end;
    Ok(report)
}

/// The step's arguments that a caller can get wrong.
fn check_step(p: &Params, inp: &Inputs, dt: f64) -> Result<(), AirError> {
    if !(dt.is_finite() && dt > 0.0 && dt <= 3600.0) {
        return Err(AirError::Config {
            field: "dt".into(),
            value: dt.to_string(),
            allowed: "a finite step in (0, 3600] s".into(),
        });
    }
    if inp.dims != p.dims.horizontal() {
        return Err(AirError::Config {
            field: "inputs.dims".into(),
            value: format!("{} x {}", inp.dims.nx, inp.dims.ny),
            allowed: format!("the air grid's {} x {}", p.dims.nx, p.dims.ny),
        });
    }
    Ok(())
}

/// The velocity half of the step's second part: advection and the projection. Returns the
/// projection's report and the velocity's advection substeps (flux form; 0 for the
/// back-trace), or the name of the field that went non-finite.
fn velocity_half<O: Observer>(
    s: &mut State,
    p: &Params,
    w: &mut Scratch,
    dt: f64,
    o: &O,
) -> Result<(ProjectionReport, usize), &'static str> {
    let (substeps, ok) = o.stage(Stage::AdvectVelocity, || advect_velocity(s, p, w, dt));
    if !ok {
        return Err("velocity");
    }
    o.stage(Stage::Projection, || project(s, p, w))
        .map(|r| (r, substeps))
}

/// What the scalar half of the step's second part takes out of the state and the work arrays
/// while the velocity half runs beside it (moved out and back, not copied).
struct ScalarHalf {
    theta: Vec<f32>,
    gas: [Vec<f32>; NS],
    nu: Vec<f32>,
    nu_max: f32,
    nu_layer_max: Vec<f32>,
    face: [Vec<f32>; 4],
    diff: Vec<Vec<f32>>,
}

impl ScalarHalf {
    fn take(s: &mut State, w: &mut Scratch) -> Self {
        use std::mem::take;
        Self {
            theta: take(&mut s.theta),
            gas: take(&mut s.gas),
            nu: take(&mut w.nu),
            nu_max: w.nu_max,
            nu_layer_max: take(&mut w.nu_layer_max),
            face: take(&mut w.face),
            diff: take(&mut w.diff),
        }
    }

    fn put_back(self, s: &mut State, w: &mut Scratch) {
        (s.theta, s.gas) = (self.theta, self.gas);
        (w.nu, w.nu_layer_max, w.face, w.diff) = (self.nu, self.nu_layer_max, self.face, self.diff);
    }
}

/// The scalar half: the fire's sources, then the scalar diffusion. Returns the heat added and
/// the diffusion's iterations.
fn scalar_half<O: Observer>(
    h: &mut ScalarHalf,
    p: &Params,
    inp: &Inputs,
    dt: f64,
    o: &O,
) -> (HeatAdded, usize) {
    let heat = o.stage(Stage::FireSources, || {
        sources::fire(&mut h.theta, &mut h.gas, p, inp, dt)
    });
    let iterations = o.stage(Stage::DiffuseScalars, || diffuse_scalars(h, p, dt));
    (heat, iterations)
}

/// The eddy viscosity at cell centres and faces, and its largest value.
fn eddy_viscosity(s: &State, p: &Params, w: &mut Scratch) {
    w.nu_max = crate::turbulence::eddy_viscosity(
        s,
        p,
        p.config().eddy_viscosity,
        &mut w.nu,
        &mut w.nu_layer_max,
    );
    crate::turbulence::at_faces(p, &w.nu, &mut w.nu_face);
}

/// The projection (if the formulation has one), then the velocity's boundary constraints.
/// Returns its report (default if it did not run), or the field that went non-finite.
fn project(s: &mut State, p: &Params, w: &mut Scratch) -> Result<ProjectionReport, &'static str> {
    if !p.projected() {
        return Ok(ProjectionReport::default());
    }
    if !w.projection.matches(p) {
        // The inflow moved to other sides (`Params::set_inflow`): rebuild the operator.
        w.projection = Projection::new(p);
    }
    let report = w.projection.project(s, p);
    if !report.final_divergence.is_finite() {
        return Err("velocity");
    }
    s.apply_velocity_boundary(p);
    Ok(report)
}

/// Temperature and gases: flux form, or the velocity's scheme. The flux form keeps constant
/// fields constant only in a solenoidal velocity, so without the projection (the paper's
/// formulation) the scalars take the paper's back-trace too. False on a non-finite value.
fn advect_scalars(
    s: &mut State,
    p: &Params,
    w: &mut Scratch,
    dt: f64,
    report: &mut StepReport,
) -> bool {
    if scalars_in_flux_form(p) {
        advect_scalars_fv(s, p, w, dt, report)
    } else {
        advect_scalars_sl(s, p, w, dt)
    }
}

/// Whether the velocity moves in flux form (`Advection::FiniteVolume` with the projection: the
/// flux form's carrier is the last projection's solenoidal velocity; without one, the paper's
/// formulation, whose resting air falls at g, the velocity takes MacCormack, as the scalars
/// take the back-trace).
pub(crate) fn velocity_in_flux_form(p: &Params) -> bool {
    p.config().advection == Advection::FiniteVolume && p.projected()
}

/// Whether the scalars move in flux form (else by the velocity's back-trace).
pub(crate) fn scalars_in_flux_form(p: &Params) -> bool {
    p.config().scalar_advection == ScalarAdvection::FiniteVolume && p.projected()
}

/// The gas-phase reactions, then the scalars' boundary constraints. Returns the heat of
/// combustion, J, or None on a non-finite temperature.
fn gas_chemistry(s: &mut State, p: &Params) -> Option<f64> {
    let (q_gas, finite) = sources::gas_phase(s, p); // reactions 33-35, heat by eq 39
    if !finite {
        return None;
    }
    s.apply_scalar_boundary(p);
    Some(q_gas)
}

/// The velocity's boundary constraints, the body forces (eq 25, eq 28's confinement force if
/// on, eq 29's aircraft forces), the constraints again.
fn add_forces(s: &mut State, p: &Params, inp: &Inputs, w: &mut Scratch, dt: f32) {
    s.apply_velocity_boundary(p);
    if velocity_in_flux_form(p) {
        // The flux form's carrier: the velocity before this step's forces (see
        // `advect_velocity_fv`).
        for (c, f) in w.carrier.iter_mut().zip([&s.u, &s.v, &s.w]) {
            c.resize(f.len(), 0.0);
            c.copy_from_slice(f);
        }
    }
    let d = p.dims;
    let eps = p.config().vorticity_confinement_per_s as f32;
    let conf = if eps > 0.0 {
        let mut out = std::mem::take(&mut w.conf);
        let mut mag = std::mem::take(&mut w.mag);
        for f in out.iter_mut().chain(std::iter::once(&mut mag)) {
            f.resize(d.len(), 0.0);
        }
        forces::confinement(s, p, eps, &mut out, &mut mag); // eqs 26-28
        w.mag = mag;
        Some(out)
    } else {
        None
    };
    forces::add_body_forces(s, p, conf.as_ref(), dt); // eq 25 (+ eq 28's force)
    if let Some(c) = conf {
        w.conf = c;
    }
    forces::add_cell_forces(s, p, &inp.forces, dt); // eq 29
    s.apply_velocity_boundary(p);
}

/// The faces advection updates: all but those the boundary fixes (inflow sides, walls,
/// the ground); None for a component not advected.
pub(crate) fn face_ranges(p: &Params) -> [Option<Range3>; 3] {
    let d = p.dims;
    let (nx, ny, nz) = (d.nx, d.ny, d.nz);
    let sides = p.inflow_sides();
    let u = Range3 {
        lo: [if sides.west { 2 } else { 1 }, 1, 1],
        hi: [if sides.east { nx } else { nx + 1 }, ny, nz],
    };
    let v = if p.is_2d() {
        None
    } else if p.y_walls() {
        (ny >= 2).then_some(Range3 {
            lo: [1, 2, 1],
            hi: [nx, ny, nz],
        })
    } else {
        debug_assert_eq!(p.config().lateral, Lateral::Open);
        Some(Range3 {
            lo: [1, if sides.south { 2 } else { 1 }, 1],
            hi: [nx, if sides.north { ny } else { ny + 1 }, nz],
        })
    };
    let w = Range3 {
        lo: [1, 1, 2],
        hi: [nx, ny, nz + 1],
    };
    [Some(u), v, Some(w)]
}

/// The faces the velocity's diffusion updates: interior faces only (the open boundary faces
/// are the projection's, the others fixed); None for a component not diffused.
pub(crate) fn diffusion_ranges(p: &Params) -> [Option<Range3>; 3] {
    let d = p.dims;
    let (nx, ny, nz) = (d.nx, d.ny, d.nz);
    [
        Some(Range3 {
            lo: [2, 1, 1],
            hi: [nx, ny, nz],
        }),
        (!p.is_2d() && ny >= 2).then_some(Range3 {
            lo: [1, 2, 1],
            hi: [nx, ny, nz],
        }),
        Some(Range3 {
            lo: [1, 1, 2],
            hi: [nx, ny, nz],
        }),
    ]
}

/// The velocity's eddy diffusion (red-black Gauss-Seidel, eq 24), then its boundary
/// constraints. Returns the iterations (0: the diffusion was negligible and skipped).
fn diffuse_velocity(s: &mut State, p: &Params, w: &mut Scratch, dt: f64) -> usize {
    let scale = dt / (p.cell_m() * p.cell_m());
    let nnb = if p.is_2d() { 4 } else { 6 };
    let it = iterations(scale * w.nu_max as f64, nnb, 1e-2);
    if it > 0 {
        diffuse_faces(s, p, w, scale as f32, it);
    }
    s.apply_velocity_boundary(p);
    it
}

/// `it` iterations of the velocity's diffusion with factor `scale` = dt / a^2.
fn diffuse_faces(s: &mut State, p: &Params, w: &mut Scratch, scale: f32, it: usize) {
    let d = p.dims;
    let zero = vec![0.0f32; d.nz + 2];
    let fields: [(&mut Vec<f32>, &[f32]); 3] = [
        (&mut s.u, &p.ambient.u_mps),
        (&mut s.v, &p.ambient.v_mps),
        (&mut s.w, &zero),
    ];
    for (a, ((f, bg), r)) in fields.into_iter().zip(diffusion_ranges(p)).enumerate() {
        if let Some(r) = r {
            let nu: &[f32] = &w.nu_face[a];
            diffuse(
                d,
                r,
                scale,
                &[nu],
                !p.is_2d(),
                it,
                &[bg],
                &mut [f],
                &mut w.diff,
            );
        }
    }
}

/// The scalar diffusion of `h`'s temperature and gases with its eddy viscosity; returns the
/// iterations (0: negligible and skipped).
fn diffuse_scalars(h: &mut ScalarHalf, p: &Params, dt: f64) -> usize {
    let d = p.dims;
    // kappa_1 = kappa_2 = nu_t / Pr_t (eqs 31-32).
    let scale = dt / (p.cell_m() * p.cell_m() * p.config().turbulent_prandtl);
    let nnb = if p.is_2d() { 4 } else { 6 };
    // The flux-form result amplifies the iterate's error by up to 1 + n alpha: tighten for it.
    let amax = scale * h.nu_max as f64;
    let it = iterations(amax, nnb, 1e-2 / (1.0 + nnb as f64 * amax));
    if it == 0 {
        return it;
    }
    let fluid = (!p.geometry.solid_cells.is_empty()).then_some(p.geometry.fluid.as_slice());
    let use_y = !p.is_2d();
    let lm = &h.nu_layer_max;
    let active: Vec<bool> = (0..d.nz + 2)
        .map(|k| {
            (k.saturating_sub(1)..=(k + 1).min(d.nz + 1))
                .any(|q| lm.get(q).is_none_or(|&m| m > 0.0))
        })
        .collect();
    crate::diffusion::face_coefficients(d, scale as f32, &h.nu, fluid, use_y, &mut h.face);
    let mut fields: Vec<&mut Vec<f32>> = vec![&mut h.theta];
    fields.extend(h.gas.iter_mut());
    let mut bg: Vec<&[f32]> = vec![&p.ambient.theta_k];
    bg.extend(p.ambient.gas_mol.iter().map(|g| g.as_slice()));
    crate::diffusion::diffuse_conservative_fields(
        d,
        &h.face,
        Some(&active),
        it,
        &bg,
        &mut fields,
        &mut h.diff,
    );
    it
}

/// Advect `fields` (all at stagger `off`) by `vel` with factor `s` = dt / a, results swapped
/// into the fields. Returns false on a non-finite value.
#[allow(clippy::too_many_arguments)] // reason: one call site per field group; a struct would only rename these.
fn advect_group(
    d: Dims3,
    scheme: Advection,
    off: [f32; 3],
    range: Range3,
    vel: Vel,
    s: f32,
    fields: &[&[f32]],
    hat: &mut [Vec<f32>],
    out: &mut [Vec<f32>],
    bounds: &mut Vec<Vec<f32>>,
) -> bool {
    let n = fields.len();
    let hats = hat[..n].iter_mut().map(|v| v.as_mut_slice()).collect();
    match scheme.back_trace() {
        Advection::SemiLagrangian => {
            let ok = semi_lagrangian(d, off, range, vel, s, fields, hats, None);
            for k in 0..n {
                std::mem::swap(&mut hat[k], &mut out[k]);
            }
            ok
        }
        Advection::MacCormack | Advection::FiniteVolume => {
            // The forward pass also records each result's stencil bounds (in `out`, then in
            // `bounds`), so the correction pass need not trace forward again.
            while bounds.len() < 2 * n {
                bounds.push(d.zeros());
            }
            let (lo, hi) = bounds.split_at_mut(n);
            let b = Some(
                lo.iter_mut()
                    .zip(hi.iter_mut())
                    .map(|(l, h)| (l.as_mut_slice(), h.as_mut_slice()))
                    .collect(),
            );
            let ok = semi_lagrangian(d, off, range, vel, s, fields, hats, b);
            let hats: Vec<&[f32]> = hat[..n].iter().map(|v| v.as_slice()).collect();
            let b: Vec<(&[f32], &[f32])> = lo
                .iter()
                .zip(hi.iter())
                .map(|(l, h)| (l.as_slice(), h.as_slice()))
                .collect();
            let outs = out[..n].iter_mut().map(|v| v.as_mut_slice()).collect();
            ok & maccormack(d, off, range, vel, s, fields, &hats, &b, outs)
        }
    }
}

/// The velocity's advection (eq 24's -(u . grad) u: the back-trace, or the flux form), then
/// its boundary constraints. Returns the flux form's substeps (0 for the back-trace) and false
/// on a non-finite value (the constraints then skipped).
fn advect_velocity(s: &mut State, p: &Params, w: &mut Scratch, dt: f64) -> (usize, bool) {
    if velocity_in_flux_form(p) {
        return advect_velocity_fv(s, p, w, dt);
    }
    (0, advect_velocity_sl(s, p, w, dt))
}

/// The velocity's back-trace (semi-Lagrangian or MacCormack), then its boundary constraints.
/// False on a non-finite value (the constraints then skipped).
fn advect_velocity_sl(s: &mut State, p: &Params, w: &mut Scratch, dt: f64) -> bool {
    let d = p.dims;
    w.ensure(d, NS + 1);
    let scheme = p.config().advection.back_trace();
    let sc = (dt / p.cell_m()) as f32;
    let ranges = face_ranges(p);
    let offs = [U_FACE, V_FACE, W_FACE];
    let mut ok = true;
    {
        let vel = Vel {
            u: &s.u,
            v: &s.v,
            w: &s.w,
            has_v: !p.is_2d(),
        };
        let srcs: [&[f32]; 3] = [&s.u, &s.v, &s.w];
        for a in 0..3 {
            if let Some(r) = ranges[a] {
                let (hat, out) = (&mut w.hat[a..a + 1], &mut w.out[a..a + 1]);
                ok &= advect_group(
                    d,
                    scheme,
                    offs[a],
                    r,
                    vel,
                    sc,
                    &[srcs[a]],
                    hat,
                    out,
                    &mut w.bounds,
                );
            }
        }
    }
    let comps = [&mut s.u, &mut s.v, &mut s.w];
    for (a, f) in comps.into_iter().enumerate() {
        if ranges[a].is_some() {
            std::mem::swap(f, &mut w.out[a]);
        }
    }
    if ok {
        s.apply_velocity_boundary(p);
    }
    ok
}

/// The velocity's flux-form advection ([`crate::momentum`]), in substeps of summed Courant
/// number below `finite_volume::COURANT_MAX`, the boundary constraints applied to the advected
/// field after each. Returns the substeps and false on a non-finite value.
///
/// The carrier is the velocity the previous step's projection left (kept by `add_forces`
/// before this step's forces), the advected field the velocity after the forces and the
/// diffusion: the carrier is solenoidal, so the flux form conserves each component's sum over
/// its boxes (the divergence term vanishes), where the forced velocity, not yet projected,
/// carries divergence (the forces' dt div f) whose term would take momentum out of a pushed
/// jet as it moves (measured: 0.82 of a push kept in a 6 m/s background instead of 0.99).
/// The forced velocity moves by the velocity of the step's start, as an explicit projection
/// method advects by u^n (Bridson 2015, ch. 2); the back-trace traces in the forced velocity.
/// Both split the step to first order in time.
fn advect_velocity_fv(s: &mut State, p: &Params, w: &mut Scratch, dt: f64) -> (usize, bool) {
    let d = p.dims;
    w.ensure(d, NS + 1);
    let carrier = &w.carrier;
    let m = |f: &[f32]| crate::grid::max_abs(f) as f64;
    let vmax = [
        m(&carrier[0]),
        if p.is_2d() { 0.0 } else { m(&carrier[1]) },
        m(&carrier[2]),
    ];
    let n =
        crate::finite_volume::substeps_at(dt / p.cell_m(), vmax, p.config().transport_courant_max);
    let sub = (dt / p.cell_m() / n as f64) as f32;
    let ranges = face_ranges(p);
    // The advected field moves between `out` and `hat`.
    let [o0, o1, o2, ..] = &mut w.out[..] else {
        unreachable!("ensure gave NS + 1 >= 3 arrays")
    };
    let [h0, h1, h2, ..] = &mut w.hat[..] else {
        unreachable!("ensure gave NS + 1 >= 3 arrays")
    };
    let (mut cur, mut next) = ([o0, o1, o2], [h0, h1, h2]);
    let mut ok = true;
    for i in 0..n {
        let vel = Vel {
            u: &carrier[0],
            v: &carrier[1],
            w: &carrier[2],
            has_v: !p.is_2d(),
        };
        let src: [&[f32]; 3] = if i == 0 {
            [&s.u, &s.v, &s.w]
        } else {
            [&cur[0][..], &cur[1][..], &cur[2][..]]
        };
        let [a, b, c] = &mut next;
        ok &= crate::momentum::substep(
            d,
            vel,
            sub,
            ranges,
            src,
            [&mut a[..], &mut b[..], &mut c[..]],
        );
        if !ok {
            return (n, false);
        }
        let [a, b, c] = &mut next;
        crate::boundary::velocity_fields(a, b, c, p);
        std::mem::swap(&mut cur, &mut next);
    }
    std::mem::swap(&mut s.u, cur[0]);
    std::mem::swap(&mut s.v, cur[1]);
    std::mem::swap(&mut s.w, cur[2]);
    (n, true)
}

/// The scalars' advection by the velocity's scheme (the paper's back-trace), smoke at its
/// fraction of the air velocity. False on a non-finite value.
fn advect_scalars_sl(s: &mut State, p: &Params, w: &mut Scratch, dt: f64) -> bool {
    let d = p.dims;
    w.ensure(d, NS + 1);
    let cfg = p.config();
    let sc = (dt / p.cell_m()) as f32;
    let r = Range3::interior(d);
    let smoke = Species::Smoke.index();
    let mut ok;
    {
        let vel = Vel {
            u: &s.u,
            v: &s.v,
            w: &s.w,
            has_v: !p.is_2d(),
        };
        // Temperature and the gases move with the air.
        let mut group: Vec<&[f32]> = vec![&s.theta];
        for (k, g) in s.gas.iter().enumerate() {
            if k != smoke {
                group.push(g);
            }
        }
        let n = group.len();
        ok = advect_group(
            d,
            cfg.advection.back_trace(),
            CENTRE,
            r,
            vel,
            sc,
            &group,
            &mut w.hat[..n],
            &mut w.out[..n],
            &mut w.bounds,
        );
        // Smoke at a fraction of the air velocity (the paper: 0.8).
        let fs = sc * cfg.smoke_advection_factor as f32;
        let (hat, out) = (&mut w.hat[n..n + 1], &mut w.out[n..n + 1]);
        ok &= advect_group(
            d,
            cfg.advection.back_trace(),
            CENTRE,
            r,
            vel,
            fs,
            &[&s.gas[smoke]],
            hat,
            out,
            &mut w.bounds,
        );
    }
    std::mem::swap(&mut s.theta, &mut w.out[0]);
    let mut slot = 1;
    for k in 0..NS {
        if k != smoke {
            std::mem::swap(&mut s.gas[k], &mut w.out[slot]);
            slot += 1;
        }
    }
    std::mem::swap(&mut s.gas[smoke], &mut w.out[slot]);
    ok
}

/// Flux-form advection of temperature and gases (smoke at its fraction of the air velocity).
fn advect_scalars_fv(
    s: &mut State,
    p: &Params,
    w: &mut Scratch,
    dt: f64,
    report: &mut StepReport,
) -> bool {
    let d = p.dims;
    w.ensure(d, NS + 1);
    let vmax = max_speeds(s, p);
    let n =
        crate::finite_volume::substeps_at(dt / p.cell_m(), vmax, p.config().transport_courant_max);
    report.scalar_substeps = n;
    let sub = (dt / p.cell_m() / n as f64) as f32;
    let mut factor = vec![1.0f32; NS + 1];
    factor[1 + Species::Smoke.index()] = p.config().smoke_advection_factor as f32;
    let mut ok = true;
    for i in 0..n {
        {
            let vel = Vel {
                u: &s.u,
                v: &s.v,
                w: &s.w,
                has_v: !p.is_2d(),
            };
            let mut src: Vec<&[f32]> = vec![&s.theta];
            src.extend(s.gas.iter().map(|g| g.as_slice()));
            let dst = w.out[..NS + 1]
                .iter_mut()
                .map(|v| v.as_mut_slice())
                .collect();
            let (inflow, fin) = crate::finite_volume::substep(d, vel, sub, &factor, &src, dst);
            ok &= fin;
            for k in 0..NS {
                report.boundary_inflow_mol[k] += inflow[k + 1];
            }
        }
        std::mem::swap(&mut s.theta, &mut w.out[0]);
        for k in 0..NS {
            std::mem::swap(&mut s.gas[k], &mut w.out[k + 1]);
        }
        // The next substep reads the ghosts; after the last one the chemistry, which reads no
        // ghost, comes first, and the step's last boundary constraint sets them all.
        if i + 1 < n {
            s.apply_scalar_boundary(p);
        }
    }
    ok
}

/// Largest |u|, |v|, |w| on any face (a max is exact and order-independent).
fn max_speeds(s: &State, p: &Params) -> [f64; 3] {
    let m = |f: &[f32]| crate::grid::max_abs(f) as f64;
    [m(&s.u), if p.is_2d() { 0.0 } else { m(&s.v) }, m(&s.w)]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::AirConfig;
    use std::sync::Mutex;

    /// Records the order in which stages start.
    #[derive(Default)]
    struct Seen(Mutex<Vec<Stage>>);

    impl Observer for Seen {
        fn stage<R>(&self, stage: Stage, work: impl FnOnce() -> R) -> R {
            self.0.lock().expect("not poisoned").push(stage);
            work()
        }
    }

    fn burning() -> (Params, Inputs) {
        let cfg = AirConfig {
            nx: 16,
            ny: 12,
            nz: 8,
            inflow_speed_mps: 4.0,
            ..AirConfig::default()
        };
        let p = Params::new(cfg, None).expect("valid config");
        let mut inp = Inputs::calm(p.dims.horizontal());
        for j in 4..8 {
            let g = inp.dims.idx(4, j);
            inp.burning[g] = 1;
            inp.fire_temperature_k[g] = 1100.0;
            inp.fuel_consumed_kg_m2[g] = 0.02;
        }
        (p, inp)
    }

    #[test]
    fn observed_and_timed_steps_give_the_plain_steps_bits_and_see_every_stage() {
        let (p, inp) = burning();
        let (mut a, mut b, mut c) = (State::ambient(&p), State::ambient(&p), State::ambient(&p));
        let (mut wa, mut wb, mut wc) = (Scratch::new(&p), Scratch::new(&p), Scratch::new(&p));
        let mut total = StageTimes::default();
        for _ in 0..4 {
            let ra = step(&mut a, &p, &inp, &mut wa, 1.0).expect("step");
            let (rb, times) = step_timed(&mut b, &p, &inp, &mut wb, 1.0).expect("step");
            let seen = Seen::default();
            let rc = step_observed(&mut c, &p, &inp, &mut wc, 1.0, &seen).expect("step");
            assert_eq!(ra, rb);
            assert_eq!(ra, rc);
            let seen = seen.0.into_inner().expect("not poisoned");
            for stage in Stage::ALL {
                assert!(seen.contains(&stage), "{stage} not observed");
            }
            // The stages of the velocity come first, the scalars' advection and chemistry last.
            assert_eq!(seen[..3], Stage::ALL[..3]);
            assert_eq!(seen[seen.len() - 2..], Stage::ALL[7..]);
            for (t, x) in total.0.iter_mut().zip(times.0) {
                assert!(x >= 0.0);
                *t += x;
            }
        }
        for (x, y) in [(&a, &b), (&a, &c)] {
            for (f, g) in [(&x.u, &y.u), (&x.w, &y.w), (&x.theta, &y.theta)] {
                assert!(f.iter().zip(g).all(|(p, q)| p.to_bits() == q.to_bits()));
            }
        }
        assert!(total[Stage::Projection] > 0.0 && total[Stage::AdvectVelocity] > 0.0);
    }

    #[test]
    fn stage_names_are_distinct_and_all_lists_each_stage_at_its_index() {
        for (k, stage) in Stage::ALL.iter().enumerate() {
            assert_eq!(stage.index(), k);
            assert_eq!(stage.to_string(), stage.name());
        }
        let mut names: Vec<&str> = Stage::ALL.iter().map(|s| s.name()).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), Stage::ALL.len());
    }
}
