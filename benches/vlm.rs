//! Criterion benchmarks of the vortex-lattice core, sized by panel count:
//! assembly of the influence matrices, LU factorization, a cold solve
//! (assembly + factorization + forces), and a new onset on a factored lattice.
//!
//! Run with `cargo bench --bench vlm`. The wing is rectangular, aspect ratio 8,
//! with 8 chordwise panels (4 below 200 panels) and the rest spanwise.

#![allow(clippy::expect_used)] // a benchmark may stop on a broken fixture

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use morphwing_core::vlm::{assemble_normalwash, assemble_velocity, Lattice, SteadySolver};
use std::hint::black_box;

/// A flat rectangular wing of span 8 m and chord 1 m with about `n` panels.
pub fn rectangular_wing(n: usize) -> (Vec<f64>, Vec<usize>) {
    let nc = if n < 200 { 4 } else { 8 };
    let ns = n / nc;
    let (span, chord) = (8.0, 1.0);
    let mut corners = Vec::with_capacity(ns * nc * 12);
    let mut strips = Vec::with_capacity(ns * nc);
    for j in 0..ns {
        let ya = -span / 2.0 + span * j as f64 / ns as f64;
        let yb = -span / 2.0 + span * (j + 1) as f64 / ns as f64;
        for i in 0..nc {
            let xl = -chord * i as f64 / nc as f64;
            let xt = -chord * (i + 1) as f64 / nc as f64;
            corners.extend_from_slice(&[xl, ya, 0.0, xl, yb, 0.0, xt, ya, 0.0, xt, yb, 0.0]);
            strips.push(j);
        }
    }
    (corners, strips)
}

fn onset(points: &[f64], alpha: f64) -> Vec<f64> {
    let v = [-alpha.cos(), 0.0, -alpha.sin()];
    points.chunks(3).flat_map(|_| v).collect()
}

const SIZES: [usize; 5] = [100, 400, 800, 1600, 3200];

fn bench_vlm(c: &mut Criterion) {
    let mut g = c.benchmark_group("vlm");
    g.sample_size(20);
    for &n in &SIZES {
        let (corners, strips) = rectangular_wing(n);
        let lat = Lattice::new(&corners, &strips, [-1.0, 0.0, 0.0]).expect("valid wing");
        let n = lat.len();
        g.throughput(Throughput::Elements((n * n) as u64));
        let mut a = vec![0.0; n * n];
        g.bench_with_input(BenchmarkId::new("assemble_normalwash", n), &n, |b, _| {
            b.iter(|| assemble_normalwash(black_box(&lat), &mut a))
        });
        let fp = lat.force_points();
        let fx: Vec<f64> = fp.chunks(3).map(|p| p[0]).collect();
        let fy: Vec<f64> = fp.chunks(3).map(|p| p[1]).collect();
        let fz: Vec<f64> = fp.chunks(3).map(|p| p[2]).collect();
        let mut w = vec![0.0; 3 * n * n];
        g.bench_with_input(BenchmarkId::new("assemble_velocity", n), &n, |b, _| {
            b.iter(|| assemble_velocity(black_box(&lat), [&fx, &fy, &fz], None, &mut w))
        });
        assemble_normalwash(&lat, &mut a);
        g.bench_with_input(BenchmarkId::new("factor", n), &n, |b, _| {
            b.iter(|| black_box(morphwing_core::vlm::linear::MixedLu::new(a.clone(), n)))
        });
        let a32: Vec<f32> = a.iter().map(|&x| x as f32).collect();
        g.bench_with_input(BenchmarkId::new("factor_f32", n), &n, |b, _| {
            b.iter(|| {
                let mut m = a32.clone();
                let mut fwd = vec![0usize; n];
                let mut bwd = vec![0usize; n];
                let par = faer::Par::Seq;
                let mut buf = faer::dyn_stack::MemBuffer::new(
                    faer::linalg::lu::partial_pivoting::factor::lu_in_place_scratch::<usize, f32>(
                        n,
                        n,
                        par,
                        Default::default(),
                    ),
                );
                faer::linalg::lu::partial_pivoting::factor::lu_in_place(
                    faer::MatMut::from_column_major_slice_mut(&mut m, n, n),
                    &mut fwd,
                    &mut bwd,
                    par,
                    faer::dyn_stack::MemStack::new(&mut buf),
                    Default::default(),
                );
                black_box(m)
            })
        });
        if n <= 1600 {
            g.bench_with_input(BenchmarkId::new("cold_solve", n), &n, |b, _| {
                b.iter(|| {
                    let s = SteadySolver::new(black_box(lat.clone())).expect("solvable");
                    let uc = onset(&s.lattice().collocation_points(), 0.08);
                    let uf = onset(&fp, 0.08);
                    black_box(s.solve(&uc, &uf, 1.225).expect("solves"))
                })
            });
        }
        let s = SteadySolver::new(lat.clone()).expect("solvable");
        let uc = onset(&s.lattice().collocation_points(), 0.08);
        let uf = onset(&fp, 0.08);
        let mut out = morphwing_core::vlm::Solution::default();
        s.solve_rigid([30.0, 0.0, 2.0], [0.0; 3], 1.225, &mut out)
            .expect("solves");
        g.bench_with_input(BenchmarkId::new("new_rigid_onset", n), &n, |b, _| {
            b.iter(|| {
                s.solve_rigid(black_box([30.0, 0.5, 2.4]), [0.1, 0.0, 0.0], 1.225, &mut out)
                    .expect("solves")
            })
        });
        let mut rhs = vec![1.0; n];
        g.bench_with_input(BenchmarkId::new("lu_solve", n), &n, |b, _| {
            b.iter(|| s.solve_gamma_in_place(black_box(&mut rhs)))
        });
        g.bench_with_input(BenchmarkId::new("new_onset", n), &n, |b, _| {
            b.iter(|| black_box(s.solve(black_box(&uc), &uf, 1.225).expect("solves")))
        });
        // 12 unit onsets (6 rigid + 6 joint rates, as for the gull-wing): a
        // new state of a shape that stays put is their superposition.
        let k = 12;
        let (mut bc, mut bf) = (Vec::with_capacity(3 * n * k), Vec::with_capacity(3 * n * k));
        for u in 0..k {
            let a = 0.01 * (u as f64 + 1.0);
            bc.extend(onset(&s.lattice().collocation_points(), a));
            bf.extend(onset(&fp, a));
        }
        let basis = s.basis(&bc, &bf, k).expect("basis");
        let coefficients: Vec<f64> = (0..k).map(|u| 1.0 / (u as f64 + 1.0)).collect();
        g.bench_with_input(BenchmarkId::new("superposed_onset_12", n), &n, |b, _| {
            b.iter(|| {
                s.solve_basis(&basis, black_box(&coefficients), 1.225, &mut out)
                    .expect("solves")
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench_vlm);
criterion_main!(benches);
