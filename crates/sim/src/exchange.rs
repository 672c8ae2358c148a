//! The exchanges between the models (DESIGN.md 4.4): one-way functions, each reading one model's
//! world and writing the other's inputs.
//!
//! | from -> to | function | what |
//! |---|---|---|
//! | fire -> air | [`fire_to_air`] | burning cells' temperature and the fuel they consumed since the last air step |
//! | air -> fire | [`air_to_fire`] | the air model's wind near the ground, as the fire's 10-m wind |
//! | air -> aircraft | [`air_to_aircraft`] | a local snapshot of wind and density around the aircraft ([`LocalAir`]) |
//! | aircraft -> air | [`aircraft_to_air`] | the reaction of the aircraft's aerodynamic force, eq 29 |
//! | aircraft -> fire | [`aircraft_to_fire`] | the drop footprint as water on cells |

use crate::world::air_world::AirWorld;
use crate::world::fire_world::FireWorld;
use airattack_air as air;
use airattack_aircraft::footprint::Deposit;
use airattack_aircraft::wind::WindField;
use airattack_core::Dims3;
use airattack_fire::CellState;
use glam::DVec3;
use std::sync::Arc;

/// Fire -> air: the temperature of every cell of the air's window that burnt during the
/// interval and the fuel it consumed (`consumed_kg_m2`, accumulated over the fire steps since
/// the last air step).
pub fn fire_to_air(fire: &FireWorld, consumed_kg_m2: &[f32], a: &mut AirWorld) {
    let fd = fire.fuel.dims;
    let w = a.window;
    let inputs = &mut a.inputs;
    let ad = inputs.dims;
    inputs.fire_temperature_k.fill(0.0);
    inputs.fuel_consumed_kg_m2.fill(0.0);
    inputs.burning.fill(0);
    for j in 0..w.ny {
        for i in 0..w.nx {
            let k = fd.idx(w.i0 + i, w.j0 + j);
            let consumed = consumed_kg_m2[k];
            let burning = fire.state.state(k) == CellState::Burning;
            if burning || consumed > 0.0 {
                let ka = ad.idx(i, j);
                inputs.burning[ka] = 1;
                inputs.fire_temperature_k[ka] = if burning {
                    fire.state.temp_k[k]
                } else {
                    fire.params.t_flame_k
                };
                inputs.fuel_consumed_kg_m2[ka] = consumed;
            }
        }
    }
}

/// Air -> fire: the fuel-bed wind of each cell in the air's window, from the horizontal wind
/// at the centre of the lowest fluid cell above it (10 m above a flat floor for 20-m cells, the
/// 10-m wind the fire model's wind adjustment refers to) through [`FireWorld::set_wind_10m`]
/// (the wind adjustment, or a landscape's surface-fuel wind law). Cells outside the window keep
/// the prescribed wind: the undisturbed inflow.
pub fn air_to_fire(a: &AirWorld, fire: &mut FireWorld) {
    let d = a.params.dims;
    let fd = fire.fuel.dims;
    let w = a.window;
    for j in 0..d.ny {
        for i in 0..d.nx {
            let gk = a.params.geometry.ground_k[j * d.nx + i] as usize;
            let (u, v, _) = air::state::centre_velocity(&a.state, d, d.idx(i, j, gk));
            fire.set_wind_10m(fd.idx(w.i0 + i, w.j0 + j), u, v);
        }
    }
}

/// The air around an aircraft, copied at an air step: wind and density on a box of points,
/// sampled trilinearly (the aircraft crate's wind seam); a single point is a uniform field.
#[derive(Debug)]
pub struct LocalAir {
    /// Box origin: ENU of the first cell centre, m (z above sea level).
    origin: DVec3,
    cell_m: f64,
    n: [usize; 3],
    wind: Vec<[f32; 3]>,
    rho: Vec<f32>,
}

impl LocalAir {
    fn index(&self, p: DVec3) -> ([usize; 3], [f64; 3]) {
        let q = (p - self.origin) / self.cell_m;
        let mut i0 = [0usize; 3];
        let mut f = [0.0; 3];
        for a in 0..3 {
            let x = q[a].clamp(0.0, (self.n[a] - 1) as f64);
            i0[a] = (x.floor() as usize).min(self.n[a].saturating_sub(2));
            f[a] = if self.n[a] > 1 { x - i0[a] as f64 } else { 0.0 };
        }
        (i0, f)
    }

    fn interp<T: Copy, R: Default + std::ops::Add<Output = R>>(
        &self,
        p: DVec3,
        v: &[T],
        conv: impl Fn(T, f64) -> R,
    ) -> R {
        let (i0, f) = self.index(p);
        let mut acc = R::default();
        for c in 0..8 {
            let o = [c & 1, (c >> 1) & 1, (c >> 2) & 1];
            let w: f64 = (0..3)
                .map(|a| if o[a] == 1 { f[a] } else { 1.0 - f[a] })
                .product();
            let ii: Vec<usize> = (0..3).map(|a| (i0[a] + o[a]).min(self.n[a] - 1)).collect();
            acc = acc + conv(v[(ii[2] * self.n[1] + ii[1]) * self.n[0] + ii[0]], w);
        }
        acc
    }
}

impl WindField for LocalAir {
    fn wind_enu_mps(&self, pos: DVec3, _t_s: f64) -> DVec3 {
        self.interp(pos, &self.wind, |w, k| {
            DVec3::new(w[0] as f64, w[1] as f64, w[2] as f64) * k
        })
    }
    fn density_kgpm3(&self, pos: DVec3, _t_s: f64) -> Option<f64> {
        Some(self.interp(pos, &self.rho, |r, k| r as f64 * k))
    }
}

/// Air -> aircraft: the wind and density the aircraft flies in until the next air step.
///
/// The air model also carries the aircraft's own reaction force (eq 29): its rotor downwash or
/// wake is in the cells around it. Fed back as "wind", that would count the induced flow twice
/// (the rotor and wing models already include it) and push the aircraft down through its own
/// jet. So the aircraft reads the air from a ring of eight points two cells around its
/// position at its height, outside the cells its force went into: the ambient flow, the fire's
/// plume and its inflow, without its own wake. Density is read at its position (the wake does
/// not change the temperature).
pub fn air_to_aircraft(
    a: &AirWorld,
    fire_dims: airattack_core::Dims2,
    pos: DVec3,
) -> Arc<LocalAir> {
    let c = a.params.cell_m();
    let rel = a.local(pos);
    let r = 2.0 * c;
    let mut wind = [0.0f64; 3];
    for q in 0..8 {
        let th = q as f64 * std::f64::consts::FRAC_PI_4;
        let p = [rel[0] + r * th.cos(), rel[1] + r * th.sin(), rel[2]];
        let v = if a.inside(p, fire_dims) {
            air::sample(&a.state, &a.params, p).wind_mps
        } else {
            a.ambient_wind(p[2])
        };
        for (w, v) in wind.iter_mut().zip(v) {
            *w += v / 8.0;
        }
    }
    let rho = if a.inside(rel, fire_dims) {
        air::sample(&a.state, &a.params, rel).density_kg_m3
    } else {
        a.params.config().atmosphere.density_kg_m3(pos.z)
    };
    Arc::new(LocalAir {
        origin: pos,
        cell_m: c,
        n: [1, 1, 1],
        wind: vec![wind.map(|v| v as f32)],
        rho: vec![rho as f32],
    })
}

/// Aircraft -> air (eq 29): the reaction to the aircraft's aerodynamic and propulsive force,
/// `-force_enu_n`, applied over the coming air step of `dt_s` at the aircraft's position,
/// shared trilinearly among the surrounding cells. Outside the air's window the force is not
/// applied; its impulse is counted in `force_outside_ns`.
pub fn aircraft_to_air(
    a: &mut AirWorld,
    fire_dims: airattack_core::Dims2,
    pos: DVec3,
    force_enu_n: DVec3,
    dt_s: f64,
) {
    let rel = a.local(pos);
    if !a.inside(rel, fire_dims) {
        a.force_outside_ns += force_enu_n.length() * dt_s;
        return;
    }
    a.force_applied_ns += force_enu_n.length() * dt_s;
    let f = [
        (-force_enu_n.x) as f32,
        (-force_enu_n.y) as f32,
        (-force_enu_n.z) as f32,
    ];
    let dims: Dims3 = a.params.dims;
    let c = a.params.cell_m();
    a.inputs.add_point_force(dims, c, rel, f);
}

/// Aircraft -> fire: a drop footprint (cells `i + nx j` of the fire grid, kg/m^2) added to the
/// water waiting for the next fire step. Returns the kg put on the grid.
pub fn aircraft_to_fire(fire: &FireWorld, deposit: &Deposit, water_kg_m2: &mut [f32]) -> f64 {
    let d = fire.fuel.dims;
    let a2 = (fire.fuel.cell_m as f64).powi(2);
    let mut kg = 0.0;
    for &(c, w) in &deposit.cells {
        let (i, j) = (c % d.nx, c / d.nx);
        water_kg_m2[d.idx(i, j)] += w as f32;
        kg += w * a2;
    }
    kg
}
