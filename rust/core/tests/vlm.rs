//! Properties of the assembled and solved vortex lattice.
#![allow(clippy::unwrap_used)] // fixtures are known-good

use morphwing_core::vlm::solver::MIRROR_TOLERANCE;
use morphwing_core::vlm::{
    assemble_normalwash, induced_velocity, total_force_moment, trefftz_drag, Lattice, Mirror, SteadySolver,
};
use morphwing_core::CoreError;
use std::sync::Arc;

/// A swept, tapered, dihedral wing (both halves) of `nc x ns` panels per half.
fn wing(nc: usize, ns: usize) -> (Vec<f64>, Vec<usize>) {
    let mut corners = Vec::new();
    let mut strips = Vec::new();
    let point = |eta: f64, xi: f64| -> [f64; 3] {
        // eta in [-1, 1] across the span, xi in [0, 1] along the chord.
        let y = 3.0 * eta;
        let chord = 1.2 - 0.5 * eta.abs();
        let x_le = -0.6 * eta.abs();
        let z = -0.2 * eta.abs();
        [x_le - xi * chord, y, z]
    };
    for j in 0..2 * ns {
        let ea = -1.0 + j as f64 / ns as f64;
        let eb = -1.0 + (j + 1) as f64 / ns as f64;
        for i in 0..nc {
            let (xa, xb) = (i as f64 / nc as f64, (i + 1) as f64 / nc as f64);
            for p in [point(ea, xa), point(eb, xa), point(ea, xb), point(eb, xb)] {
                corners.extend_from_slice(&p);
            }
            strips.push(j);
        }
    }
    (corners, strips)
}

fn rigid_onset(points: &[f64], v: [f64; 3], w: [f64; 3]) -> Vec<f64> {
    points
        .chunks(3)
        .flat_map(|x| {
            [
                -(v[0] + w[1] * x[2] - w[2] * x[1]),
                -(v[1] + w[2] * x[0] - w[0] * x[2]),
                -(v[2] + w[0] * x[1] - w[1] * x[0]),
            ]
        })
        .collect()
}

fn solver() -> SteadySolver {
    let (c, s) = wing(4, 10);
    SteadySolver::new(Lattice::new(&c, &s, [-1.0, 0.0, 0.0]).unwrap()).unwrap()
}

/// The defining property of the solve: onset plus induced velocity has no
/// component along the normal at any collocation point (docs/physics.md section 5,
/// A Gamma = -(u . n)), checked with the summed kernel, independent of the
/// assembled matrix.
#[test]
fn no_penetration_at_collocation_points() {
    let s = solver();
    let lat = s.lattice();
    let (v, w) = ([30.0, 1.5, 2.0], [0.3, -0.2, 0.1]);
    let xc = lat.collocation_points();
    let sol = s
        .solve(
            &rigid_onset(&xc, v, w),
            &rigid_onset(&lat.force_points(), v, w),
            1.2,
        )
        .unwrap();
    let ind = induced_velocity(lat, &xc, &sol.gamma).unwrap();
    let u = rigid_onset(&xc, v, w);
    let nrm = lat.normals();
    for i in 0..lat.len() {
        let vn: f64 = (0..3)
            .map(|k| (u[3 * i + k] + ind[3 * i + k]) * nrm[3 * i + k])
            .sum();
        assert!(vn.abs() < 1e-11 * 30.0, "panel {i}: normal velocity {vn}");
    }
}

/// A lattice large enough for the pipelined factorization (its matrix
/// assembled in two column blocks, the left block factored while the right
/// one is assembled) holds the matrix assembled in one go, bit for bit, and
/// its solution meets the no-penetration condition (docs/physics.md section 5),
/// checked with the summed kernel.
#[test]
fn pipelined_assembly_solves_the_whole_system() {
    let (c, s) = wing(4, 80);
    let solver = SteadySolver::new(Lattice::new(&c, &s, [-1.0, 0.0, 0.0]).unwrap()).unwrap();
    let lat = solver.lattice();
    let n = lat.len();
    assert_eq!(n, 640);
    let mut a = vec![0.0; n * n];
    assemble_normalwash(lat, &mut a);
    assert_eq!(solver.normalwash().unwrap(), &a[..]);
    let (v, w) = ([30.0, -2.0, 1.5], [0.1, 0.2, -0.3]);
    let xc = lat.collocation_points();
    let u = rigid_onset(&xc, v, w);
    let sol = solver
        .solve(&u, &rigid_onset(&lat.force_points(), v, w), 1.2)
        .unwrap();
    let ind = induced_velocity(lat, &xc, &sol.gamma).unwrap();
    let nrm = lat.normals();
    for i in 0..n {
        let vn: f64 = (0..3)
            .map(|k| (u[3 * i + k] + ind[3 * i + k]) * nrm[3 * i + k])
            .sum();
        assert!(vn.abs() < 1e-11 * 30.0, "panel {i}: normal velocity {vn}");
    }
}

/// The stored velocity influence at the force points reproduces the summed
/// kernel, and the Kutta-Joukowski force uses it: F_i = rho Gamma_i (V_i x l_i).
#[test]
fn local_velocity_and_forces_match_direct_sum() {
    let s = solver();
    let lat = s.lattice();
    let (v, w) = ([25.0, -1.0, 3.0], [0.0, 0.4, 0.0]);
    let xf = lat.force_points();
    let uf = rigid_onset(&xf, v, w);
    let sol = s
        .solve(&rigid_onset(&lat.collocation_points(), v, w), &uf, 1.1)
        .unwrap();
    let ind = induced_velocity(lat, &xf, &sol.gamma).unwrap();
    let l = lat.bound_vectors();
    for i in 0..lat.len() {
        let vl: Vec<f64> = (0..3).map(|k| uf[3 * i + k] + ind[3 * i + k]).collect();
        for k in 0..3 {
            assert!((vl[k] - sol.velocity[3 * i + k]).abs() < 1e-12 * 30.0);
        }
        let li = &l[3 * i..3 * i + 3];
        let f = [
            1.1 * sol.gamma[i] * (vl[1] * li[2] - vl[2] * li[1]),
            1.1 * sol.gamma[i] * (vl[2] * li[0] - vl[0] * li[2]),
            1.1 * sol.gamma[i] * (vl[0] * li[1] - vl[1] * li[0]),
        ];
        for k in 0..3 {
            assert!((f[k] - sol.force[3 * i + k]).abs() < 1e-10 * (1.0 + f[k].abs()));
        }
    }
}

/// Superposition: the rigid-onset fast path (six unit solutions) equals the
/// general solve of the same onset (the system is linear in V_f and omega).
#[test]
fn rigid_superposition_equals_general_solve() {
    let s = solver();
    let lat = s.lattice();
    for (v, w) in [
        ([30.0, 0.0, 2.0], [0.0; 3]),
        ([22.0, 3.0, -1.0], [0.5, -0.3, 0.2]),
    ] {
        let general = s
            .solve(
                &rigid_onset(&lat.collocation_points(), v, w),
                &rigid_onset(&lat.force_points(), v, w),
                1.225,
            )
            .unwrap();
        let mut fast = Default::default();
        s.solve_rigid(v, w, 1.225, &mut fast).unwrap();
        let scale = general.force.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for (a, b) in general.force.iter().zip(&fast.force) {
            assert!((a - b).abs() <= 1e-12 * scale, "{a} vs {b}");
        }
        for (a, b) in general.gamma.iter().zip(&fast.gamma) {
            assert!((a - b).abs() <= 1e-12 * (1.0 + a.abs()));
        }
    }
}

/// Mirror symmetry: a wing symmetric about the x-z plane in symmetric flight
/// has zero side force, rolling and yawing moment to round-off.
#[test]
fn symmetric_wing_has_no_lateral_load() {
    let s = solver();
    let mut sol = Default::default();
    s.solve_rigid([30.0, 0.0, 2.5], [0.0, 0.3, 0.0], 1.225, &mut sol)
        .unwrap();
    let (f, m) = total_force_moment(s.lattice(), &sol.force, [0.0; 3]).unwrap();
    let scale = f[2].abs();
    assert!(f[1].abs() < 1e-12 * scale && m[0].abs() < 1e-12 * scale && m[2].abs() < 1e-12 * scale);
    assert!(f[2] < 0.0, "a positive angle of attack lifts (-z): {f:?}");
}

/// The Trefftz-plane drag of a planar lattice agrees with the near-field
/// Kutta-Joukowski drag (both are the induced drag; Katz and Plotkin 2001,
/// Sec. 12.3) to within the difference of the two estimates.
#[test]
fn trefftz_and_near_field_drag_agree() {
    let (nc, ns) = (4, 24);
    let mut corners = Vec::new();
    let mut strips = Vec::new();
    for j in 0..2 * ns {
        let ya = -4.0 + 8.0 * j as f64 / (2 * ns) as f64;
        let yb = -4.0 + 8.0 * (j + 1) as f64 / (2 * ns) as f64;
        for i in 0..nc {
            let (xa, xb) = (-(i as f64) / nc as f64, -((i + 1) as f64) / nc as f64);
            corners.extend_from_slice(&[xa, ya, 0.0, xa, yb, 0.0, xb, ya, 0.0, xb, yb, 0.0]);
            strips.push(j);
        }
    }
    let s = SteadySolver::new(Lattice::new(&corners, &strips, [-1.0, 0.0, 0.0]).unwrap()).unwrap();
    let mut sol = Default::default();
    let alpha: f64 = 0.05;
    s.solve_rigid(
        [30.0 * alpha.cos(), 0.0, 30.0 * alpha.sin()],
        [0.0; 3],
        1.0,
        &mut sol,
    )
    .unwrap();
    let (f, _) = total_force_moment(s.lattice(), &sol.force, [0.0; 3]).unwrap();
    let near = -(f[0] * alpha.cos() + f[2] * alpha.sin());
    let far = trefftz_drag(s.lattice(), &sol.gamma, 1.0).unwrap();
    assert!(near > 0.0 && far > 0.0);
    assert!((near - far).abs() < 0.03 * far, "near {near} far {far}");
}

/// Bad input is refused with the panel and the reason, never a panic.
#[test]
fn degenerate_panels_are_refused() {
    let (mut c, s) = wing(1, 2);
    // Panel 1: collapse its leading edge (le_b onto le_a).
    let (a, b) = (12, 12 + 3);
    let le_a = [c[a], c[a + 1], c[a + 2]];
    c[b..b + 3].copy_from_slice(&le_a);
    match Lattice::new(&c, &s, [-1.0, 0.0, 0.0]) {
        Err(CoreError::DegeneratePanel { panel: 1, reason }) => assert!(reason.contains("leading edge")),
        other => panic!("expected a degenerate panel 1, got {other:?}"),
    }
    let (mut c, s) = wing(1, 2);
    c[7] = f64::NAN;
    assert!(matches!(
        Lattice::new(&c, &s, [-1.0, 0.0, 0.0]),
        Err(CoreError::NotFinite { index: 7, .. })
    ));
    let (c, s) = wing(1, 2);
    assert!(matches!(
        Lattice::new(&c[..20], &s, [-1.0, 0.0, 0.0]),
        Err(CoreError::Shape { .. })
    ));
    assert!(matches!(
        Lattice::new(&c, &s, [0.0; 3]),
        Err(CoreError::InvalidArgument { .. })
    ));
    // Zero area: all corners on one line.
    let line = [0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.5, 0.0, 0.0, 1.5, 0.0];
    assert!(matches!(
        Lattice::new(&line, &[0], [-1.0, 0.0, 0.0]),
        Err(CoreError::DegeneratePanel { .. })
    ));
}

/// Two identical panels on top of each other make the system singular: the
/// factorization reports it instead of returning garbage.
#[test]
fn coincident_panels_make_a_singular_system() {
    let p = [0.0, 0.0, 0.0, 0.0, 1.0, 0.0, -1.0, 0.0, 0.0, -1.0, 1.0, 0.0];
    let mut c = p.to_vec();
    c.extend_from_slice(&p);
    let lat = Lattice::new(&c, &[0, 1], [-1.0, 0.0, 0.0]).unwrap();
    assert!(matches!(
        SteadySolver::new(lat),
        Err(CoreError::SingularSystem { .. })
    ));
}

/// Two circulation columns on `lat` and the velocities they induce at its
/// force points, summed matrix-free (`3n` per column, component-major).
fn two_column_sums(lat: &Lattice) -> (Vec<f64>, Vec<f64>) {
    let n = lat.len();
    let gamma: Vec<f64> = (0..2 * n).map(|i| ((i * 37) % 11) as f64 - 5.0).collect();
    let fp = lat.force_points();
    let f: [Vec<f64>; 3] = [0, 1, 2].map(|k| fp.chunks(3).map(|p| p[k]).collect());
    let mut out = vec![0.0; 6 * n];
    morphwing_core::vlm::solver::induced_velocity_multi(
        lat,
        [&f[0], &f[1], &f[2]],
        None,
        &gamma,
        2,
        &mut out,
    );
    (gamma, out)
}

/// The chunked multi-column kernel sum equals the single-column summed
/// kernel (two independent evaluations of the same Biot-Savart sums).
#[test]
fn multi_column_kernel_sum_matches_single() {
    let s = solver();
    let lat = s.lattice();
    let n = lat.len();
    let (gamma, out) = two_column_sums(lat);
    let fp = lat.force_points();
    for c in 0..2 {
        let one = induced_velocity(lat, &fp, &gamma[c * n..(c + 1) * n]).unwrap();
        for i in 0..n {
            for k in 0..3 {
                let a = out[c * 3 * n + k * n + i];
                assert!((a - one[3 * i + k]).abs() < 1e-12 * (1.0 + a.abs()));
            }
        }
    }
}

/// The matrix-free sums, and the refitted solutions that use them, do not
/// depend on the number of threads: bit for bit the same on one thread and
/// on four (the cases of a sweep give the same numbers on any worker count).
#[test]
fn sums_are_the_same_on_any_thread_count() {
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let s = solver();
            let (_, mut out) = two_column_sums(s.lattice());
            let (c, strips) = wing(4, 10);
            let moved: Vec<f64> = c
                .iter()
                .enumerate()
                .map(|(i, v)| if i % 3 == 2 { v + 1e-3 } else { *v })
                .collect();
            let refit = s
                .refit(Lattice::new(&moved, &strips, [-1.0, 0.0, 0.0]).unwrap())
                .unwrap();
            let oc = rigid_onset(
                &refit.lattice().collocation_points(),
                [-30.0, 1.0, -2.0],
                [0.1, 0.2, 0.0],
            );
            let of = rigid_onset(
                &refit.lattice().force_points(),
                [-30.0, 1.0, -2.0],
                [0.1, 0.2, 0.0],
            );
            out.extend(refit.solve(&oc, &of, 1.2).unwrap().force);
            out
        })
    };
    assert_eq!(run(1), run(4));
}

#[test]
fn multi_rhs_solve_satisfies_the_system_and_checks_its_input() {
    let s = solver();
    let n = s.lattice().len();
    let k = 3;
    let rhs: Vec<f64> = (0..n * k).map(|i| ((i * 37 % 11) as f64 - 5.0) * 0.1).collect();
    let mut x = rhs.clone();
    s.solve_system_in_place(&mut x, k).unwrap();
    let a = s.normalwash().unwrap(); // column-major n x n
    for c in 0..k {
        for i in 0..n {
            let ax: f64 = (0..n).map(|j| a[j * n + i] * x[c * n + j]).sum();
            assert!(
                (ax - rhs[c * n + i]).abs() < 1e-11,
                "column {c} row {i}: {ax} vs {}",
                rhs[c * n + i]
            );
        }
    }
    let mut short = vec![0.0; n * k - 1];
    assert!(matches!(
        s.solve_system_in_place(&mut short, k),
        Err(CoreError::Shape { .. })
    ));
    let mut bad = rhs.clone();
    bad[4] = f64::NAN;
    assert!(matches!(
        s.solve_system_in_place(&mut bad, k),
        Err(CoreError::NotFinite { .. })
    ));
}

/// The wing with its right half turned by `angle` about the x axis through
/// the root (a hinge at y = 0).
fn hinged(angle: f64) -> (Vec<f64>, Vec<usize>) {
    let (mut c, s) = wing(4, 6);
    let (sn, cs) = angle.sin_cos();
    for p in c.chunks_mut(3) {
        if p[1] > 0.0 {
            let (y, z) = (p[1], p[2]);
            p[1] = cs * y - sn * z;
            p[2] = sn * y + cs * z;
        }
    }
    (c, s)
}

fn max_rel(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    a.iter().zip(b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs())) / scale
}

/// A refitted lattice (a nearby shape solved with borrowed factors, its
/// induced velocities summed without a matrix) gives the solution of its
/// own fresh factorization to round-off: docs/physics.md section 5's system is the
/// new shape's whatever preconditions the refinement. Near shapes keep the
/// borrowed factors; a far one factors itself and is still exact.
#[test]
fn refit_and_rebuild_solve_the_new_shape_exactly() {
    let (c0, s) = hinged(0.0);
    let lat0 = Lattice::new(&c0, &s, [-1.0, 0.0, 0.0]).unwrap();
    let mut solver = Some(SteadySolver::new(lat0).unwrap());
    for (angle, near) in [(1e-6, true), (1e-3, true), (1.4, false)] {
        let (c, s) = hinged(angle);
        let lat = Lattice::new(&c, &s, [-1.0, 0.0, 0.0]).unwrap();
        let onset_c = rigid_onset(&lat.collocation_points(), [-30.0, 1.0, -2.0], [0.1, 0.3, -0.2]);
        let onset_f = rigid_onset(&lat.force_points(), [-30.0, 1.0, -2.0], [0.1, 0.3, -0.2]);
        let fresh = SteadySolver::new(lat.clone())
            .unwrap()
            .solve(&onset_c, &onset_f, 1.2)
            .unwrap();
        let refit = solver.take().unwrap().refit(lat.clone()).unwrap();
        let got = refit.solve(&onset_c, &onset_f, 1.2).unwrap();
        assert_eq!(refit.borrows_factors(), near, "angle {angle}");
        assert!(max_rel(&got.gamma, &fresh.gamma) < 1e-13, "angle {angle}");
        assert!(max_rel(&got.force, &fresh.force) < 1e-13, "angle {angle}");
        let rebuilt = refit.rebuild(lat).unwrap();
        let again = rebuilt.solve(&onset_c, &onset_f, 1.2).unwrap();
        assert!(!rebuilt.is_refit());
        assert!(max_rel(&again.force, &fresh.force) < 1e-13, "angle {angle}");
        solver = Some(rebuilt);
    }
    // A lattice of another size is refused, not solved.
    let (c, s) = wing(4, 5);
    let other = Lattice::new(&c, &s, [-1.0, 0.0, 0.0]).unwrap();
    assert!(matches!(
        solver.unwrap().refit(other),
        Err(CoreError::Shape { .. })
    ));
}

/// A mirror-symmetric lattice solved as its two half systems (vlm::mirror:
/// A commutes with the mirror permutation) gives the whole system's
/// circulations and forces to round-off, for a flow that is not symmetric
/// (sideslip, roll and yaw rates); refitted to a nearby symmetric shape, it
/// stays exact; an asymmetric shape is refused, not solved wrongly.
#[test]
fn mirrored_halves_solve_the_whole_system() {
    let (c, s) = wing(4, 7);
    let lat = Lattice::new(&c, &s, [-1.0, 0.0, 0.0]).unwrap();
    let mirror = Arc::new(Mirror::find(&lat, MIRROR_TOLERANCE).unwrap());
    assert_eq!((mirror.n_symmetric(), mirror.n_antisymmetric()), (28, 28));
    let (v, w) = ([-30.0, 4.0, -2.0], [0.3, 0.1, -0.2]);
    let solve = |lat: &Lattice, s: &SteadySolver| {
        let oc = rigid_onset(&lat.collocation_points(), v, w);
        let of = rigid_onset(&lat.force_points(), v, w);
        s.solve(&oc, &of, 1.1).unwrap()
    };
    let whole = SteadySolver::new(lat.clone()).unwrap();
    let halves = SteadySolver::new_mirrored(lat.clone(), Arc::clone(&mirror)).unwrap();
    let (a, b) = (solve(&lat, &whole), solve(&lat, &halves));
    assert!(max_rel(&b.gamma, &a.gamma) < 1e-13);
    assert!(max_rel(&b.force, &a.force) < 1e-13);
    // a symmetric dihedral change of both halves, refitted
    let (mut c2, s2) = wing(4, 7);
    for p in c2.chunks_mut(3) {
        p[2] += 0.05 * p[1].abs();
    }
    let lat2 = Lattice::new(&c2, &s2, [-1.0, 0.0, 0.0]).unwrap();
    assert!(mirror.holds(&lat2, MIRROR_TOLERANCE));
    let refit = halves.refit(lat2.clone()).unwrap();
    let fresh = SteadySolver::new(lat2.clone()).unwrap();
    assert!(max_rel(&solve(&lat2, &refit).force, &solve(&lat2, &fresh).force) < 1e-13);
    // an odd number of strips: the middle ones are their own images, where
    // the antisymmetric part of the flow still induces sidewash
    let (mut co, mut so) = (Vec::new(), Vec::new());
    for j in 0..5 {
        let (ya, yb) = (-2.5 + j as f64, -1.5 + j as f64);
        for i in 0..3 {
            let (xa, xb) = (-0.4 * i as f64, -0.4 * (i + 1) as f64);
            let p = |x: f64, y: f64| [x - 0.3 * y.abs(), y, -0.1 * y.abs()];
            for q in [p(xa, ya), p(xa, yb), p(xb, ya), p(xb, yb)] {
                co.extend_from_slice(&q);
            }
            so.push(j);
        }
    }
    let lo = Lattice::new(&co, &so, [-1.0, 0.0, 0.0]).unwrap();
    let mo = Arc::new(Mirror::find(&lo, MIRROR_TOLERANCE).unwrap());
    assert_eq!((mo.n_symmetric(), mo.n_antisymmetric()), (9, 6));
    let whole = SteadySolver::new(lo.clone()).unwrap();
    let halves = SteadySolver::new_mirrored(lo.clone(), mo).unwrap();
    let (a, b) = (solve(&lo, &whole), solve(&lo, &halves));
    assert!(max_rel(&b.gamma, &a.gamma) < 1e-13);
    assert!(max_rel(&b.velocity, &a.velocity) < 1e-13);
    assert!(max_rel(&b.force, &a.force) < 1e-13);
    let (c3, s3) = hinged(0.01);
    let lat3 = Lattice::new(&c3, &s3, [-1.0, 0.0, 0.0]).unwrap();
    let m3 = Arc::new(
        Mirror::find(
            &Lattice::new(&hinged(0.0).0, &s3, [-1.0, 0.0, 0.0]).unwrap(),
            MIRROR_TOLERANCE,
        )
        .unwrap(),
    );
    assert!(!m3.holds(&lat3, MIRROR_TOLERANCE));
    assert!(matches!(
        SteadySolver::new_mirrored(lat3, m3),
        Err(CoreError::InvalidArgument { name: "mirror", .. })
    ));
}

/// An incidence in the normals (docs/physics.md section 5, AVL's way of
/// applying a section's incidence): a flat wing whose normals are turned
/// by theta nose up, in a flow along -x, has the right-hand side of the
/// same flat wing at an angle of attack theta, and its circulations divided
/// by cos(theta): a flat lattice induces velocity normal to itself only,
/// which a turned normal sees times cos(theta). The turned normal is unit,
/// tilted back by theta.
#[test]
fn incidence_in_the_normals_is_an_angle_of_attack() {
    let mut corners = Vec::new();
    let mut strips = Vec::new();
    for j in 0..12 {
        let (ya, yb) = (-3.0 + 0.5 * j as f64, -2.5 + 0.5 * j as f64);
        for i in 0..3 {
            let (xa, xb) = (-(i as f64) / 3.0, -((i + 1) as f64) / 3.0);
            corners.extend_from_slice(&[xa, ya, 0.0, xa, yb, 0.0, xb, ya, 0.0, xb, yb, 0.0]);
            strips.push(j);
        }
    }
    let n = strips.len();
    let theta: f64 = 0.05;
    let turned = Lattice::new(&corners, &strips, [-1.0, 0.0, 0.0])
        .unwrap()
        .with_incidence(&vec![theta; n])
        .unwrap();
    let nrm = turned.normals();
    for i in 0..n {
        let v = [nrm[3 * i], nrm[3 * i + 1], nrm[3 * i + 2]];
        assert!(
            (v[0] + theta.sin()).abs() < 1e-15 && v[1].abs() < 1e-15 && (v[2] + theta.cos()).abs() < 1e-15
        );
    }
    let flat = SteadySolver::new(Lattice::new(&corners, &strips, [-1.0, 0.0, 0.0]).unwrap()).unwrap();
    let turned = SteadySolver::new(turned).unwrap();
    let u = 20.0;
    let along_x: Vec<f64> = (0..n).flat_map(|_| [-u, 0.0, 0.0]).collect();
    let at_alpha: Vec<f64> = (0..n)
        .flat_map(|_| [-u * theta.cos(), 0.0, -u * theta.sin()])
        .collect();
    let g_turned = turned.solve(&along_x, &along_x, 1.2).unwrap().gamma;
    let g_alpha = flat.solve(&at_alpha, &at_alpha, 1.2).unwrap().gamma;
    let worst = g_turned
        .iter()
        .zip(&g_alpha)
        .map(|(a, b)| (a * theta.cos() / b - 1.0).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-12, "{worst}");
    assert!(matches!(
        Lattice::new(&corners, &strips, [-1.0, 0.0, 0.0])
            .unwrap()
            .with_incidence(&vec![2.0; n]),
        Err(CoreError::InvalidArgument {
            name: "incidence (rad)",
            ..
        })
    ));
}

/// The finite core of another component's horseshoe (docs/physics.md
/// section 5): away from the legs, as the core shrinks, the cored horseshoe
/// tends to the Biot-Savart one (its relative change ~ (r_c / h)^4); on a
/// trailing leg itself it stays finite.
#[test]
fn cored_horseshoe_tends_to_the_bare_one() {
    use morphwing_core::vlm::kernels::{horseshoe, horseshoe_cored};
    let (a, b, d) = ([0.0, -0.5, 0.0], [0.1, 0.5, 0.05], [-1.0, 0.0, 0.0]);
    let p = [-0.7, 0.3, 0.4];
    let bare = horseshoe(p, a, b, d, 0.0);
    let size = bare.iter().map(|x| x * x).sum::<f64>().sqrt();
    let mut last = f64::INFINITY;
    for rc in [0.1, 0.03, 0.01, 0.003] {
        let v = horseshoe_cored(p, a, b, d, rc);
        let err = (0..3).map(|k| (v[k] - bare[k]).powi(2)).sum::<f64>().sqrt() / size;
        assert!(err < last / 50.0 || err < 1e-12, "rc {rc}: {err} after {last}");
        last = err;
    }
    assert!(last < 1e-7);
    let on_leg = horseshoe_cored([-2.0, 0.5 + 1e-14, 0.05], a, b, d, 0.05);
    assert!(on_leg.iter().all(|x| x.is_finite()));
}

/// Components: the lattice of two surfaces in one component is the lattice
/// as built (the same normal-wash matrix, bit for bit); in two, the entries
/// between them change and those within each do not.
#[test]
fn components_change_only_the_entries_between_them() {
    let (c, s) = wing(2, 3);
    let n = s.len();
    let lat = Lattice::new(&c, &s, [-1.0, 0.0, 0.0]).unwrap();
    let mut plain = vec![0.0; n * n];
    assemble_normalwash(&lat, &mut plain);
    let one = lat.clone().with_components(&vec![7; n], 2.0).unwrap();
    let mut same = vec![0.0; n * n];
    assemble_normalwash(&one, &mut same);
    assert_eq!(plain, same);
    let comp: Vec<u32> = (0..n).map(|i| u32::from(i >= n / 2)).collect();
    let two = lat.with_components(&comp, 2.0).unwrap();
    let mut split = vec![0.0; n * n];
    assemble_normalwash(&two, &mut split);
    for j in 0..n {
        for i in 0..n {
            let (x, y) = (plain[j * n + i], split[j * n + i]);
            if comp[i] == comp[j] {
                assert_eq!(x, y);
            } else {
                assert!((x - y).abs() > 1e-12 * x.abs().max(1e-12), "({i}, {j})");
            }
        }
    }
}

/// A strip that sheds no wake (docs/physics.md section 5, AVL's NOWAKE):
/// its circulations sum to zero in place of its trailing-edge panel's flow
/// tangency, the other panels still see no flow through them; a mirrored
/// solve of the symmetric lattice gives the whole system's circulations.
#[test]
fn a_strip_that_sheds_no_wake_carries_no_net_circulation() {
    let (c, s) = wing(3, 4);
    let n = s.len();
    let lat = Lattice::new(&c, &s, [-1.0, 0.0, 0.0])
        .unwrap()
        .with_no_wake(&vec![true; n])
        .unwrap();
    let sum_rows: Vec<usize> = (0..n).filter(|&i| lat.sum_rows()[i]).collect();
    assert_eq!(sum_rows.len(), 8); // one per strip, its trailing-edge panel
    assert!(sum_rows.iter().all(|&i| i % 3 == 2));
    let onset = rigid_onset(&lat.collocation_points(), [30.0, 0.0, 3.0], [0.0, 0.0, 0.0]);
    let whole = SteadySolver::new(lat.clone()).unwrap();
    let sol = whole.solve(&onset, &onset, 1.2).unwrap();
    let g = &sol.gamma;
    let scale = g.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    for strip in 0..8 {
        let sum: f64 = (0..n).filter(|&i| s[i] == strip).map(|i| g[i]).sum();
        assert!(sum.abs() < 1e-12 * scale, "strip {strip}: {sum}");
    }
    let mirror = Mirror::find(&lat, MIRROR_TOLERANCE).unwrap();
    let halves = SteadySolver::new_mirrored(lat, Arc::new(mirror)).unwrap();
    let gm = halves.solve(&onset, &onset, 1.2).unwrap().gamma;
    for i in 0..n {
        assert!((gm[i] - g[i]).abs() < 1e-10 * scale, "panel {i}");
    }
    // the strips' panels must agree
    let (c, s) = wing(2, 2);
    let mut flags = vec![false; s.len()];
    flags[0] = true;
    let err = Lattice::new(&c, &s, [-1.0, 0.0, 0.0])
        .unwrap()
        .with_no_wake(&flags);
    assert!(matches!(err, Err(CoreError::InvalidArgument { .. })));
}
