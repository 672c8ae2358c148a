//! A fixed air workload for instruction-count profiling (`valgrind --tool=callgrind`), whose
//! counts do not depend on what else the machine is doing: the benchmark's burning band on a
//! smaller grid (default 160 x 160 x 32), a few steps to form the plume, then the measured ones;
//! prints the step time, bytes moved (`traffic`), solver iterations and transport substeps, each phase's
//! wall time, and a hash of the final state's bits.
//!
//! `cargo run --release -p airattack-air --example step_profile -- [NX] [STEPS] [SCHEME] [DT]
//! [WARMUP]`: SCHEME the velocity advection (`mac_cormack`, the default, `finite_volume` or
//! `semi_lagrangian`), DT the step (1 s), WARMUP the steps before the measured ones (5).

use airattack_air::{
    step, step_timed, traffic, Advection, AirConfig, Inputs, Params, Scratch, Stage, State,
};

fn main() {
    let mut args = std::env::args().skip(1);
    let nx: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(160);
    let steps: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(3);
    let advection = match args.next().as_deref() {
        None | Some("mac_cormack") => Advection::MacCormack,
        Some("finite_volume") => Advection::FiniteVolume,
        Some("semi_lagrangian") => Advection::SemiLagrangian,
        Some(other) => {
            eprintln!("unknown scheme {other}: mac_cormack, finite_volume or semi_lagrangian");
            std::process::exit(2);
        }
    };
    let dt: f64 = args.next().and_then(|a| a.parse().ok()).unwrap_or(1.0);
    let warmup: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(5);
    let cfg = AirConfig {
        advection,
        nx,
        ny: nx,
        nz: 32,
        cell_m: 20.0,
        inflow_speed_mps: 6.0,
        ..AirConfig::default()
    };
    let p = Params::new(cfg, None).expect("valid config");
    let mut s = State::ambient(&p);
    let mut inp = Inputs::calm(p.dims.horizontal());
    for j in nx / 4..3 * nx / 4 {
        for i in nx / 5..nx / 5 + 2 {
            let g = inp.dims.idx(i, j);
            inp.burning[g] = 1;
            inp.fire_temperature_k[g] = 1100.0;
            inp.fuel_consumed_kg_m2[g] = 0.02;
        }
    }
    let mut sc = Scratch::new(&p);
    for _ in 0..warmup {
        step(&mut s, &p, &inp, &mut sc, dt).expect("step");
    }
    let t0 = std::time::Instant::now();
    let (mut bytes, mut iters, mut substeps, mut phases) = (0u64, 0usize, 0usize, [0.0f64; 9]);
    let mut vsub = 0usize;
    for _ in 0..steps {
        let (r, times) = step_timed(&mut s, &p, &inp, &mut sc, dt).expect("step");
        bytes += traffic::step_bytes(&p, &r, &sc);
        iters += r.projection.iterations;
        substeps += r.scalar_substeps;
        vsub += r.velocity_substeps;
        for (a, b) in phases.iter_mut().zip(times.0) {
            *a += b;
        }
    }
    let (per, n) = (t0.elapsed().as_secs_f64() / steps as f64, steps as f64);
    println!(
        "{nx}x{nx}x32: {per:.3} s/step, {:.2e} cell-steps/s, {:.2} GB/step, {:.2} GB/s, \
         {:.1} PCG iterations, {:.1} scalar and {:.1} velocity substeps per step",
        p.dims.cells() as f64 / per,
        bytes as f64 / n / 1e9,
        bytes as f64 / n / per / 1e9,
        iters as f64 / n,
        substeps as f64 / n,
        vsub as f64 / n
    );
    for (stage, t) in Stage::ALL.iter().zip(phases) {
        println!("{:<18} {:>8.4} s/step", stage.name(), t / steps as f64);
    }
    // A hash of the final state's bits, to check that an optimisation changed nothing.
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    let fields = [&s.u, &s.v, &s.w, &s.theta].into_iter().chain(s.gas.iter());
    for f in fields {
        for x in f {
            h = (h ^ x.to_bits() as u64).wrapping_mul(0x100_0000_01b3);
        }
    }
    println!("state hash {h:016x}");
}
