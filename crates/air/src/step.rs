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
    /// Bytes the last step's passes had to move (each pass's arrays read and written once).
    pub traffic_bytes: u64,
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
            traffic_bytes: 0,
        }
    }

    /// The eddy viscosity of the last step at cell centres, m^2/s (padded layout).
    pub fn eddy_viscosity_m2_s(&self) -> &[f32] {
        &self.nu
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
    /// Advection substeps of the scalars.
    pub scalar_substeps: usize,
    /// Wall time of each phase of the step, s (names in [`PHASES`]).
    pub phase_s: [f64; 9],
    /// Bytes each phase's passes had to move (as `Scratch::traffic_bytes`, split by phase).
    pub phase_bytes: [u64; 9],
}

/// Advance the air by `dt` seconds.
pub fn step(
    s: &mut State,
    p: &Params,
    inp: &Inputs,
    w: &mut Scratch,
    dt: f64,
) -> Result<StepReport, AirError> {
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
    w.traffic_bytes = 0;
    let mut report = StepReport::default();
    let t_end = s.time_s + dt;
    let nonfinite = |field| AirError::NonFinite {
        field,
        time_s: t_end,
    };
    let mut clock = Laps::start();
    // 1. Velocity (forces use the previous step's temperature).
    s.apply_velocity_boundary(p);
    add_forces(s, p, inp, w, dt as f32); // eqs 25-30
    s.apply_velocity_boundary(p);
    clock.lap(&mut report, w, 0);
    eddy_viscosity(s, p, w); // the nu of eq 24 (Smagorinsky)
    clock.lap(&mut report, w, 1);
    diffuse_velocity(s, p, w, dt); // nu laplacian(u) of eq 24, Gauss-Seidel
    s.apply_velocity_boundary(p);
    clock.lap(&mut report, w, 2);
    // 2. The velocity's advection and projection, and beside them (rayon::join) the fire
    // sources and the scalar diffusion, which the paper's order puts after them: neither half
    // reads what the other writes (the velocity half takes u, v, w and psi; the scalar half
    // temperature, the gases and the eddy viscosity, and the diffusion reads no ghost value,
    // every edge face being closed), so the result is the same bits as in sequence, while the
    // compute-bound advection overlaps the memory-bound diffusion. The scalars' boundary
    // constraints need the new velocity: after both.
    let mut half = ScalarHalf::take(s, w);
    let (velocity, scalars) = rayon::join(
        || velocity_half(s, p, w, dt),
        || scalar_half(&mut half, p, inp, dt),
    );
    half.put_back(s, w);
    let (projection, vel_s, vel_bytes) = velocity.map_err(nonfinite)?;
    let (heat, scal_s, scal_bytes) = scalars;
    report.projection = projection;
    report.heat = heat; // eqs 36-38, wood combustion
    for (k, secs, b) in [
        (3, vel_s[0], vel_bytes[0]),
        (4, vel_s[1], vel_bytes[1]),
        (5, scal_s[0], scal_bytes[0]),
        (6, scal_s[1], scal_bytes[1]),
    ] {
        report.phase_s[k] = secs;
        report.phase_bytes[k] = b;
    }
    // The scalars' boundary constraint counts with their diffusion, as before the split.
    let t_bnd = std::time::Instant::now();
    s.apply_scalar_boundary(p);
    report.phase_s[6] += t_bnd.elapsed().as_secs_f64();
    w.traffic_bytes += scal_bytes[0] + scal_bytes[1];
    clock.skip(w);
    if !advect_scalars(s, p, w, dt, &mut report) {
        return Err(nonfinite("temperature or gas")); // -(u . grad) of eqs 31-32
    }
    clock.lap(&mut report, w, 7);
    let (q_gas, finite) = sources::gas_phase(s, p); // reactions 33-35, heat by eq 39
    w.traffic_bytes += bytes(p.dims, 1);
    if !finite {
        return Err(nonfinite("temperature"));
    }
    report.heat.gas_combustion_j = q_gas;
    s.apply_scalar_boundary(p);
    clock.lap(&mut report, w, 8);
    s.time_s = t_end;
    Ok(report)
}

/// Names of the phases timed in `StepReport::phase_s`, in step order.
pub const PHASES: [&str; 9] = [
    "forces",
    "eddy viscosity",
    "diffuse velocity",
    "advect velocity",
    "projection",
    "fire sources",
    "diffuse scalars",
    "advect scalars",
    "gas chemistry",
];

/// The clock and the traffic counter at the start of the current phase.
struct Laps(std::time::Instant, u64);

impl Laps {
    fn start() -> Self {
        Self(std::time::Instant::now(), 0)
    }

    /// Start the next phase now, the phases since the last lap being timed elsewhere.
    fn skip(&mut self, w: &Scratch) {
        self.0 = std::time::Instant::now();
        self.1 = w.traffic_bytes;
    }

    fn lap(&mut self, r: &mut StepReport, w: &Scratch, k: usize) {
        let now = std::time::Instant::now();
        r.phase_s[k] = (now - self.0).as_secs_f64();
        r.phase_bytes[k] = w.traffic_bytes - self.1;
        self.0 = now;
        self.1 = w.traffic_bytes;
    }
}

/// The velocity half of the step's second part: advection (-(u . grad) u of eq 24, back-trace)
/// and the projection (the pressure term of eq 23), each followed by the boundary constraints.
/// Returns the projection's report and, for the two phases, their wall times and bytes (also
/// added to `w.traffic_bytes`), or the name of the field that went non-finite.
#[allow(clippy::type_complexity)] // reason: a private helper's tuple of the two phases' figures.
fn velocity_half(
    s: &mut State,
    p: &Params,
    w: &mut Scratch,
    dt: f64,
) -> Result<(ProjectionReport, [f64; 2], [u64; 2]), &'static str> {
    let (t0, b0) = (std::time::Instant::now(), w.traffic_bytes);
    if !advect_velocity(s, p, w, dt) {
        return Err("velocity");
    }
    s.apply_velocity_boundary(p);
    let (t1, b1) = (std::time::Instant::now(), w.traffic_bytes);
    let mut report = ProjectionReport::default();
    if p.projected() {
        if !w.projection.matches(p) {
            // The inflow moved to other sides (`Params::set_inflow`): rebuild the operator.
            w.projection = Projection::new(p);
        }
        report = w.projection.project(s, p);
        w.traffic_bytes += w.projection.last_traffic_bytes();
        if !report.final_divergence.is_finite() {
            return Err("velocity");
        }
        s.apply_velocity_boundary(p);
    }
    let times = [(t1 - t0).as_secs_f64(), t1.elapsed().as_secs_f64()];
    Ok((report, times, [b1 - b0, w.traffic_bytes - b1]))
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

/// The scalar half: the fire's sources (eqs 36-38, wood combustion), then the scalar
/// diffusion (the kappa laplacian of eqs 31-32). Returns the heat added and the two phases'
/// wall times and bytes.
fn scalar_half(
    h: &mut ScalarHalf,
    p: &Params,
    inp: &Inputs,
    dt: f64,
) -> (HeatAdded, [f64; 2], [u64; 2]) {
    let t0 = std::time::Instant::now();
    let heat = sources::fire(&mut h.theta, &mut h.gas, p, inp, dt);
    let t1 = std::time::Instant::now();
    let b = diffuse_scalars(h, p, dt);
    let times = [(t1 - t0).as_secs_f64(), t1.elapsed().as_secs_f64()];
    (heat, times, [0, b])
}

fn eddy_viscosity(s: &State, p: &Params, w: &mut Scratch) {
    w.nu_max = crate::turbulence::eddy_viscosity(
        s,
        p,
        p.config().eddy_viscosity,
        &mut w.nu,
        &mut w.nu_layer_max,
    );
    crate::turbulence::at_faces(p, &w.nu, &mut w.nu_face);
    // u, v, w and the fluid flags (1 byte) read, nu written; then nu read, three face arrays
    // written.
    w.traffic_bytes += bytes(p.dims, 3 + 1 + 1 + 3) + p.dims.len() as u64;
}

/// Temperature and gases: flux form, or the velocity's scheme. The flux form keeps constant
/// fields constant only in a solenoidal velocity, so without the projection (the paper's
/// formulation) the scalars take the paper's back-trace too.
fn advect_scalars(
    s: &mut State,
    p: &Params,
    w: &mut Scratch,
    dt: f64,
    report: &mut StepReport,
) -> bool {
    if p.config().scalar_advection == ScalarAdvection::FiniteVolume && p.projected() {
        advect_scalars_fv(s, p, w, dt, report)
    } else {
        advect_scalars_sl(s, p, w, dt)
    }
}

fn bytes(d: Dims3, streams: usize) -> u64 {
    (d.len() * 4 * streams) as u64
}

fn add_forces(s: &mut State, p: &Params, inp: &Inputs, w: &mut Scratch, dt: f32) {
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
        w.traffic_bytes += bytes(d, 7 + 7);
        Some(out)
    } else {
        None
    };
    forces::add_body_forces(s, p, conf.as_ref(), dt); // eq 25 (+ eq 28's force)
    w.traffic_bytes += bytes(d, if conf.is_some() { 10 } else { 3 });
    if let Some(c) = conf {
        w.conf = c;
    }
    forces::add_cell_forces(s, p, &inp.forces, dt); // eq 29
}

/// The faces advection updates: all but those the boundary fixes (inflow sides, walls,
/// the ground).
fn face_ranges(p: &Params) -> [Option<Range3>; 3] {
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

fn diffuse_velocity(s: &mut State, p: &Params, w: &mut Scratch, dt: f64) {
    let d = p.dims;
    let scale = dt / (p.cell_m() * p.cell_m());
    let nnb = if p.is_2d() { 4 } else { 6 };
    let it = iterations(scale * w.nu_max as f64, nnb, 1e-2);
    if it == 0 {
        return;
    }
    let zero = vec![0.0f32; d.nz + 2];
    // Interior faces only: the open boundary faces are the projection's, the others fixed.
    let (nx, ny, nz) = (d.nx, d.ny, d.nz);
    let ranges = [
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
    ];
    let fields: [(&mut Vec<f32>, &[f32]); 3] = [
        (&mut s.u, &p.ambient.u_mps),
        (&mut s.v, &p.ambient.v_mps),
        (&mut s.w, &zero),
    ];
    for (a, ((f, bg), r)) in fields.into_iter().zip(ranges).enumerate() {
        if let Some(r) = r {
            let nu: &[f32] = &w.nu_face[a];
            diffuse(
                d,
                r,
                scale as f32,
                &[nu],
                !p.is_2d(),
                it,
                &[bg],
                &mut [f],
                &mut w.diff,
            );
            w.traffic_bytes += bytes(d, 4 * 2 * it - 1);
        }
    }
}

/// The scalar diffusion of `h`'s temperature and gases with its eddy viscosity; returns the
/// bytes its passes had to move.
fn diffuse_scalars(h: &mut ScalarHalf, p: &Params, dt: f64) -> u64 {
    let d = p.dims;
    // kappa_1 = kappa_2 = nu_t / Pr_t (eqs 31-32).
    let scale = dt / (p.cell_m() * p.cell_m() * p.config().turbulent_prandtl);
    let nnb = if p.is_2d() { 4 } else { 6 };
    // The flux-form result amplifies the iterate's error by up to 1 + n alpha: tighten for it.
    let amax = scale * h.nu_max as f64;
    let it = iterations(amax, nnb, 1e-2 / (1.0 + nnb as f64 * amax));
    if it == 0 {
        return 0;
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
    let nf = 1 + NS;
    // Face coefficients (nu read, three face arrays written; those read, the diagonal
    // written: 8), the half-sweeps (each field's iterate read and written and its right-hand
    // side read, 3 a field, the 4 coefficient arrays: the first half-sweep reads the field for
    // both, 2 a field), the flux form (iterate read, field read and written, 3 coefficient
    // arrays).
    bytes(d, 8 + (3 * nf + 3) + it * 2 * (3 * nf + 4) - nf)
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
    traffic: &mut u64,
) -> bool {
    let n = fields.len();
    let vstreams = if vel.has_v { 3 } else { 2 };
    let hats = hat[..n].iter_mut().map(|v| v.as_mut_slice()).collect();
    match scheme {
        Advection::SemiLagrangian => {
            let ok = semi_lagrangian(d, off, range, vel, s, fields, hats, None);
            *traffic += bytes(d, vstreams + 2 * n);
            for k in 0..n {
                std::mem::swap(&mut hat[k], &mut out[k]);
            }
            ok
        }
        Advection::MacCormack => {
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
            *traffic += bytes(d, vstreams + 4 * n) + bytes(d, vstreams + 5 * n);
            let outs = out[..n].iter_mut().map(|v| v.as_mut_slice()).collect();
            ok & maccormack(d, off, range, vel, s, fields, &hats, &b, outs)
        }
    }
}

fn advect_velocity(s: &mut State, p: &Params, w: &mut Scratch, dt: f64) -> bool {
    let d = p.dims;
    w.ensure(d, NS + 1);
    let scheme = p.config().advection;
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
                    &mut w.traffic_bytes,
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
    ok
}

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
            cfg.advection,
            CENTRE,
            r,
            vel,
            sc,
            &group,
            &mut w.hat[..n],
            &mut w.out[..n],
            &mut w.bounds,
            &mut w.traffic_bytes,
        );
        // Smoke at a fraction of the air velocity (the paper: 0.8).
        let fs = sc * cfg.smoke_advection_factor as f32;
        let (hat, out) = (&mut w.hat[n..n + 1], &mut w.out[n..n + 1]);
        ok &= advect_group(
            d,
            cfg.advection,
            CENTRE,
            r,
            vel,
            fs,
            &[&s.gas[smoke]],
            hat,
            out,
            &mut w.bounds,
            &mut w.traffic_bytes,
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
    w.traffic_bytes += bytes(d, 3);
    let n = crate::finite_volume::substeps(dt / p.cell_m(), vmax);
    report.scalar_substeps = n;
    let sub = (dt / p.cell_m() / n as f64) as f32;
    let mut factor = vec![1.0f32; NS + 1];
    factor[1 + Species::Smoke.index()] = p.config().smoke_advection_factor as f32;
    let mut ok = true;
    let vstreams = if p.is_2d() { 2 } else { 3 };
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
        w.traffic_bytes += bytes(d, vstreams + 2 * (NS + 1));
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
