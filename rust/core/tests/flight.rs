//! The flight kernel: its fast paths against its from-scratch baseline and
//! against the state derivative assembled from the core's parts.
#![allow(clippy::unwrap_used)] // fixtures are known-good

use morphwing_core::flight::{
    Actuators, AeroModel, Flight, FlightEvaluation, FlightOptions, LatticeOptions, Loads, Panels,
    Surroundings,
};
use morphwing_core::model::{Joint, JointKind, Model};
use morphwing_core::CoreError;

/// A fuselage (root) carrying a centre panel row, and two wing halves
/// hinged along x at y = +-0.5, each with 4 x 6 panels; point masses on all
/// three bodies.
fn aircraft() -> (Model, Panels) {
    let joints = [
        Joint {
            kind: JointKind::Revolute,
            axis: [1.0, 0.0, 0.0],
            origin: [0.0, -0.5, 0.0],
        },
        Joint {
            kind: JointKind::Revolute,
            axis: [1.0, 0.0, 0.0],
            origin: [0.0, 0.5, 0.0],
        },
    ];
    let bodies = [0, 0, 1, 1, 2, 2];
    let masses = [20.0, 10.0, 3.0, 2.0, 3.0, 2.0];
    let pos = [
        [0.3, 0.0, 0.05],
        [-1.0, 0.0, 0.0],
        [-0.2, -1.2, 0.0],
        [-0.3, -2.0, 0.01],
        [-0.2, 1.2, 0.0],
        [-0.3, 2.0, 0.01],
    ];
    let model = Model::new(&[0, 0, 0], &joints, &bodies, &masses, &pos).unwrap();
    let (mut corners, mut strips, mut body) = (Vec::new(), Vec::new(), Vec::new());
    let mut strip = 0;
    for (y0, y1, b, ns) in [(-2.5, -0.5, 1, 6), (-0.5, 0.5, 0, 2), (0.5, 2.5, 2, 6)] {
        for j in 0..ns {
            let ya = y0 + (y1 - y0) * j as f64 / ns as f64;
            let yb = y0 + (y1 - y0) * (j + 1) as f64 / ns as f64;
            for i in 0..4 {
                let (xa, xb) = (-0.25 * i as f64, -0.25 * (i + 1) as f64);
                let p = |x: f64, y: f64| [x - 0.1 * y.abs(), y, 0.0];
                for c in [p(xa, ya), p(xa, yb), p(xb, ya), p(xb, yb)] {
                    corners.extend_from_slice(&c);
                }
                strips.push(strip);
                body.push(b);
            }
            strip += 1;
        }
    }
    let panels = Panels {
        corners0: corners,
        strips,
        body,
        trailing: [-1.0, 0.0, 0.0],
        incidence: Vec::new(),
        placement: Vec::new(),
        component: Vec::new(),
        no_wake: Vec::new(),
        chord_legs: Vec::new(),
    };
    (model, panels)
}

fn flight_options() -> FlightOptions {
    FlightOptions {
        gravity: true,
        hessian: true,
        drag_area: 0.05,
        reference_point: [0.0; 3],
        thrust_point: [-1.0, 0.0, 0.0],
        thrust_direction: [1.0, 0.0, 0.0],
    }
}

fn options(reuse: bool) -> LatticeOptions {
    LatticeOptions {
        reuse,
        shape_tolerance: 0.0,
        interpolate: false,
        interpolation_step: 0.0,
    }
}

/// The quasi-steady kernel of the fixture.
fn kernel(model: Model, panels: Option<Panels>, lattice: LatticeOptions) -> Result<Flight, CoreError> {
    Flight::new(model, panels, AeroModel::QuasiSteady(lattice), flight_options())
}

fn state(q: [f64; 2], qd: [f64; 2], v: [f64; 3]) -> Vec<f64> {
    let mut x = vec![0.0, 0.0, -1000.0, 0.99, 0.05, 0.1, 0.02];
    x.extend_from_slice(&v);
    x.extend_from_slice(&[0.1, -0.2, 0.05]);
    x.extend_from_slice(&q);
    x.extend_from_slice(&qd);
    x
}

fn rel(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    a.iter().zip(b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs())) / scale
}

/// One evaluation by two kernels: the largest difference of the derivative,
/// the panel forces and the generalized forces, relative to each one's
/// largest value.
fn difference(fast: &mut Flight, slow: &mut Flight, x: &[f64], qdd: &[f64], env: &Surroundings) -> f64 {
    let (mut a, mut b) = (FlightEvaluation::default(), FlightEvaluation::default());
    fast.evaluate(x, qdd, env, true, &mut a).unwrap();
    slow.evaluate(x, qdd, env, true, &mut b).unwrap();
    let (ga, gb) = (a.joint_loads.as_ref().unwrap(), b.joint_loads.as_ref().unwrap());
    rel(&a.dx, &b.dx)
        .max(rel(fast.panel_forces(), slow.panel_forces()))
        .max(rel(&ga.total, &gb.total))
        .max(rel(&ga.aero, &gb.aero))
}

/// Along a morphing sequence (a new shape at every other evaluation, each
/// evaluated twice as by the two stages of a Runge-Kutta half step, then a
/// shape held for many evaluations), the reusing kernel (refitted lattices,
/// unit solutions, superposition) and the baseline that assembles, factors
/// and solves every evaluation from scratch agree to 1e-12 of each
/// quantity's largest value: the derivative, the panel forces and the
/// generalized forces (docs/physics.md sections 3, 5, 6; the fast paths solve the
/// same system).
#[test]
fn reuse_equals_the_from_scratch_baseline() {
    let (model, panels) = aircraft();
    let mut fast = kernel(model.clone(), Some(panels.clone()), options(true)).unwrap();
    let mut slow = kernel(model, Some(panels), options(false)).unwrap();
    let env = Surroundings {
        density: 1.1,
        thrust: 40.0,
        extra: Loads {
            force: [1.0, 2.0, -3.0],
            moment: [0.1, 0.0, 0.2],
        },
    };
    let mut worst: f64 = 0.0;
    for step in 0..40 {
        let t = step as f64 * 0.01;
        let hold = step >= 20;
        let s = if hold { 0.2 } else { t };
        // mirror-symmetric shapes first (solved as two half systems), then
        // asymmetric ones (the whole system), then a held symmetric one
        let skew = if (10..20).contains(&step) { 1e-4 * s } else { 0.0 };
        let q = [0.5 * s, -0.5 * s + skew];
        let qd = if hold { [0.0, 0.0] } else { [0.5, -0.5] };
        for k in 0..2 {
            let x = state(q, qd, [40.0 + k as f64, 0.5 * t, 2.0]);
            let qdd = [3.0 * t, -2.0];
            worst = worst.max(difference(&mut fast, &mut slow, &x, &qdd, &env));
        }
    }
    assert!(worst < 1e-12, "largest relative difference {worst:e}");
    let sf = fast.stats();
    assert_eq!(slow.stats().factorizations, 80);
    assert!(sf.factorizations + sf.refits == 21 && sf.refits > 0, "{sf:?}");
    assert!(sf.superposed == 80 && sf.bases >= 21, "{sf:?}");
    assert_eq!(sf.mirrored, 11, "{sf:?}"); // 10 symmetric shapes and the held one
    assert_eq!(slow.stats().mirrored, 0);
}

/// Air, thrust and no further loads.
fn cruise() -> Surroundings {
    Surroundings {
        density: 1.1,
        thrust: 40.0,
        extra: Loads::default(),
    }
}

/// The reusing kernel with interpolation between exact shapes, as shipped.
fn interpolating() -> LatticeOptions {
    LatticeOptions {
        shape_tolerance: 1e-12,
        interpolate: true,
        interpolation_step: 1e-4,
        ..options(true)
    }
}

/// A damped step response from rest, `1 - e^(-zeta w t) (cos(wd t) +
/// zeta w / wd sin(wd t))`, and its rate (docs/physics.md section 4's actuator).
fn step_response(t: f64, w: f64, zeta: f64) -> (f64, f64) {
    let (a, wd) = (zeta * w, w * (1.0 - zeta * zeta).sqrt());
    let e = (-a * t).exp();
    let phi = 1.0 - e * ((wd * t).cos() + a / wd * (wd * t).sin());
    let rate = e * (a * a / wd + wd) * (wd * t).sin();
    (phi, rate)
}

/// Shapes interpolated from exact ones (`morphwing_core::shapes`) give
/// what exact solutions of every shape give, to 1e-10 of each quantity's
/// largest value (the interpolants' own error estimates are 1e-12): the
/// derivative, the panel forces and the generalized forces, along straight
/// paths of the joints (both wings folding in proportion, as mirror images
/// or not: the segments along the path, on the half systems or the whole)
/// and along a curved one (the wings on actuators of different bandwidth,
/// the settling stencil).
#[test]
fn interpolated_shapes_equal_exact_ones() {
    let (model, panels) = aircraft();
    let (env, interp) = (cruise(), interpolating());
    let exact = LatticeOptions {
        shape_tolerance: 1e-12,
        ..options(true)
    };
    // (bandwidth of the right wing, its amplitude, straight path): the
    // wings folding as mirror images, folding asymmetrically in proportion
    // (the whole system solved), on actuators of different bandwidth.
    for (w2, a2, straight) in [(10.0, 0.6, true), (10.0, 0.3, true), (14.0, 0.6, false)] {
        let mut fast = kernel(model.clone(), Some(panels.clone()), interp).unwrap();
        let mut slow = kernel(model.clone(), Some(panels.clone()), exact).unwrap();
        let mut worst: f64 = 0.0;
        let shapes = 800;
        for i in 0..shapes {
            let t = 0.0025 * i as f64;
            let (p1, r1) = step_response(t, 10.0, 0.8);
            let (p2, r2) = step_response(t, w2, 0.8);
            let (q, qd) = ([0.6 * p1, -a2 * p2], [0.6 * r1, -a2 * r2]);
            for k in 0..2 {
                let x = state(q, qd, [40.0 + k as f64, 0.5, 2.0]);
                let qdd = [1.0, -2.0];
                worst = worst.max(difference(&mut fast, &mut slow, &x, &qdd, &env));
            }
        }
        let sf = fast.stats();
        assert!(
            worst < 1e-10,
            "straight {straight}: largest relative difference {worst:e}, {sf:?}"
        );
        // Exact shapes: the segments' nodes (13 each), or the curve's shapes
        // until it settles and the stencils (7 each).
        let exact_shapes = sf.factorizations + sf.refits;
        if straight {
            assert!(sf.segments >= 1 && sf.interpolants == 0, "{sf:?}");
            assert!(
                exact_shapes <= 13 * (sf.segments + sf.segments_rejected) + 3,
                "{sf:?}"
            );
        } else {
            assert!(sf.segments == 0 && sf.interpolants >= 1, "{sf:?}");
            assert!(exact_shapes < shapes * 2 / 3, "{sf:?}");
        }
        assert!(sf.interpolated > shapes / 4, "{sf:?}");
    }
}

/// A shape held over many evaluations takes its lattice loads from their
/// quadratic form in the unit coefficients (the Kutta-Joukowski forces
/// summed per pair of units) and its panel forces only when asked for: the
/// same derivative and panel forces as a superposition at every evaluation
/// and as the from-scratch baseline, to 1e-12, for an exact shape and for an
/// interpolated one.
#[test]
fn held_shapes_load_from_their_quadratic_form() {
    let (model, panels) = aircraft();
    let (env, interp) = (cruise(), interpolating());
    for opts in [interp, options(true)] {
        let mut fast = kernel(model.clone(), Some(panels.clone()), opts).unwrap();
        let mut slow = kernel(model.clone(), Some(panels.clone()), options(false)).unwrap();
        let (mut a, mut b) = (FlightEvaluation::default(), FlightEvaluation::default());
        // Move along a straight path (interpolated with `interp`), then hold.
        let mut worst: f64 = 0.0;
        for i in 0..60 {
            let t = 0.0025 * i.min(40) as f64;
            let (p, r) = step_response(t, 10.0, 0.8);
            let rate = if i < 40 { r } else { 0.0 };
            let x = state(
                [0.6 * p, -0.6 * p],
                [0.6 * rate, -0.6 * rate],
                [40.0 + 0.1 * i as f64, 0.5, 2.0],
            );
            let qdd = [1.0, -2.0];
            fast.evaluate(&x, &qdd, &env, false, &mut a).unwrap();
            slow.evaluate(&x, &qdd, &env, false, &mut b).unwrap();
            worst = worst.max(rel(&a.dx, &b.dx));
            if i % 7 == 0 {
                worst = worst.max(rel(fast.panel_forces(), slow.panel_forces()));
                worst = worst.max(rel(fast.circulation(), slow.circulation()));
            }
        }
        assert!(
            worst < 1e-12,
            "{opts:?}: largest relative difference {worst:e}, {:?}",
            fast.stats()
        );
    }
}

/// The derivative equals docs/physics.md section 3's equations written out from the
/// model's mass sums in vacuum: m (Vdot + omega x V) + m omegadot x dr_cm =
/// m g + F1 + F2 + F4 (the translational equation, checked through its
/// residual with the solved accelerations).
#[test]
fn vacuum_derivative_satisfies_the_translational_equation() {
    let (model, _) = aircraft();
    let mut k = Flight::new(model.clone(), None, AeroModel::None, flight_options()).unwrap();
    let x = state([0.3, -0.2], [1.0, 0.4], [40.0, 1.0, 2.0]);
    let qdd = [2.0, -1.0];
    let mut out = FlightEvaluation::default();
    let env = Surroundings::default();
    k.evaluate(&x, &qdd, &env, false, &mut out).unwrap();
    let s = model
        .mass_sums(&morphwing_core::model::Configuration {
            q: &x[13..15],
            qdot: &x[15..17],
            qddot: &qdd,
        })
        .unwrap();
    let cross = |a: [f64; 3], b: [f64; 3]| {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    };
    let (v, w) = ([x[7], x[8], x[9]], [x[10], x[11], x[12]]);
    let wv = cross(w, v);
    let wdr = cross(out.omega_dot, s.first_moment);
    let [f1, f2, _, f4] = out.morphing_force;
    for i in 0..3 {
        let lhs = s.mass * (out.velocity_dot[i] + wv[i]) + wdr[i];
        let rhs = s.mass * out.gravity[i] + f1[i] + f2[i] + f4[i];
        assert!((lhs - rhs).abs() < 1e-11 * s.mass * 9.81, "{i}: {lhs} {rhs}");
    }
}

/// Bad input is an error that names it, never a panic.
#[test]
fn bad_input_is_refused() {
    let (model, panels) = aircraft();
    let mut k = kernel(model.clone(), Some(panels.clone()), options(true)).unwrap();
    let mut out = FlightEvaluation::default();
    let env = Surroundings {
        density: 1.0,
        ..Default::default()
    };
    let short = vec![0.0; 10];
    assert!(matches!(
        k.evaluate(&short, &[0.0, 0.0], &env, false, &mut out),
        Err(CoreError::Shape { name: "state", .. })
    ));
    let mut x = state([0.0, 0.0], [0.0, 0.0], [40.0, 0.0, 0.0]);
    x[8] = f64::NAN;
    assert!(matches!(
        k.evaluate(&x, &[0.0, 0.0], &env, false, &mut out),
        Err(CoreError::NotFinite {
            name: "state",
            index: 8,
            ..
        })
    ));
    let x = state([0.0, 0.0], [0.0, 0.0], [40.0, 0.0, 0.0]);
    let neg = Surroundings {
        density: -1.0,
        ..Default::default()
    };
    assert!(matches!(
        k.evaluate(&x, &[0.0, 0.0], &neg, false, &mut out),
        Err(CoreError::InvalidArgument { name: "density", .. })
    ));
    let step = LatticeOptions {
        interpolation_step: -1e-4,
        ..options(true)
    };
    assert!(matches!(
        kernel(model.clone(), Some(panels.clone()), step),
        Err(CoreError::InvalidArgument {
            name: "interpolation_step",
            ..
        })
    ));
    let mut bad = panels;
    bad.body[3] = 7;
    assert!(matches!(
        kernel(model, Some(bad), options(true)),
        Err(CoreError::InvalidArgument {
            name: "panel body",
            ..
        })
    ));
}

/// The actuator law of docs/physics.md section 4 by hand, and its limits: no
/// acceleration beyond the rate limit or outward at an angle limit.
#[test]
fn actuators_follow_the_second_order_law_within_their_limits() {
    let inf = f64::INFINITY;
    let a = Actuators::new(
        &[10.0, 10.0, 10.0],
        &[0.7, 0.7, 0.7],
        &[-1.0, -1.0, -inf],
        &[1.0, 1.0, inf],
        &[2.0, 2.0, inf],
    )
    .unwrap();
    let mut out = [0.0; 3];
    // free: -2 zeta w qd - w^2 (q - qc); at the rate limit, pushing further; at the angle limit, outward
    a.accelerations(&[0.1, 0.0, 1.0], &[0.5, 2.0, 0.0], &[0.3, 1.0, 5.0], &mut out)
        .unwrap();
    assert!((out[0] - (-2.0 * 0.7 * 10.0 * 0.5 - 100.0 * (0.1 - 0.3))).abs() < 1e-12);
    assert_eq!(out[1], 0.0); // qd at +rate_max and qdd > 0
    assert!((out[2] - (-100.0 * (1.0 - 5.0))).abs() < 1e-12); // no limits
    a.accelerations(&[1.0, 0.0, 0.0], &[0.0, 0.0, 0.0], &[3.0, 0.0, 0.0], &mut out)
        .unwrap();
    assert_eq!(out[0], 0.0); // at q_max, pushed outward (the command is clipped to 1 too)
    let (mut q, mut qd) = ([1.2, 0.5, 9.0], [1.0, -3.0, 7.0]);
    a.limit(&mut q, &mut qd);
    assert_eq!((q, qd), ([1.0, 0.5, 9.0], [0.0, -2.0, 7.0]));
    assert!(matches!(
        Actuators::new(&[0.0], &[0.7], &[-1.0], &[1.0], &[1.0]),
        Err(CoreError::InvalidArgument {
            name: "actuator omega",
            ..
        })
    ));
}

/// The quasi-unsteady kernel of the fixture.
fn unsteady(model: Model, panels: Panels, lattice: LatticeOptions) -> Flight {
    Flight::new(
        model,
        Some(panels),
        AeroModel::QuasiUnsteady(lattice),
        flight_options(),
    )
    .unwrap()
}

/// The quasi-unsteady lattice's dGamma/dt two ways (docs/physics.md section 5, the
/// time derivative of the linear system): on shapes interpolated along a
/// straight path of the joints, from the interpolant's derivative along the
/// path; on exact shapes, from the differentiated system (central
/// differences along the motion, one solve). Along the wings' step response
/// both give the derivative, the panel forces and the generalized forces
/// (unsteady point forces included) to 1e-9 of each one's largest value
/// (the differences' own error is about 1e-10), and the unsteady term is
/// not negligible there: it moves the joint loads by more than 1e-2 of
/// their peak against the quasi-steady kernel.
#[test]
fn quasi_unsteady_interpolated_equals_exact() {
    let (model, panels) = aircraft();
    let env = cruise();
    let exact = LatticeOptions {
        shape_tolerance: 1e-12,
        ..options(true)
    };
    let mut fast = unsteady(model.clone(), panels.clone(), interpolating());
    let mut slow = unsteady(model.clone(), panels.clone(), exact);
    let mut steady = kernel(model, Some(panels), exact).unwrap();
    let (mut worst, mut effect, mut peak): (f64, f64, f64) = (0.0, 0.0, 0.0);
    for i in 0..200 {
        let t = 0.0025 * i as f64;
        let (p, r) = step_response(t, 10.0, 0.8);
        // qddot of the same response (the path's direction), by differences
        let (_, r2) = step_response(t + 1e-6, 10.0, 0.8);
        let (_, r0) = step_response(t - 1e-6, 10.0, 0.8);
        let acc = (r2 - r0) / 2e-6;
        let (q, qd, qdd) = ([0.6 * p, -0.3 * p], [0.6 * r, -0.3 * r], [0.6 * acc, -0.3 * acc]);
        for k in 0..2 {
            let x = state(q, qd, [40.0 + k as f64, 0.5, 2.0]);
            worst = worst.max(difference(&mut fast, &mut slow, &x, &qdd, &env));
            let (mut a, mut b) = (FlightEvaluation::default(), FlightEvaluation::default());
            slow.evaluate(&x, &qdd, &env, true, &mut a).unwrap();
            steady.evaluate(&x, &qdd, &env, true, &mut b).unwrap();
            let (ga, gb) = (a.joint_loads.unwrap(), b.joint_loads.unwrap());
            for j in 0..2 {
                effect = effect.max((ga.total[j] - gb.total[j]).abs());
                peak = peak.max(gb.total[j].abs());
            }
        }
    }
    let sf = fast.stats();
    assert!(worst < 1e-9, "largest relative difference {worst:e}, {sf:?}");
    assert!(sf.segments >= 1 && sf.interpolated > 150, "{sf:?}");
    assert!(
        effect > 1e-2 * peak,
        "unsteady effect {effect:e} of peak {peak:e}"
    );
}

/// With the joints at rest the unsteady term is the apparent mass alone
/// (docs/physics.md section 5): its derivative in the body accelerations, and no
/// load at zero accelerations; the solved accelerations then satisfy the
/// translational equation with the lattice's loads at those accelerations
/// (docs/physics.md section 3).
#[test]
fn quasi_unsteady_at_rest_is_an_apparent_mass() {
    let (model, panels) = aircraft();
    let mut k = unsteady(model.clone(), panels.clone(), interpolating());
    let mut s = kernel(model.clone(), Some(panels), interpolating()).unwrap();
    let x = state([0.2, -0.2], [0.0, 0.0], [40.0, 0.5, 2.0]);
    let (mut a, mut b) = (FlightEvaluation::default(), FlightEvaluation::default());
    let env = cruise();
    k.evaluate(&x, &[0.0, 0.0], &env, false, &mut a).unwrap();
    // the quasi-steady loads at the same state, and the unsteady part at
    // the solved accelerations is what is left
    s.evaluate(&x, &[0.0, 0.0], &env, false, &mut b).unwrap();
    let du: Vec<f64> = (0..3).map(|i| a.aero.force[i] - b.aero.force[i]).collect();
    assert!(du.iter().any(|v| v.abs() > 1e-6), "{du:?}");
    // prescribed zero accelerations: no unsteady load
    let mut c = FlightEvaluation::default();
    k.evaluate_at(&x, &[0.0, 0.0], &env, Some([0.0; 6]), false, &mut c)
        .unwrap();
    for i in 0..3 {
        assert!((c.aero.force[i] - b.aero.force[i]).abs() < 1e-10 * b.aero.force[2].abs());
    }
    let sums = model
        .mass_sums(&morphwing_core::model::Configuration {
            q: &x[13..15],
            qdot: &x[15..17],
            qddot: &[0.0, 0.0],
        })
        .unwrap();
    let cross = |p: [f64; 3], q: [f64; 3]| {
        [
            p[1] * q[2] - p[2] * q[1],
            p[2] * q[0] - p[0] * q[2],
            p[0] * q[1] - p[1] * q[0],
        ]
    };
    let (v, w) = ([x[7], x[8], x[9]], [x[10], x[11], x[12]]);
    let wv = cross(w, v);
    let wdr = cross(a.omega_dot, sums.first_moment);
    let [f1, f2, _, f4] = a.morphing_force;
    for i in 0..3 {
        let lhs = sums.mass * (a.velocity_dot[i] + wv[i]) + wdr[i];
        let rhs = a.aero.force[i]
            + a.drag.force[i]
            + a.thrust.force[i]
            + sums.mass * a.gravity[i]
            + f1[i]
            + f2[i]
            + f4[i];
        assert!((lhs - rhs).abs() < 1e-10 * sums.mass * 9.81, "{i}: {lhs} {rhs}");
    }
}
