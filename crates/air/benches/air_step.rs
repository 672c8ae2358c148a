//! One air step on 448 x 448 x 32 cells of 20 m (the paper's section 5.4 grid) with a burning
//! band, and the step's share of the machine's memory-bandwidth roofline.
//!
//! Prints cell-steps per second and the fraction of the roofline: the bytes the step's passes
//! must move (each pass's arrays read and written once, the model of `airattack_air::traffic`)
//! divided by the step time, over a STREAM-triad bandwidth (a[i] = b[i] + s c[i], 3 arrays of
//! 2^25 f32, rayon over all threads) measured in the same run: the best of 3 passes right
//! before each measured step, since the bandwidth of this shared virtual machine drifts by
//! tens of per cent within minutes (29-53 GB/s seen in one afternoon) and a figure taken
//! once per block set the fraction more than the code did. The fraction is the median over
//! the steps, with its range. Then the mean wall time, bytes and roofline fraction of each
//! stage of the step (`step_timed`, `traffic::stage_bytes`). It measures twice:
//! 7 steps while the plume forms (after 10 steps of warm-up, t = 10-17 s), and 7 steps once it
//! has grown (t = 50-57 s: more projection iterations, more transport substeps, more diffusion
//! iterations), both at fixed times so that every run measures the same steps; criterion's
//! samples follow (from t = 57 s on).

#![allow(missing_docs)] // reason: criterion's macros generate undocumented items.

use airattack_air::{step, step_timed, traffic, AirConfig, Inputs, Params, Scratch, Stage, State};
use criterion::{criterion_group, criterion_main, Criterion};
use rayon::prelude::*;
use std::time::Instant;

/// STREAM-triad arrays (a[i] = b[i] + s c[i], 3 arrays of 2^25 f32, 384 MB: far larger than
/// any cache), allocated and touched once so that each measurement is one clean pass.
struct Triad {
    a: Vec<f32>,
    b: Vec<f32>,
    c: Vec<f32>,
}

impl Triad {
    fn new() -> Self {
        let n = 1usize << 25;
        let mut t = Self {
            a: vec![0.0; n],
            b: vec![1.0; n],
            c: vec![2.0; n],
        };
        t.pass();
        t
    }

    /// One triad pass over all threads: bytes per second by the STREAM convention (3 arrays
    /// of 4 bytes; the write-allocate read is not counted).
    fn pass(&mut self) -> f64 {
        let s = 0.5f32;
        let t = Instant::now();
        self.a
            .par_chunks_mut(1 << 16)
            .zip(self.b.par_chunks(1 << 16).zip(self.c.par_chunks(1 << 16)))
            .for_each(|(a, (b, c))| {
                for ((x, y), z) in a.iter_mut().zip(b).zip(c) {
                    *x = y + s * z;
                }
            });
        let secs = t.elapsed().as_secs_f64();
        assert!(self.a[self.a.len() / 2] == 2.0);
        (3 * 4 * self.a.len()) as f64 / secs
    }

    /// The best of `n` passes.
    fn best(&mut self, n: usize) -> f64 {
        (0..n).map(|_| self.pass()).fold(0.0, f64::max)
    }
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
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

/// Run `n` steps, each right after the best of 3 triad passes (the bandwidth of this shared
/// virtual machine drifts by tens of per cent within minutes, so each step is set against the
/// bandwidth measured next to it), and print the median step time, cell-steps per second, the
/// bytes moved, the median triad bandwidth and the roofline fraction (the median over the
/// steps of bytes / time / adjacent bandwidth, with its range), then the per-stage split
/// (mean times, bytes, and the fraction against the median bandwidth).
fn measure(
    label: &str,
    n: usize,
    (s, p, inp, sc): (&mut State, &Params, &Inputs, &mut Scratch),
    triad: &mut Triad,
) {
    let dt = 1.0;
    let cells = p.dims.cells() as f64;
    let mut bytes = 0u64;
    let mut iters = 0;
    let mut substeps = 0;
    let mut phases = [0.0f64; 9];
    let mut phase_bytes = [0.0f64; 9];
    let (mut times, mut bws, mut fractions) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..n {
        let bw = triad.best(3);
        let t = Instant::now();
        let (r, stage_s) = step_timed(s, p, inp, sc, dt).expect("step");
        let secs = t.elapsed().as_secs_f64();
        let stage_bytes = traffic::stage_bytes(p, &r, sc);
        let step_bytes: u64 = stage_bytes.iter().sum();
        bytes += step_bytes;
        iters += r.projection.iterations;
        substeps += r.scalar_substeps;
        times.push(secs);
        bws.push(bw);
        fractions.push(step_bytes as f64 / secs / bw);
        for (a, b) in phases.iter_mut().zip(stage_s.0) {
            *a += b / n as f64;
        }
        for (a, b) in phase_bytes.iter_mut().zip(stage_bytes) {
            *a += b as f64 / n as f64;
        }
    }
    let secs = median(&mut times);
    let bw = median(&mut bws);
    let (lo, hi) = (
        fractions.iter().copied().fold(f64::MAX, f64::min),
        fractions.iter().copied().fold(0.0, f64::max),
    );
    let fraction = median(&mut fractions);
    let per_step = bytes as f64 / n as f64;
    println!(
        "air_step 448x448x32 ({label}, {n} steps to t = {:.0} s): {:.3} s/step (median), \
         {:.3e} cell-steps/s, {:.2} GB moved per step, {:.2} GB/s achieved, STREAM triad \
         {:.2} GB/s (median of the {n} measured next to the steps, {:.2}-{:.2}), roofline \
         fraction {:.1} % (median of the steps; {:.1}-{:.1} %), {} threads, {:.1} PCG \
         iterations and {:.1} scalar substeps per step",
        s.time_s,
        secs,
        cells / secs,
        per_step / 1e9,
        per_step / secs / 1e9,
        bw / 1e9,
        bws[0] / 1e9,
        bws[n - 1] / 1e9,
        100.0 * fraction,
        100.0 * lo,
        100.0 * hi,
        rayon::current_num_threads(),
        iters as f64 / n as f64,
        substeps as f64 / n as f64,
    );
    let mean_step = times.iter().sum::<f64>() / n as f64;
    println!(
        "  per-stage split: mean time, share of the mean step, bytes moved, fraction of the \
         roofline (against the median triad); advect velocity and projection run beside fire \
         sources and diffuse scalars, so those four overlap (their shares add up to more than \
         their part of the step) and each one's fraction is over a machine it shares"
    );
    for ((stage, t), b) in Stage::ALL.iter().zip(phases).zip(phase_bytes) {
        println!(
            "  {:<18} {t:>7.3} s  {:>5.1} %  {:>6.2} GB  {:>5.1} %",
            stage.name(),
            100.0 * t / mean_step,
            b / 1e9,
            100.0 * b / t.max(1e-12) / bw
        );
    }
}

fn bench(c: &mut Criterion) {
    let mut triad = Triad::new();
    let (mut s, p, inp, mut sc) = setup();
    let dt = 1.0;
    // Let the plume form so that every stage has work.
    for _ in 0..10 {
        step(&mut s, &p, &inp, &mut sc, dt).expect("step");
    }
    measure("plume forming", 7, (&mut s, &p, &inp, &mut sc), &mut triad);
    // The grown plume at a fixed time (t = 50-57 s: more substeps, more iterations), so that
    // every run measures the same steps.
    while s.time_s < 49.5 {
        step(&mut s, &p, &inp, &mut sc, dt).expect("step");
    }
    measure("plume grown", 7, (&mut s, &p, &inp, &mut sc), &mut triad);
    let mut g = c.benchmark_group("air");
    g.sample_size(10);
    g.measurement_time(std::time::Duration::from_secs(20));
    g.bench_function("step_448x448x32", |b| {
        b.iter(|| step(&mut s, &p, &inp, &mut sc, dt).expect("step"))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
