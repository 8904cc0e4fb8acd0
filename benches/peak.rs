//! The vortex lattice against the machine's floating-point peak, in one run.
//!
//! `cargo bench --bench peak` measures, on the flat rectangular wing of
//! `benches/vlm.rs` (8 chordwise panels):
//!
//! * the peak: the rate of a large matrix product (faer's gemm, 1536^3, on
//!   all threads) in f64 and f32, the fastest dense kernel this machine
//!   runs, beside the nominal rate (cores x clock x 32 f64 flops per cycle
//!   for two AVX-512 FMA units, 64 f32; the clock from /proc/cpuinfo), the
//!   bounds also printed at the nominal rate;
//! * the assembly of the normal-wash matrix: time per influence
//!   coefficient, and its rate counting [`FLOPS_PER_COEFFICIENT`] per
//!   horseshoe (square roots and the division counted as one flop each,
//!   which flatters the bound: they cost several);
//! * the cold solve (geometry to panel forces: both influence matrices, the
//!   f32 factorization, the refined solve, the forces) against the time the
//!   measured peak allows for its two assemblies at the f64 rate plus the
//!   factorization (2/3 n^3) at the f32 rate (the precision it is done in);
//!   and, for reference, against the bound of a double-precision solve
//!   (the factorization at the f64 rate), which the refined f32 solve
//!   matches in accuracy.
//!
//! The peak is re-measured for each size, in blocks with the cold solves
//! (two products of each precision, 5 ms of untimed solves, five timed
//! ones), so
//! that each ratio compares times taken in the same state of a machine whose
//! speed drifts (a shared VM: 30 to 50 % between minutes); a row shows the
//! medians over its blocks, its ratios the median of the blocks' ratios.

#![allow(clippy::expect_used)] // a benchmark may stop on a broken fixture

use faer::{Accum, MatMut, MatRef, Par};
use morphwing_core::vlm::{assemble_normalwash, Lattice, SteadySolver};
use std::hint::black_box;
use std::time::Instant;

/// Floating-point operations of one horseshoe influence coefficient (the
/// fused kernel of `vlm::kernels::horseshoe` and the normal projection,
/// counted by hand: 3 differences and 3 cross products of 3-vectors, 9 dot
/// products, the numerators and denominators of the three legs, one
/// reciprocal shared by the legs, their scaling and the sum).
pub const FLOPS_PER_COEFFICIENT: f64 = 150.0;

fn rectangular_wing(n: usize) -> (Vec<f64>, Vec<usize>) {
    let nc = 8;
    let ns = n / nc;
    let mut corners = Vec::with_capacity(ns * nc * 12);
    let mut strips = Vec::with_capacity(ns * nc);
    for j in 0..ns {
        let ya = -4.0 + 8.0 * j as f64 / ns as f64;
        let yb = -4.0 + 8.0 * (j + 1) as f64 / ns as f64;
        for i in 0..nc {
            let xl = -(i as f64) / nc as f64;
            let xt = -((i + 1) as f64) / nc as f64;
            corners.extend_from_slice(&[xl, ya, 0.0, xl, yb, 0.0, xt, ya, 0.0, xt, yb, 0.0]);
            strips.push(j);
        }
    }
    (corners, strips)
}

/// Median seconds of `reps` runs of `f`, after one untimed run.
fn median(mut f: impl FnMut(), reps: usize) -> f64 {
    f();
    median_of(
        (0..reps)
            .map(|_| {
                let t0 = Instant::now();
                f();
                t0.elapsed().as_secs_f64()
            })
            .collect(),
    )
}

/// One 1536^3 matrix product (faer gemm, all threads) of the element type
/// `T`, timed repeatedly: [`Gemm::time`] is one product's seconds.
struct Gemm<T> {
    n: usize,
    a: Vec<T>,
    c: Vec<T>,
}

impl<T: faer::traits::ComplexField + Copy + From<f32>> Gemm<T> {
    fn new(n: usize) -> Self {
        let a: Vec<T> = (0..n * n).map(|i| T::from(((i % 7) as f32) * 0.1)).collect();
        let c = vec![T::from(0.0); n * n];
        let mut g = Self { n, a, c };
        g.time(); // warm up
        g
    }

    fn time(&mut self) -> f64 {
        let n = self.n;
        let t0 = Instant::now();
        faer::linalg::matmul::matmul(
            MatMut::from_column_major_slice_mut(&mut self.c, n, n),
            Accum::Replace,
            MatRef::from_column_major_slice(&self.a, n, n),
            MatRef::from_column_major_slice(&self.a, n, n),
            T::from(1.0),
            Par::rayon(0),
        );
        black_box(&self.c);
        t0.elapsed().as_secs_f64()
    }

    fn flops(&self) -> f64 {
        2.0 * (self.n as f64).powi(3)
    }
}

fn median_of(mut t: Vec<f64>) -> f64 {
    t.sort_by(f64::total_cmp);
    t[t.len() / 2]
}

fn clock_hz() -> Option<f64> {
    let info = std::fs::read_to_string("/proc/cpuinfo").ok()?;
    let line = info.lines().find(|l| l.starts_with("cpu MHz"))?;
    let mhz: f64 = line.split(':').nth(1)?.trim().parse().ok()?;
    Some(mhz * 1e6)
}

fn main() {
    let threads = rayon::current_num_threads();
    let mut gemm64 = Gemm::<f64>::new(1536);
    let mut gemm32 = Gemm::<f32>::new(1536);
    println!("machine: {threads} threads");
    let nominal = clock_hz().map(|hz| (hz, threads as f64 * hz * 32.0));
    if let Some((hz, nominal)) = nominal {
        println!(
            "nominal peak f64: {:.1} Gflop/s ({:.2} GHz x 32 flop/cycle x {threads})",
            nominal * 1e-9,
            hz * 1e-9
        );
    }
    println!(
        "peak: a 1536^3 gemm on all threads, timed in blocks with the cold solves (the VM's \
         speed drifts; each block's ratio is of its own medians, the median ratio shown)"
    );
    println!();
    println!("| panels | assembly per coefficient | assembly rate | of gemm peak | cold solve | gemm f64 / f32 | peak-rate bound | cold / bound | f64 bound | cold / f64 bound |");
    println!("|---|---|---|---|---|---|---|---|---|---|");
    let mut peaks64 = Vec::new();
    let mut colds = Vec::new();
    for n in [200usize, 400, 800, 1600] {
        let (corners, strips) = rectangular_wing(n);
        let lat = Lattice::new(&corners, &strips, [-1.0, 0.0, 0.0]).expect("valid wing");
        let n = lat.len();
        let mut a = vec![0.0; n * n];
        let t_asm = median(|| assemble_normalwash(black_box(&lat), &mut a), 20);
        let per = t_asm / (n * n) as f64;
        let rate = FLOPS_PER_COEFFICIENT / per;
        let uc: Vec<f64> = (0..n).flat_map(|_| [-30.0, 0.0, -2.0]).collect();
        let cold = || {
            let t0 = Instant::now();
            let s = SteadySolver::new(lat.clone()).expect("solvable");
            black_box(s.solve(&uc, &uc, 1.225).expect("solves"));
            t0.elapsed().as_secs_f64()
        };
        // Blocks of: two products of each precision, untimed solves (5 ms of
        // them, at least one: after a product the solves run slower for a
        // few ms, its caches and clock to recover), then timed solves; each
        // block's ratio from its own medians.
        let (blocks, solves) = if n > 1000 { (3, 3) } else { (5, 5) };
        let n3 = (n as f64).powi(3);
        let (mut block_colds, mut p64s, mut p32s, mut ratios, mut ratios64) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for _ in 0..blocks {
            let peak64 = gemm64.flops() / median_of((0..2).map(|_| gemm64.time()).collect());
            let peak32 = gemm32.flops() / median_of((0..2).map(|_| gemm32.time()).collect());
            let mut warm = 0.0;
            while warm < 5e-3 {
                warm += cold();
            }
            let t = median_of((0..solves).map(|_| cold()).collect());
            // Two assemblies (normal wash, velocity at the force points) at
            // the f64 peak, the factorization at the f32 peak.
            let assembly = 2.0 * FLOPS_PER_COEFFICIENT * (n * n) as f64 / peak64;
            ratios.push(t / (assembly + 2.0 / 3.0 * n3 / peak32));
            ratios64.push(t / (assembly + 2.0 / 3.0 * n3 / peak64));
            block_colds.push(t);
            p64s.push(peak64);
            p32s.push(peak32);
        }
        let (t_cold, peak64, peak32) = (median_of(block_colds), median_of(p64s), median_of(p32s));
        peaks64.push(peak64);
        colds.push((n, t_cold));
        let assembly = 2.0 * FLOPS_PER_COEFFICIENT * (n * n) as f64 / peak64;
        let bound = assembly + 2.0 / 3.0 * n3 / peak32;
        let bound64 = assembly + 2.0 / 3.0 * n3 / peak64;
        println!(
            "| {n} | {:.2} ns | {:.1} Gflop/s | {:.0}% | {:.2} ms | {:.1} / {:.1} Gflop/s | {:.2} ms | {:.2} | {:.2} ms | {:.2} |",
            per * 1e9,
            rate * 1e-9,
            100.0 * rate / peak64,
            t_cold * 1e3,
            peak64 * 1e-9,
            peak32 * 1e-9,
            bound * 1e3,
            median_of(ratios),
            bound64 * 1e3,
            median_of(ratios64)
        );
    }
    if let Some((_, nominal)) = nominal {
        println!();
        println!(
            "gemm reached {:.0}% of the nominal f64 peak (median over the sizes)",
            100.0 * median_of(peaks64) / nominal
        );
        // The same bounds at the nominal rates (f32: twice the f64 lanes).
        println!();
        println!("| panels | cold solve | nominal bound, f32 factorization | cold / bound | nominal bound, f64 factorization | cold / bound |");
        println!("|---|---|---|---|---|---|");
        for (n, t) in colds {
            let assembly = 2.0 * FLOPS_PER_COEFFICIENT * (n * n) as f64 / nominal;
            let lu = 2.0 / 3.0 * (n as f64).powi(3) / nominal;
            let (b32, b64) = (assembly + 0.5 * lu, assembly + lu);
            println!(
                "| {n} | {:.2} ms | {:.2} ms | {:.2} | {:.2} ms | {:.2} |",
                t * 1e3,
                b32 * 1e3,
                t / b32,
                b64 * 1e3,
                t / b64
            );
        }
    }
}
