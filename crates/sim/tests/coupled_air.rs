//! The coupled framework with the air model: the air window against the whole domain, the
//! aircraft's force as the air's momentum, and a helicopter over a plume.

mod common;

use airattack_aircraft::flight::Flight;
use airattack_aircraft::ground::Ground;
use airattack_aircraft::model::{Controls, Params as AcParams};
use airattack_aircraft::plan::{Plan, Waypoint};
use airattack_aircraft::trim::{trim_helicopter, TrimTarget};
use airattack_aircraft::wind::Wind;
use airattack_sim::coupler::World;
use airattack_sim::exchange::{air_to_aircraft, aircraft_to_air};
use airattack_sim::Scenario;
use common::{is_burning, Picture, BURNT};
use glam::DVec3;

/// A small coupled fire (no aircraft) on flat ground; `window` is the `[atmosphere.window]`
/// table's body.
fn fire_with_air(nx: usize, ny: usize, wind_mps: f64, window: &str, duration_s: f64) -> String {
    format!(
        r#"
name = "t"
[domain]
nx = {nx}
ny = {ny}
cell_m = 20.0
center_lat_deg = 28.6
center_lon_deg = 102.0
[terrain]
kind = "flat"
base_m = 1500.0
[fuel]
thickness_m = 15.0
load_kg_m2 = 3.0
moisture = 0.9
[wind]
speed_10m_mps = {wind_mps:.1}
from_deg = 270.0
[[ignition]]
x_m = 300.0
y_m = {y:.1}
[atmosphere]
nz = 6
air_dt_s = 4.0
[atmosphere.window]
{window}
[run]
duration_s = {duration_s:.1}
fire_dt_s = 2.0
"#,
        y = ny as f64 * 10.0
    )
}

fn world(text: &str) -> World {
    let s = Scenario::from_toml(text, "t.toml").unwrap();
    World::new(&s, "t.toml").unwrap()
}

fn run(w: &mut World, until: f64) {
    while w.t_s() < until - 1e-9 {
        w.tick().unwrap();
    }
}

/// The window's cost in accuracy: the same coupled fire with a tight window (a third of the
/// default margins) and on the whole domain.
#[test]
fn air_window_matches_the_whole_domain() {
    let tight = "mode = \"fire\"\nupwind_m = 140.0\ncrosswind_m = 200.0\ndownwind_m = 500.0";
    // The window's effect on the radiation front: embers (a random stream whose draws follow
    // the wind each cell sees) would add spot fires that differ for reasons of their own.
    let no_spots = |t: String| t.replace("[[ignition]]", "[fire]\nspotting = false\n[[ignition]]");
    let mut a = world(&no_spots(fire_with_air(128, 56, 4.0, tight, 1200.0)));
    let mut b = world(&no_spots(fire_with_air(
        128,
        56,
        4.0,
        "mode = \"full\"",
        1200.0,
    )));
    run(&mut a, 1200.0);
    run(&mut b, 1200.0);
    let (wa, wb) = (a.air.as_ref().unwrap(), b.air.as_ref().unwrap());
    assert!(
        wa.window.cells() * 5 < wb.window.cells() * 3,
        "the window is a real saving: {:?} against {:?}",
        wa.window,
        wb.window
    );
    assert!(wa.regrows >= 1, "the window grew with the fire");
    let (ba, bb) = (
        a.fire.state.burnt_area_m2(20.0),
        b.fire.state.burnt_area_m2(20.0),
    );
    println!("burnt area: window {ba} m^2, whole domain {bb} m^2");
    assert!(bb > 20.0 * 400.0, "the fire spread: {bb} m^2");
    // 54000 against 55200 m^2 measured (2.2 %) before point ignitions burnt until their
    // wavelet reached every neighbour (this ignition sits on a cell corner); 50000 against
    // 54000 m^2 (7.4 %, ten cells) after. One coupled sample moves by several per cent with
    // changes at the ulp level (the coupled-credibility issue), so the band is 8 %.
    assert!(
        (ba - bb).abs() <= 0.08 * bb,
        "burnt area within 8 %: {ba} against {bb}"
    );
    // The fuel-bed wind within the window agrees with the whole domain's: RMS over the
    // window's cells, and the largest difference.
    let d = a.fire.fuel.dims;
    let (mut worst, mut at, mut sum2, mut n) = (0.0f32, (0, 0), 0.0f64, 0usize);
    for j in 0..d.ny {
        for i in 0..d.nx {
            if wa.window.has(i, j) {
                let k = d.idx(i, j);
                let du = a.fire.wind_u10_mps[k] - b.fire.wind_u10_mps[k];
                let dv = a.fire.wind_v10_mps[k] - b.fire.wind_v10_mps[k];
                let e = (du * du + dv * dv).sqrt();
                sum2 += (e * e) as f64;
                n += 1;
                if e > worst {
                    worst = e;
                    at = (i, j);
                }
            }
        }
    }
    let rms = (sum2 / n as f64).sqrt();
    println!(
        "fuel-bed wind difference over the window {:?}: rms {rms:.3} m/s, largest {worst:.3} m/s at {at:?}",
        wa.window
    );
    // The plume's eddies are not reproduced eddy for eddy once the boundary moves (largest
    // differences sit inside the plume); 0.47 m/s RMS measured, an eighth of the 4 m/s inflow.
    assert!(
        rms < 0.6,
        "fuel-bed wind rms difference {rms} m/s, 0.47 measured"
    );
}

/// Momentum of the air's departure from rest: sum of rho_amb u a^3 over the interior faces.
fn air_momentum(w: &World) -> DVec3 {
    let a = w.air.as_ref().unwrap();
    let (d, p) = (a.params.dims, &a.params);
    let vol = p.cell_m().powi(3);
    let mut m = DVec3::ZERO;
    for pk in 1..=d.nz {
        let rho = p.ambient.rho_kg_m3[pk] as f64;
        for pj in 1..=d.ny {
            for pi in 1..=d.nx {
                let c = d.pidx(pi, pj, pk);
                // Faces between interior cells only (the west, south and bottom faces of the
                // first interior cells are boundary faces).
                if pi > 1 {
                    m.x += rho * a.state.u[c] as f64 * vol;
                }
                if pj > 1 {
                    m.y += rho * a.state.v[c] as f64 * vol;
                }
                if pk > 1 {
                    // A bottom face lies between two layers: their mean density.
                    let rho_f = 0.5 * (rho + p.ambient.rho_kg_m3[pk - 1] as f64);
                    m.z += rho_f * a.state.w[c] as f64 * vol;
                }
            }
        }
    }
    m
}

/// Impulse the projection's pressure puts on the open boundaries across `axis` (0 x, 2 z) in
/// one step, N s: with psi = p dt / (rho a), the faces next to the boundaries, where the
/// correction u -= psi_c - psi_nb meets the boundary's psi (0 on open boundaries, the cell's own
/// on closed ones).
fn boundary_pressure_impulse(w: &World, axis: usize) -> f64 {
    let a = w.air.as_ref().unwrap();
    let (d, p) = (a.params.dims, &a.params);
    let vol = p.cell_m().powi(3);
    let psi = &a.state.psi;
    let mut s = 0.0;
    if axis == 0 {
        for pk in 1..=d.nz {
            let rho = p.ambient.rho_kg_m3[pk] as f64;
            for pj in 1..=d.ny {
                s += rho * vol * (psi[d.pidx(d.nx, pj, pk)] as f64 - psi[d.pidx(1, pj, pk)] as f64);
            }
        }
    } else {
        for pj in 1..=d.ny {
            for pi in 1..=d.nx {
                let (top, bot) = (d.pidx(pi, pj, d.nz), d.pidx(pi, pj, 1));
                s += vol
                    * (p.ambient.rho_kg_m3[d.nz] as f64 * psi[top] as f64
                        - p.ambient.rho_kg_m3[1] as f64 * psi[bot] as f64);
            }
        }
    }
    s
}

/// eq 29 through the coupler: the reaction to an aircraft's force enters the air as momentum
/// F dt (to 1e-4), and the projection keeps it: an incompressible fluid passes part of it at
/// once to its boundaries as pressure, and the air's gain plus that boundary impulse (from the
/// projection's psi next to the boundaries) is F dt, to 1e-3 horizontally (the open boundaries
/// take under 1 %) and 1e-2 vertically (the ground takes almost all of a downward push at once,
/// as it carries a hovering helicopter's weight). Over a whole air step the
/// semi-Lagrangian (MacCormack) advection of the velocity, which is not in conservation form,
/// loses part of a one-cell jet's momentum (its leading faces trace back into still air); that
/// fraction is measured and bounded (it shrinks as the jet spreads over more cells).
#[test]
fn aircraft_force_appears_as_the_airs_momentum() {
    let calm = fire_with_air(40, 40, 0.0, "mode = \"full\"", 60.0)
        .replace("x_m = 300.0\ny_m = 400.0", "x_m = 10.0\ny_m = 10.0");
    let pos = DVec3::new(410.0, 390.0, 1500.0 + 70.0);
    let dt = 4.0;
    // 20 kN of drag toward -x (the air is pushed +x) and 100 kN of rotor lift (the air is
    // pushed down).
    for (label, force, axis) in [
        ("drag", DVec3::new(-2.0e4, 0.0, 0.0), 0),
        ("lift", DVec3::new(0.0, 0.0, 1.0e5), 2),
    ] {
        let mut w = world(&calm);
        let fd = w.fire.fuel.dims;
        let want = -force[axis] * dt;
        let m0 = air_momentum(&w);
        let a = w.air.as_mut().unwrap();
        a.inputs.forces.clear();
        aircraft_to_air(a, fd, pos, force, dt);
        let mut forced = w.clone();
        let fa = forced.air.as_mut().unwrap();
        airattack_air::forces::add_cell_forces(
            &mut fa.state,
            &fa.params,
            &fa.inputs.forces,
            dt as f32,
        );
        let gain = (air_momentum(&forced) - m0)[axis];
        println!("{label}: force applied: gain {:.5} of F dt", gain / want);
        assert!(
            (gain - want).abs() <= 1e-4 * want.abs(),
            "{label}: {gain} against {want}"
        );
        let fa = forced.air.as_mut().unwrap();
        let mut pr = airattack_air::projection::Projection::new(&fa.params);
        let rep = pr.project(&mut fa.state, &fa.params);
        let gain = (air_momentum(&forced) - m0)[axis];
        let push = boundary_pressure_impulse(&forced, axis);
        println!(
            "{label}: after the projection: air {:.4} + boundaries {:.4} of F dt ({rep:?})",
            gain / want,
            push / want
        );
        // Vertically the bottom boundary's psi sits half a cell above the ground: 1 %.
        let tol = if axis == 0 { 1e-3 } else { 1e-2 };
        assert!(
            (gain + push - want).abs() <= tol * want.abs(),
            "{label}: air {gain} + boundary pressure impulse {push} against F dt {want}"
        );
        if axis == 2 {
            // The ground carries a vertical force at once, as it carries a hovering
            // helicopter's weight: the pressure under the downwash.
            assert!(
                push / want > 0.9,
                "{label}: the ground takes {}",
                push / want
            );
            continue;
        }
        let a = w.air.as_mut().unwrap();
        airattack_air::step(&mut a.state, &a.params, &a.inputs, &mut a.scratch, dt).unwrap();
        let gain = (air_momentum(&w) - m0)[axis];
        println!(
            "{label}: after a whole air step the air keeps {:.3} of F dt",
            gain / want
        );
        // 0.752 measured.
        assert!(
            (0.7..=0.8).contains(&(gain / want)),
            "{label}: the air keeps {} of F dt, 0.752 measured",
            gain / want
        );
    }
}

/// The coupled air reaches the aircraft: a helicopter holding a hover over a fire's plume is
/// pushed up, and its autopilot brings it back down.
#[test]
fn helicopter_over_a_plume_is_pushed_up_until_its_autopilot_answers() {
    // A calm day: the plume stands straight up over the fire.
    let text = fire_with_air(40, 40, 0.0, "mode = \"full\"", 900.0)
        .replace("x_m = 300.0", "x_m = 400.0")
        .replace("nz = 6", "nz = 10");
    let mut w = world(&text);
    run(&mut w, 900.0);
    assert!(w.fire.state.burning > 10, "the fire burns");
    let fd = w.fire.fuel.dims;
    let a = w.air.as_ref().unwrap();
    let hold = DVec3::new(400.0, 400.0, 1500.0 + 120.0);
    let over_fire = air_to_aircraft(a, fd, hold);
    let beside = air_to_aircraft(a, fd, DVec3::new(100.0, 100.0, hold.z));
    use airattack_aircraft::wind::WindField;
    let up = over_fire.wind_enu_mps(hold, 0.0).z;
    println!(
        "updraft over the fire {up:.2} m/s, beside it {:.3} m/s",
        beside.wind_enu_mps(hold, 0.0).z
    );
    // 12.71 m/s measured with the fire in the open (calm) wind, the default fire wind; 3.40 when
    // the fire took the air's resolved wind, whose indraft held a calm fire back.
    assert!(
        (9.0..=16.0).contains(&up),
        "the plume rises over the fire: {up} m/s, 12.71 measured"
    );

    // Height above the hold (peak, at the end) and collective at the end.
    let fly = |wind: Wind| -> (f64, f64, f64) {
        let p = AcParams::helicopter();
        let ground = Ground::Flat { height_m: 1500.0 };
        let t = TrimTarget::hover(hold, 0.0, DVec3::ZERO, 0.0);
        let s = trim_helicopter(&p, &t, &Wind::Calm).unwrap();
        let plan = Plan {
            waypoints: vec![Waypoint {
                pos_enu_m: hold.to_array(),
                speed_mps: 0.0,
                drop: false,
            }],
        };
        let dt = airattack_sim::schedule::AIRCRAFT_DT_S;
        let mut f = Flight::new(p, s, plan, wind, ground, dt).unwrap();
        let (mut peak, mut last) = (0.0f64, 0.0);
        for _ in 0..(90.0 / dt) as usize {
            f.step().unwrap();
            let dz = f.state.dy.body.pos_enu_m.z - hold.z;
            peak = peak.max(dz);
            last = dz;
        }
        let Controls::Helicopter(c) = f.telemetry().controls else {
            panic!("a helicopter")
        };
        (peak, last, c.collective_rad)
    };
    let (peak_calm, _, coll_calm) = fly(Wind::Calm);
    let (peak, last, coll) = fly(Wind::Field(over_fire));
    println!(
        "height above the hold: calm peak {peak_calm:.3} m; plume peak {peak:.3} m, after 90 s \
         {last:.3} m; collective {:.2} deg in calm air, {:.2} deg in the plume",
        coll_calm.to_degrees(),
        coll.to_degrees()
    );
    // Measured: a 0.438 m peak in the 12.7-m/s updraft (0.136 m in the 3.4-m/s one of the fire
    // in the resolved wind; under 1 mm in calm air).
    assert!(
        (0.25..=0.7).contains(&peak) && peak > 20.0 * peak_calm.max(1e-4),
        "the plume lifts it: {peak} m (0.438 measured) against {peak_calm} m in calm air"
    );
    assert!(
        last.abs() < 0.1 * peak,
        "the autopilot brings it back: {last} m after a {peak} m rise"
    );
    // The updraft raises every blade's angle of attack: the autopilot answers with less
    // collective pitch.
    // 8.07 against 9.27 deg measured: 1.20 deg less in the 12.7-m/s updraft (0.41 in the
    // 3.4-m/s one).
    let less = (coll_calm - coll).to_degrees();
    assert!(
        (0.8..=1.6).contains(&less),
        "collective lowered in the updraft by {less} deg (1.20 measured): {} against {} deg",
        coll.to_degrees(),
        coll_calm.to_degrees()
    );
}

/// Paper 5.3's comparison: the same flight in the air model's wind and in the constant boundary
/// wind. The constant-wind flight feels exactly the inflow profile (no vertical wind); the
/// coupled one feels the plume and the indraft; both drop, and every output is written.
#[test]
fn constant_wind_twin_flies_the_same_mission_in_the_boundary_wind() {
    let text = fire_with_air(48, 48, 4.0, "mode = \"full\"", 1000.0)
        .replace("x_m = 300.0", "x_m = 250.0")
        .replace(
            "[run]\n",
            "[[aircraft]]\nname = \"h\"\nairframe = \"helicopter\"\nwater_source_x_m = 200.0\n\
             water_source_y_m = 100.0\ndrop_times_s = [800.0]\ndrop_agl_m = 30.0\n\
             drop_speed_mps = 10.0\ncruise_agl_m = 60.0\n[run]\ntwin = \"constant_wind\"\n",
        );
    let s = Scenario::from_toml(&text, "t.toml").unwrap();
    let tmp = tempfile::tempdir().expect("a temporary folder");
    let out = tmp.path().join("out");
    let summary = airattack_sim::run(&s, "t.toml", &out, &mut |_| {}).unwrap();
    assert_eq!(summary["kind"], "wind_comparison");
    for f in [
        "summary.json",
        "report.html",
        "paths.png",
        "attitude_h.png",
        "controls_h.png",
        "height_speed_h.png",
        "track_h_time_varying_wind.csv",
        "track_h_constant_wind.csv",
        "timeseries.csv",
    ] {
        assert!(out.join(f).is_file(), "{f} written");
    }
    // The pictures: both twins' paths (blue: time-varying wind, orange: constant wind) over the
    // fire's burning and burnt cells, and both twins' series in each plot, the roll in the
    // twin's colour, the pitch in its shade 0.55.
    let (tv, cw) = ([30, 80, 220], [230, 120, 20]);
    let paths = Picture::read(&out.join("paths.png"));
    let on_map = |c: [u8; 3]| paths.count_on_map(|p| p == c);
    let (burning, burnt) = (paths.count_on_map(is_burning), on_map(BURNT));
    println!(
        "paths.png: {} time-varying, {} constant-wind path pixels, {burning} burning, {burnt} burnt",
        on_map(tv),
        on_map(cw)
    );
    assert!(on_map(tv) > 250 && on_map(cw) > 250, "both paths drawn");
    assert!(burning > 500 && burnt > 500, "the fire on the map");
    // The constant-wind twin's series are drawn over the time-varying twin's, which show where
    // the two part (and in the legend, about 40 pixels): hundreds of pixels for the one on top,
    // over a hundred for the one beneath.
    let shade = |c: [u8; 3]| c.map(|x| (x as f64 * 0.55) as u8);
    let mut thin = Vec::new();
    for (f, colours) in [
        ("attitude_h.png", vec![tv, cw, shade(tv), shade(cw)]),
        ("height_speed_h.png", vec![tv, cw, shade(tv), shade(cw)]),
        ("controls_h.png", vec![tv, cw]),
    ] {
        let p = Picture::read(&out.join(f));
        for c in colours {
            let n = p.count_exact(c);
            println!("{f}: {n} pixels of {c:?}");
            let least = if c == tv || c == shade(tv) { 100 } else { 250 };
            if n <= least {
                thin.push(format!("{f}: {n} pixels of {c:?}"));
            }
        }
    }
    assert!(thin.is_empty(), "series too thin to be drawn: {thin:?}");
    let twins = summary["aircraft"][0]["twins"].as_array().unwrap();
    let (coupled, constant) = (&twins[0], &twins[1]);
    assert_eq!(coupled["wind"], "time_varying_wind");
    for t in [coupled, constant] {
        assert_eq!(t["drops"].as_array().unwrap().len(), 1, "{t}");
        for c in t["control_statistics"].as_array().unwrap() {
            let (lo, m, hi) = (
                c["min"].as_f64().unwrap(),
                c["mean"].as_f64().unwrap(),
                c["max"].as_f64().unwrap(),
            );
            assert!(
                lo <= m && m <= hi && c["std"].as_f64().unwrap() >= 0.0,
                "{c}"
            );
        }
    }
    let up = |t: &serde_json::Value| t["updraft_felt_max_mps"].as_f64().unwrap();
    println!(
        "largest updraft felt: coupled {}, constant {}",
        up(coupled),
        up(constant)
    );
    assert!(
        up(constant).abs() < 1e-9,
        "the boundary wind has no vertical part"
    );
    // 3.42 m/s measured with the fire in the open wind (the default fire wind); 2.05 when the
    // fire took the air's resolved wind.
    assert!(
        (2.5..=4.5).contains(&up(coupled)),
        "the coupled flight feels the plume's updraft: {} m/s, 3.42 measured",
        up(coupled)
    );
    let _ = std::fs::remove_dir_all(&out);
}

/// A weather stream drives a coupled run: the air's inflow turns with the stream's wind, and
/// fire cells outside the air's window take the stream's wind.
#[test]
fn weather_stream_turns_the_air_inflow_in_a_coupled_run() {
    let tmp = tempfile::tempdir().expect("a temporary folder");
    let d = tmp.path().to_path_buf();
    std::fs::create_dir_all(&d).unwrap();
    std::fs::write(
        d.join("wx.csv"),
        "time_s,wind_speed_10m_mps,wind_from_deg\n0,4,270\n600,6,180\n",
    )
    .unwrap();
    let text = fire_with_air(64, 64, 4.0, "mode = \"fire\"", 600.0).replace(
        "[wind]\nspeed_10m_mps = 4.0\nfrom_deg = 270.0\n",
        "[weather]\ncsv = \"wx.csv\"\nupdate_interval_s = 60\n",
    );
    std::fs::write(d.join("s.toml"), &text).unwrap();
    let path = d.join("s.toml");
    let s = Scenario::load(path.to_str().unwrap()).unwrap();
    let mut w = World::new(&s, "s.toml").unwrap();
    run(&mut w, 600.0);
    let a = w.air.as_ref().unwrap();
    println!(
        "inflow at the end: {:.2} m/s from {:.1} deg",
        a.params.config().inflow_speed_mps,
        a.params.inflow_from_deg()
    );
    assert!(
        (a.params.inflow_from_deg() - 180.0).abs() < 10.0,
        "the inflow turned to the south wind: {}",
        a.params.inflow_from_deg()
    );
    // A fire cell outside the window: the stream's 10-m wind.
    let fd = w.fire.fuel.dims;
    let cell = (0..fd.ny)
        .flat_map(|j| (0..fd.nx).map(move |i| (i, j)))
        .find(|&(i, j)| !a.window.has(i, j));
    if let Some((i, j)) = cell {
        let k = fd.idx(i, j);
        let (u, v) = (w.fire.wind_u10_mps[k], w.fire.wind_v10_mps[k]);
        println!("10-m wind outside the window: ({u:.2}, {v:.2}) m/s");
        assert!(v > 3.0 && u.abs() < 1.0, "from the south: ({u}, {v})");
    }
    let _ = std::fs::remove_dir_all(&d);
}

/// Determinism with the air model (and its window growing): the same fire, air and track with
/// one and two threads.
#[test]
fn coupled_air_runs_are_identical_with_one_and_two_threads() {
    let text = fire_with_air(
        64,
        48,
        4.0,
        "mode = \"fire\"\nupwind_m = 100.0\ncrosswind_m = 100.0\ndownwind_m = 200.0",
        600.0,
    )
    .replace(
        "[run]\n",
        "[[aircraft]]\nname = \"h\"\nairframe = \"helicopter\"\nwater_source_x_m = 200.0\n\
             water_source_y_m = 100.0\ndrop_times_s = [500.0]\ndrop_agl_m = 30.0\n\
             drop_speed_mps = 10.0\ncruise_agl_m = 60.0\n[run]\n",
    );
    let go = |n| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
            .install(|| {
                let mut w = world(&text);
                run(&mut w, 600.0);
                let a = w.air.as_ref().unwrap();
                (
                    w.fire.state.clone(),
                    a.state.u.clone(),
                    a.state.theta.clone(),
                    a.window,
                    w.sorties[0]
                        .track
                        .iter()
                        .map(|t| t.pos_enu_m.to_array())
                        .collect::<Vec<_>>(),
                )
            })
    };
    let (a, b) = (go(1), go(2));
    assert!(
        a.3.cells() < 64 * 48,
        "the window is smaller than the grid: {:?}",
        a.3
    );
    assert!(a == b, "1 and 2 threads differ");
}

/// Each sortie of a coupled run with the air model leaves one response record (the air it
/// felt, the collective's answer), finite, bracketing what its track recorded, and the sortie
/// over the fire felt the plume's updraft.
#[test]
fn each_sortie_records_the_plume_it_flew_through_once() {
    let text = fire_with_air(40, 40, 2.0, "mode = \"full\"", 1500.0)
        .replace("nz = 6", "nz = 8")
        .replace(
            "[run]\n",
            "[[aircraft]]\nname = \"h\"\nairframe = \"helicopter\"\nwater_source_x_m = 200.0\n\
             water_source_y_m = 100.0\ndrop_times_s = [700.0, 1250.0]\ndrop_agl_m = 30.0\n\
             drop_speed_mps = 10.0\ncruise_agl_m = 60.0\n[run]\n",
        );
    let mut w = world(&text);
    run(&mut w, 1500.0);
    let so = &w.sorties[0];
    assert_eq!(so.drops.len(), 2, "one record per sortie: {:?}", so.log);
    for d in &so.drops {
        let r = &d.response;
        println!("drop {}: {r:?}", d.index);
        assert!(r.observed(), "{r:?}");
        let back = r.back_s.expect("back at the source");
        assert_eq!(r.left_source_s, d.planned_s);
        assert!(back > d.released_s.expect("released") && back > r.left_source_s);
        let all = [
            r.max_abs_vertical_wind_mps,
            r.max_vertical_wind_mps,
            r.min_vertical_wind_mps,
            r.max_vertical_wind_change_mps,
            r.collective_range_deg.unwrap(),
            r.collective_trim_deg.unwrap(),
            r.collective_max_from_trim_deg.unwrap(),
            r.max_air_temperature_k.unwrap(),
            r.min_visibility_m.unwrap(),
            r.time_in_smoke_s.unwrap(),
        ];
        assert!(all.iter().all(|v| v.is_finite()), "{r:?}");
        assert!(r.max_abs_vertical_wind_mps >= r.max_vertical_wind_mps.abs());
        assert!(r.max_abs_vertical_wind_mps >= r.min_vertical_wind_mps.abs());
        assert!(r.time_in_smoke_s.unwrap() <= back - r.left_source_s + 1e-9);
        assert!(r.max_air_temperature_k.unwrap() > 280.0);
        // The track (once a second) lies inside the record's extremes (the collective's
        // while off the gear).
        let (lo, hi) = (r.collective_min_deg.unwrap(), r.collective_max_deg.unwrap());
        let gear_m = so.flight.params.gear_height_m() + 1.0;
        for tel in so
            .track
            .iter()
            .filter(|p| p.t_s > r.left_source_s + 0.5 && p.t_s < back - 0.5)
        {
            let wz = tel.wind_enu_mps.z;
            assert!(
                wz <= r.max_vertical_wind_mps + 1e-9 && wz >= r.min_vertical_wind_mps - 1e-9,
                "t = {}: {wz} m/s outside the record's {r:?}",
                tel.t_s
            );
            let Controls::Helicopter(c) = tel.controls else {
                panic!("a helicopter")
            };
            let c = c.collective_rad.to_degrees();
            if tel.agl_m >= gear_m + 0.05 {
                assert!(
                    c >= lo - 1e-9 && c <= hi + 1e-9,
                    "collective {c} deg in {lo}-{hi}"
                );
            }
        }
        // Over the burning front at 30 m the plume lifts it.
        assert!(
            r.max_vertical_wind_mps > 0.3,
            "an updraft over the fire: {r:?}"
        );
        assert!(r.collective_range_deg.unwrap() > 0.1);
    }
}
