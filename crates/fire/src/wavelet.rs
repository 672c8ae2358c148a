//! The arrival of a burning cell's wavelet at a point (the ellipse or radiation wavelet of
//! [`crate::spread_vector`] from the cell's virtual source), read from where the fire was when
//! the cell lit: shared by the front ([`crate::step`]) and the breach across gaps
//! ([`crate::breach`]).

use crate::fuel::FuelBed;
use crate::params::Params;
use crate::scratch::Scratch;
use crate::spread_vector::directional;
use crate::state::State;

/// When the wavelet of burning cell `n` (centre `centre_n`) reaches a point `dist` from its
/// virtual source at its current rate `ros` there (m/s), s.
///
/// The wavelet is the arrival-time field T(x) = |x - s| / R(e) of the virtual source s, and it
/// is read as a difference from where the fire is known to have been: at the cell's centre at
/// its ignition time (the time `step::ignite_from` anchored the source to), so T(x) - T(centre_n),
/// both at the cell's current rates (its wind, its temperature, `rate_factor` as `ros` has
/// it), is added
/// to the ignition time. In steady conditions this is the source's own `src_t + |x - s| / R`
/// (the anchor makes them equal). When the wind changes, reading the whole field from the
/// source would move the arrival by |x - s| (1/R_new - 1/R_old), amplified by the distance to
/// the source (hundreds of metres, tens of cells) instead of the one cell the front has left to
/// cross: a 20 % weaker wind 400 m from the source delayed the next cell by 200 s, longer than
/// the cell burns, and a crown front in the coupled air went out with fuel ahead of it. A cell
/// lit at the source itself (a point ignition or a spot fire: source time = ignition time) has
/// the source as its anchor.
#[allow(clippy::too_many_arguments)] // reason: one kernel over the step's borrowed parts
#[inline]
pub fn wavelet_arrival_s(
    s: &State,
    fuel: &FuelBed,
    p: &Params,
    sc: &Scratch,
    n: usize,
    centre_n: (f32, f32),
    dist: f32,
    ros: f32,
    rate_factor: f32,
) -> f32 {
    let (sx, sy, st) = (s.src_x_m[n], s.src_y_m[n], s.src_t_s[n]);
    let t_ig = s.ignited_s[n];
    if st >= t_ig {
        return st + dist / ros;
    }
    let (dx, dy) = (centre_n.0 - sx, centre_n.1 - sy);
    let dist_n = (dx * dx + dy * dy).sqrt();
    if dist_n <= 1e-3 {
        return t_ig + dist / ros;
    }
    let dir = directional(
        p,
        dx / dist_n,
        dy / dist_n,
        sc.wind(n),
        fuel.grad_x[n],
        fuel.grad_y[n],
    );
    let ros_n = sc.ros_coeff[n] * s.temp_k[n].powi(4) * dir.k * rate_factor;
    if ros_n <= 0.0 || !ros_n.is_finite() {
        return st + dist / ros;
    }
    t_ig + (dist / ros - dist_n / ros_n)
}
