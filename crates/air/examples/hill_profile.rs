//! A fixed air workload over terrain, to check that a change to the step leaves its bits alone
//! where solid cells matter (the flat `step_profile` has none): 64 x 64 x 16 cells of 20 m over
//! a Gaussian hill 120 m high with sigma = 200 m at the domain's centre (3544 solid cells), the
//! benchmark's burning band upwind of it in 6 m/s, 15 steps of 1 s; prints the solid-cell count,
//! the projection's iterations and a hash of the final state's bits (as `step_profile`'s).
//!
//! `cargo run --release -p airattack-air --example hill_profile`

use airattack_air::{step, AirConfig, Inputs, Params, Scratch, State};
use airattack_core::terrain::TerrainShape;
use airattack_core::{Dims2, Terrain};

fn main() {
    let (n, cell) = (64usize, 20.0);
    let side = n as f64 * cell;
    let hill = TerrainShape::Hill {
        base_m: 0.0,
        height_m: 120.0,
        sigma_m: 200.0,
        x_m: 0.5 * side,
        y_m: 0.5 * side,
    };
    let terrain = Terrain::synthetic(Dims2::new(n, n), cell, &hill);
    let cfg = AirConfig {
        nx: n,
        ny: n,
        nz: 16,
        cell_m: cell,
        inflow_speed_mps: 6.0,
        ..AirConfig::default()
    };
    let p = Params::new(cfg, Some(&terrain)).expect("valid config");
    let mut s = State::ambient(&p);
    let mut inp = Inputs::calm(p.dims.horizontal());
    for j in n / 4..3 * n / 4 {
        for i in n / 5..n / 5 + 2 {
            let g = inp.dims.idx(i, j);
            inp.burning[g] = 1;
            inp.fire_temperature_k[g] = 1100.0;
            inp.fuel_consumed_kg_m2[g] = 0.02;
        }
    }
    let mut sc = Scratch::new(&p);
    let mut iters = 0;
    for _ in 0..15 {
        iters += step(&mut s, &p, &inp, &mut sc, 1.0)
            .expect("step")
            .projection
            .iterations;
    }
    println!(
        "{n}x{n}x16 over a hill: {} solid cells, {iters} PCG iterations in 15 steps",
        p.geometry.solid_cells.len()
    );
    // A hash of the final state's bits (FNV-1a over u, v, w, theta and the gases).
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    let fields = [&s.u, &s.v, &s.w, &s.theta].into_iter().chain(s.gas.iter());
    for f in fields {
        for x in f {
            h = (h ^ x.to_bits() as u64).wrapping_mul(0x100_0000_01b3);
        }
    }
    println!("state hash {h:016x}");
}
