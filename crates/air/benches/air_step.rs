//! One air step on 448 x 448 x 32 cells of 20 m (the paper's section 5.4 grid) with a burning
//! band, and the step's share of the machine's memory-bandwidth roofline.
//!
//! Prints cell-steps per second and the fraction of the roofline: the bytes the step's passes
//! must move (each pass's arrays read and written once, counted by `Scratch::traffic_bytes`)
//! divided by the step time, over a STREAM-triad bandwidth (a[i] = b[i] + s c[i], 3 arrays of
//! 2^25 f32, rayon over all threads, best of 6) measured in the same run, then the mean wall
//! time, bytes and roofline fraction of each stage of the step (`StepReport::phase_s`,
//! `StepReport::phase_bytes`). It measures twice: 5 steps while the plume forms (after 10
//! steps of warm-up, t = 10-15 s), and 5 steps after criterion's (the plume grown: more
//! projection iterations, more transport substeps, more diffusion iterations). The STREAM
//! figure of this shared virtual machine varies by +-15 % from run to run, and the fraction
//! with it.

#![allow(missing_docs)] // reason: criterion's macros generate undocumented items.

use airattack_air::{step, AirConfig, Inputs, Params, Scratch, State};
use criterion::{criterion_group, criterion_main, Criterion};
use rayon::prelude::*;
use std::time::Instant;

fn triad_bandwidth() -> f64 {
    let n = 1usize << 25;
    let b = vec![1.0f32; n];
    let c = vec![2.0f32; n];
    let mut a = vec![0.0f32; n];
    let s = 0.5f32;
    let mut best = f64::MAX;
    for _ in 0..6 {
        let t = Instant::now();
        a.par_chunks_mut(1 << 16)
            .zip(b.par_chunks(1 << 16).zip(c.par_chunks(1 << 16)))
            .for_each(|(a, (b, c))| {
                for ((x, y), z) in a.iter_mut().zip(b).zip(c) {
                    *x = y + s * z;
                }
            });
        best = best.min(t.elapsed().as_secs_f64());
    }
    assert!(a[n / 2] == 2.0);
    // STREAM convention: 3 arrays of 4 bytes (the write-allocate read is not counted).
    (3 * 4 * n) as f64 / best
}

fn setup() -> (State, Params, Inputs, Scratch) {
    let cfg = AirConfig {
        nx: 448,
        ny: 448,
        nz: 32,
        cell_m: 20.0,
        inflow_speed_mps: 6.0,
        ..AirConfig::default()
    };
    let p = Params::new(cfg, None).expect("valid benchmark config");
    let s = State::ambient(&p);
    let mut inp = Inputs::calm(p.dims.horizontal());
    // A burning band 2 cells deep and 200 cells long across the wind.
    for j in 124..324 {
        for i in 100..102 {
            let g = inp.dims.idx(i, j);
            inp.burning[g] = 1;
            inp.fire_temperature_k[g] = 1100.0;
            inp.fuel_consumed_kg_m2[g] = 0.02;
        }
    }
    let sc = Scratch::new(&p);
    (s, p, inp, sc)
}

/// Run `n` steps and print the step time, cell-steps per second, the bytes moved and the
/// fraction of the roofline `bw`, then the per-stage split.
fn measure(
    label: &str,
    n: usize,
    (s, p, inp, sc): (&mut State, &Params, &Inputs, &mut Scratch),
    bw: f64,
) {
    let dt = 1.0;
    let cells = p.dims.cells() as f64;
    let t = Instant::now();
    let mut bytes = 0u64;
    let mut iters = 0;
    let mut substeps = 0;
    let mut phases = [0.0f64; 9];
    let mut phase_bytes = [0.0f64; 9];
    for _ in 0..n {
        let r = step(s, p, inp, sc, dt).expect("step");
        bytes += sc.traffic_bytes;
        iters += r.projection.iterations;
        substeps += r.scalar_substeps;
        for (a, b) in phases.iter_mut().zip(r.phase_s) {
            *a += b / n as f64;
        }
        for (a, b) in phase_bytes.iter_mut().zip(r.phase_bytes) {
            *a += b as f64 / n as f64;
        }
    }
    let secs = t.elapsed().as_secs_f64() / n as f64;
    let per_step = bytes as f64 / n as f64;
    println!(
        "air_step 448x448x32 ({label}, {n} steps to t = {:.0} s): {:.3} s/step, {:.3e} cell-steps/s, \
         {:.2} GB moved per step, {:.2} GB/s achieved, STREAM triad {:.2} GB/s, roofline fraction \
         {:.1} %, {} threads, {:.1} PCG iterations and {:.1} scalar substeps per step",
        s.time_s,
        secs,
        cells / secs,
        per_step / 1e9,
        per_step / secs / 1e9,
        bw / 1e9,
        100.0 * per_step / secs / bw,
        rayon::current_num_threads(),
        iters as f64 / n as f64,
        substeps as f64 / n as f64,
    );
    let total: f64 = phases.iter().sum();
    println!("  per-stage split: time, share of the step, bytes moved, fraction of the roofline");
    for ((name, t), b) in airattack_air::step::PHASES
        .iter()
        .zip(phases)
        .zip(phase_bytes)
    {
        println!(
            "  {name:<18} {t:>7.3} s  {:>5.1} %  {:>6.2} GB  {:>5.1} %",
            100.0 * t / total,
            b / 1e9,
            100.0 * b / t.max(1e-12) / bw
        );
    }
}

fn bench(c: &mut Criterion) {
    let bw = triad_bandwidth();
    let (mut s, p, inp, mut sc) = setup();
    let dt = 1.0;
    // Let the plume form so that every stage has work.
    for _ in 0..10 {
        step(&mut s, &p, &inp, &mut sc, dt).expect("step");
    }
    measure("plume forming", 5, (&mut s, &p, &inp, &mut sc), bw);
    let mut g = c.benchmark_group("air");
    g.sample_size(10);
    g.measurement_time(std::time::Duration::from_secs(20));
    g.bench_function("step_448x448x32", |b| {
        b.iter(|| step(&mut s, &p, &inp, &mut sc, dt).expect("step"))
    });
    g.finish();
    // The same after criterion's steps: the plume has grown (more substeps, more iterations).
    let bw = triad_bandwidth();
    measure("plume grown", 5, (&mut s, &p, &inp, &mut sc), bw);
}

criterion_group!(benches, bench);
criterion_main!(benches);
