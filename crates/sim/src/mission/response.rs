//! What an aircraft felt of the fire's air and how its controls answered, per sortie
//! ([`SortieResponse`]): the paper's section 5.4 asks how the helicopter copes with the plume;
//! this is the answer, one record per drop mission, from leaving the water source to landing
//! back there (the phases `Approach`, `Line` and `Return`).
//!
//! The vertical wind is the one the flight dynamics used (`Flight::wind` at the CG: with the
//! air model, the ring-averaged local wind of `exchange::air_to_aircraft`, refreshed each air
//! step); the collective is the control the autopilot set; the temperature and the visibility
//! are the air model's at the CG ([`airattack_air::sample`]; the undisturbed ambient outside
//! the air's window). Each is read every aircraft tick.

use airattack_aircraft::flight::Flight;
use airattack_aircraft::model::Controls;
use airattack_aircraft::trim::{trim_helicopter, TrimTarget};
use airattack_aircraft::wind::Wind;
use glam::DVec3;
use serde::Serialize;
use std::collections::VecDeque;

/// Window over which the change of the vertical wind felt is measured, s.
pub const GUST_WINDOW_S: f64 = 1.0;
/// Visibility below which the aircraft counts as flying in smoke, m.
pub const SMOKE_VISIBILITY_M: f64 = 1000.0;

/// The air at the aircraft that only the air model knows (None without it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AirAtAircraft {
    /// Air temperature, K.
    pub temperature_k: f64,
    /// Visibility in smoke, m.
    pub visibility_m: f64,
}

/// One sortie's response to the air it flew through.
#[derive(Clone, Debug, Serialize)]
pub struct SortieResponse {
    /// When the aircraft left the water source (the drop was planned), s.
    pub left_source_s: f64,
    /// When it was back at the source (hovering there to refill), s; None if still out.
    pub back_s: Option<f64>,
    /// Largest |vertical wind| felt, m/s.
    pub max_abs_vertical_wind_mps: f64,
    /// Strongest updraft felt (largest vertical wind, signed), m/s.
    pub max_vertical_wind_mps: f64,
    /// Strongest downdraft felt (smallest vertical wind, signed), m/s.
    pub min_vertical_wind_mps: f64,
    /// Largest change of the vertical wind felt over [`GUST_WINDOW_S`], m/s.
    pub max_vertical_wind_change_mps: f64,
    /// The window of that change, s.
    pub vertical_wind_change_window_s: f64,
    /// Collective pitch at 0.75 R, smallest over the sortie while airborne (off its gear: the
    /// flat pitch it stands at before lift-off is not counted), deg (None: no collective, an
    /// airtanker).
    pub collective_min_deg: Option<f64>,
    /// Collective pitch, largest over the sortie, deg.
    pub collective_max_deg: Option<f64>,
    /// Collective excursion, max - min over the sortie, deg.
    pub collective_range_deg: Option<f64>,
    /// Hover-trim collective at the sortie's start: the aircraft's mass, position, heading and
    /// the wind it felt as it left, deg.
    pub collective_trim_deg: Option<f64>,
    /// Largest |collective - that trim| over the sortie, deg.
    pub collective_max_from_trim_deg: Option<f64>,
    /// Highest air temperature met, K (None without the air model).
    pub max_air_temperature_k: Option<f64>,
    /// Lowest visibility met, m (None without the air model).
    pub min_visibility_m: Option<f64>,
    /// Time flown in visibility below [`SMOKE_VISIBILITY_M`], s (None without the air model).
    pub time_in_smoke_s: Option<f64>,
    /// Vertical winds felt over the last [`GUST_WINDOW_S`]: (time, w).
    #[serde(skip)]
    recent: VecDeque<(f64, f64)>,
}

/// The collective of a helicopter's controls, rad.
fn collective_rad(c: &Controls) -> Option<f64> {
    match c {
        Controls::Helicopter(h) => Some(h.collective_rad),
        Controls::FixedWing(_) => None,
    }
}

/// Heights tried for the hover trim, m from the aircraft's: the trim's Newton solver misses at
/// some heights (a loaded UH-60A at 1800 m, measured, where 1500 and 1900 m converge), and the
/// hover collective changes by about 0.1 deg per 100 m (12.62 deg at 1500 m, 13.01 at 1900 m
/// with a full tank), so the nearest height that converges within 200 m stands for it (at most
/// about 0.2 deg off).
const TRIM_HEIGHTS_M: [f64; 11] = [
    0.0, 10.0, -10.0, 25.0, -25.0, 50.0, -50.0, 100.0, -100.0, 200.0, -200.0,
];

/// Hover-trim collective of `f`'s helicopter as it stands (mass, position and heading; still
/// air, so that the reference is the same whatever wind it waits in), rad; None for a fixed
/// wing or if the trim converges at none of [`TRIM_HEIGHTS_M`].
fn hover_trim_collective_rad(f: &Flight) -> Option<f64> {
    collective_rad(&f.state.controls)?;
    let s = &f.state;
    let pos = s.dy.body.pos_enu_m;
    TRIM_HEIGHTS_M.iter().find_map(|&dz| {
        let at = pos + DVec3::new(0.0, 0.0, dz);
        let target = TrimTarget::hover(at, s.euler().heading_rad, DVec3::ZERO, s.tank.water_kg);
        let trimmed = trim_helicopter(&f.params, &target, &Wind::Calm).ok()?;
        collective_rad(&trimmed.controls)
    })
}

impl SortieResponse {
    /// A sortie leaving at `t_s`, with `f` as it stands at the source.
    pub fn start(f: &Flight, t_s: f64) -> Self {
        Self {
            left_source_s: t_s,
            back_s: None,
            max_abs_vertical_wind_mps: 0.0,
            max_vertical_wind_mps: f64::NEG_INFINITY,
            min_vertical_wind_mps: f64::INFINITY,
            max_vertical_wind_change_mps: 0.0,
            vertical_wind_change_window_s: GUST_WINDOW_S,
            collective_min_deg: None,
            collective_max_deg: None,
            collective_range_deg: None,
            collective_trim_deg: hover_trim_collective_rad(f).map(f64::to_degrees),
            collective_max_from_trim_deg: None,
            max_air_temperature_k: None,
            min_visibility_m: None,
            time_in_smoke_s: None,
            recent: VecDeque::new(),
        }
    }

    /// Take in one aircraft tick of `dt_s`: the wind `f` flies in at its CG, its collective
    /// if `airborne`, and the air model's temperature and visibility there (`air`, None
    /// without the model).
    pub fn observe(&mut self, f: &Flight, airborne: bool, air: Option<AirAtAircraft>, dt_s: f64) {
        let s = &f.state;
        let t = s.t_s;
        let w = f.wind.at(s.dy.body.pos_enu_m, t).z;
        self.max_abs_vertical_wind_mps = self.max_abs_vertical_wind_mps.max(w.abs());
        self.max_vertical_wind_mps = self.max_vertical_wind_mps.max(w);
        self.min_vertical_wind_mps = self.min_vertical_wind_mps.min(w);
        while self
            .recent
            .front()
            .is_some_and(|&(t0, _)| t - t0 > GUST_WINDOW_S + 1e-9)
        {
            self.recent.pop_front();
        }
        for &(_, w0) in &self.recent {
            self.max_vertical_wind_change_mps =
                self.max_vertical_wind_change_mps.max((w - w0).abs());
        }
        // Only the window's extremes matter for the change: keep the deque short by dropping
        // samples equal to the last one (the air's wind is piecewise constant in time).
        if self.recent.back().is_none_or(|&(_, wl)| wl != w) {
            self.recent.push_back((t, w));
        } else if let Some(b) = self.recent.back_mut() {
            b.0 = t;
        }
        if let Some(c) = collective_rad(&s.controls)
            .filter(|_| airborne)
            .map(f64::to_degrees)
        {
            let lo = self.collective_min_deg.map_or(c, |v| v.min(c));
            let hi = self.collective_max_deg.map_or(c, |v| v.max(c));
            self.collective_min_deg = Some(lo);
            self.collective_max_deg = Some(hi);
            self.collective_range_deg = Some(hi - lo);
            if let Some(trim) = self.collective_trim_deg {
                let dev = (c - trim).abs();
                self.collective_max_from_trim_deg = Some(
                    self.collective_max_from_trim_deg
                        .map_or(dev, |v| v.max(dev)),
                );
            }
        }
        if let Some(a) = air {
            self.max_air_temperature_k = Some(
                self.max_air_temperature_k
                    .map_or(a.temperature_k, |v| v.max(a.temperature_k)),
            );
            self.min_visibility_m = Some(
                self.min_visibility_m
                    .map_or(a.visibility_m, |v| v.min(a.visibility_m)),
            );
            let smoky = if a.visibility_m < SMOKE_VISIBILITY_M {
                dt_s
            } else {
                0.0
            };
            self.time_in_smoke_s = Some(self.time_in_smoke_s.unwrap_or(0.0) + smoky);
        }
    }

    /// The sortie ended at `t_s` (back at the source).
    pub fn finish(&mut self, t_s: f64) {
        self.back_s = Some(t_s);
        self.recent.clear();
    }

    /// True once at least one tick was observed (the signed extremes are then finite).
    pub fn observed(&self) -> bool {
        self.max_vertical_wind_mps.is_finite()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use airattack_aircraft::ground::Ground;
    use airattack_aircraft::model::Params as AcParams;
    use airattack_aircraft::plan::{Plan, Waypoint};
    use airattack_aircraft::wind::{Wind, WindField};
    use std::sync::Arc;

    /// A prescribed updraft: `w_mps` up inside |x - 400 m| < 60 m, still air elsewhere.
    #[derive(Debug)]
    struct Column {
        w_mps: f64,
    }

    impl WindField for Column {
        fn wind_enu_mps(&self, p: DVec3, _t_s: f64) -> DVec3 {
            DVec3::new(0.0, 0.0, if in_column(p) { self.w_mps } else { 0.0 })
        }
    }

    fn in_column(p: DVec3) -> bool {
        (p.x - 400.0).abs() < 60.0
    }

    /// A loaded helicopter trimmed in a hover at 100 m, flying east along y = 0 at 10 m/s
    /// through `w_mps` of updraft 340-460 m out; every tick observed (with smoke of 500 m
    /// visibility and 400 K inside the column). Returns the record and the time spent in the
    /// column, counted from the positions.
    fn fly(w_mps: f64) -> (SortieResponse, f64) {
        let p = AcParams::helicopter();
        let start = DVec3::new(0.0, 0.0, 100.0);
        let water = p.tank.capacity_kg;
        let hover = TrimTarget::hover(start, std::f64::consts::FRAC_PI_2, DVec3::ZERO, water);
        let s = trim_helicopter(&p, &hover, &Wind::Calm).unwrap();
        let plan = Plan {
            waypoints: vec![Waypoint {
                pos_enu_m: [800.0, 0.0, 100.0],
                speed_mps: 10.0,
                drop: false,
            }],
        };
        let wind = Wind::Field(Arc::new(Column { w_mps }));
        let dt = crate::schedule::AIRCRAFT_DT_S;
        let ground = Ground::Flat { height_m: 0.0 };
        let mut f = Flight::new(p, s, plan, wind, ground, dt).unwrap();
        let mut r = SortieResponse::start(&f, 0.0);
        let mut inside_s = 0.0;
        for _ in 0..(110.0 / dt) as usize {
            f.step().unwrap();
            let smoky = in_column(f.state.dy.body.pos_enu_m);
            inside_s += if smoky { dt } else { 0.0 };
            let air = AirAtAircraft {
                temperature_k: if smoky { 400.0 } else { 288.0 },
                visibility_m: if smoky { 500.0 } else { 1e5 },
            };
            r.observe(&f, true, Some(air), dt);
        }
        r.finish(f.state.t_s);
        assert!(f.state.dy.body.pos_enu_m.x > 600.0, "it flew through");
        (r, inside_s)
    }

    #[test]
    fn the_hover_trim_reference_exists_where_the_solver_alone_misses() {
        let p = AcParams::helicopter();
        let water = p.tank.capacity_kg;
        let mut found = 0;
        for z in [1750.0, 1800.0, 1850.0, 1900.0] {
            let ground = Ground::Flat { height_m: z - 10.0 };
            let s = airattack_aircraft::model::State::on_ground(&p, 0.0, 0.0, 0.0, water, &ground)
                .unwrap();
            let plan = Plan {
                waypoints: vec![Waypoint {
                    pos_enu_m: [0.0, 0.0, z],
                    speed_mps: 0.0,
                    drop: false,
                }],
            };
            let f = Flight::new(p.clone(), s, plan, Wind::Calm, ground, 0.01).unwrap();
            let c = hover_trim_collective_rad(&f).map(f64::to_degrees);
            println!("{z} m: {c:?}");
            // A loaded UH-60A's hover collective there: 12.6-13.0 deg between 1500 and 1900 m.
            assert!(c.is_some_and(|c| (12.4..13.4).contains(&c)), "{z} m: {c:?}");
            found += 1;
        }
        assert_eq!(found, 4);
    }

    #[test]
    fn a_sortie_through_a_prescribed_updraft_reports_it_and_the_collective_answer() {
        let (calm, _) = fly(0.0);
        let (r, inside_s) = fly(3.0);
        println!("{r:?}, {inside_s:.2} s in the column; calm: {calm:?}");
        assert!(r.observed() && r.back_s.is_some());
        // The updraft felt is the prescribed one (the CG crosses the column).
        assert!((r.max_vertical_wind_mps - 3.0).abs() < 1e-9, "{r:?}");
        assert!((r.max_abs_vertical_wind_mps - 3.0).abs() < 1e-9);
        assert!(r.min_vertical_wind_mps.abs() < 1e-9, "no downdraft");
        // The column's edge is a 3 m/s step within a second.
        assert!((r.max_vertical_wind_change_mps - 3.0).abs() < 1e-9);
        assert_eq!(calm.max_abs_vertical_wind_mps, 0.0);
        assert_eq!(calm.max_vertical_wind_change_mps, 0.0);
        // The column takes about 12 s to cross at 10 m/s; the smoke time is that time.
        assert!(
            (8.0..16.0).contains(&inside_s),
            "{inside_s} s in the column"
        );
        let smoke = r.time_in_smoke_s.unwrap();
        assert!(
            (smoke - inside_s).abs() < 1e-6,
            "{smoke} against {inside_s}"
        );
        assert_eq!(r.max_air_temperature_k, Some(400.0));
        assert_eq!(r.min_visibility_m, Some(500.0));
        // The autopilot answers the updraft with less collective: the excursion from the
        // hover trim is larger than in calm air, by at least a few tenths of a degree.
        let (dev, dev_calm) = (
            r.collective_max_from_trim_deg.unwrap(),
            calm.collective_max_from_trim_deg.unwrap(),
        );
        let (lo, lo_calm) = (
            r.collective_min_deg.unwrap(),
            calm.collective_min_deg.unwrap(),
        );
        assert!(
            lo < lo_calm - 0.2,
            "collective down to {lo} deg in the updraft, {lo_calm} deg in calm air"
        );
        assert!(dev >= dev_calm, "{dev} against {dev_calm} deg from trim");
        let range = r.collective_range_deg.unwrap();
        assert!(range.is_finite() && range > calm.collective_range_deg.unwrap());
        // It started from that trim.
        let trim = r.collective_trim_deg.unwrap();
        assert!(trim > lo && trim < r.collective_max_deg.unwrap());
    }
}
