//! The multibody model: exact derivatives against finite differences, mass
//! sums against direct computation.
#![allow(clippy::unwrap_used)] // fixtures are known-good

use morphwing_core::model::{
    point_masses_from_inertia, BodyMotion, Configuration, Joint, JointKind, Model, PointForces,
};

struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
    fn v3(&mut self) -> [f64; 3] {
        [self.next(), self.next(), self.next()]
    }
}

/// A random tree of `nb` bodies mixing revolute and prismatic joints, with
/// a few point masses per body.
fn random_tree(seed: u64, nb: usize) -> Model {
    let mut rng = Rng(seed);
    let mut parent = vec![0];
    let mut joints = Vec::new();
    for b in 1..nb {
        parent.push(((rng.next() + 1.0) * 0.5 * b as f64) as usize % b);
        let kind = if rng.next() > -0.4 {
            JointKind::Revolute
        } else {
            JointKind::Prismatic
        };
        joints.push(Joint {
            kind,
            axis: rng.v3(),
            origin: rng.v3(),
        });
    }
    let (mut eb, mut em, mut ep) = (vec![], vec![], vec![]);
    for b in 0..nb {
        for _ in 0..3 {
            eb.push(b);
            em.push(1.0 + rng.next().abs());
            ep.push(rng.v3().map(|x| 2.0 * x));
        }
    }
    Model::new(&parent, &joints, &eb, &em, &ep).unwrap()
}

fn positions(model: &Model, q: &[f64]) -> Vec<[f64; 3]> {
    let z = vec![0.0; q.len()];
    let c = Configuration {
        q,
        qdot: &z,
        qddot: &z,
    };
    model.element_kinematics(&c).unwrap().position
}

fn jacobians(model: &Model, q: &[f64]) -> Vec<Vec<[f64; 3]>> {
    let z = vec![0.0; q.len()];
    let c = Configuration {
        q,
        qdot: &z,
        qddot: &z,
    };
    model.element_kinematics(&c).unwrap().jacobian
}

fn rel_err(a: f64, b: f64, scale: f64) -> f64 {
    if scale == 0.0 {
        (a - b).abs()
    } else {
        (a - b).abs() / scale
    }
}

/// Jacobians and Hessians are exact: they match central finite differences
/// of the positions (resp. Jacobians) to 1e-7 relative (docs/physics.md section 2,
/// "tests check them against finite differences").
#[test]
fn jacobian_and_hessian_match_central_differences() {
    for seed in 1..6 {
        let model = random_tree(seed, 7);
        let nj = model.n_joints();
        let mut rng = Rng(seed + 100);
        let q: Vec<f64> = (0..nj).map(|_| rng.next()).collect();
        let z = vec![0.0; nj];
        let k = model
            .element_kinematics(&Configuration {
                q: &q,
                qdot: &z,
                qddot: &z,
            })
            .unwrap();
        let h = 1e-5;
        for j in 0..nj {
            let mut qp = q.clone();
            let mut qm = q.clone();
            qp[j] += h;
            qm[j] -= h;
            let (pp, pm) = (positions(&model, &qp), positions(&model, &qm));
            let (jp, jm) = (jacobians(&model, &qp), jacobians(&model, &qm));
            for e in 0..model.n_elements() {
                // Relative to the largest entry of the element's Jacobian
                // (resp. Hessian), the natural size of its finite-difference noise.
                let scale = k.jacobian[e].iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
                let hscale = k.hessian[e]
                    .iter()
                    .flatten()
                    .flatten()
                    .fold(0.0f64, |m, x| m.max(x.abs()));
                for i in 0..3 {
                    let fd = (pp[e][i] - pm[e][i]) / (2.0 * h);
                    assert!(
                        rel_err(k.jacobian[e][j][i], fd, scale) < 1e-7,
                        "J seed {seed} e {e} j {j}"
                    );
                }
                for l in 0..nj {
                    for i in 0..3 {
                        let fd = (jp[e][l][i] - jm[e][l][i]) / (2.0 * h);
                        assert!(
                            rel_err(k.hessian[e][l][j][i], fd, hscale) < 1e-7,
                            "H seed {seed} e {e}"
                        );
                    }
                }
            }
        }
    }
}

/// v'_e and v'dot_e are the first and second time derivatives of r_e along
/// a trajectory q(t): checked by central differences in time.
#[test]
fn element_velocity_and_acceleration_are_time_derivatives() {
    let model = random_tree(11, 6);
    let nj = model.n_joints();
    let traj = |t: f64| -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let q = (0..nj).map(|j| 0.3 * (1.0 + j as f64 * 0.7 * t).sin()).collect();
        let qd = (0..nj)
            .map(|j| 0.3 * (j as f64 * 0.7) * (1.0 + j as f64 * 0.7 * t).cos())
            .collect();
        let qdd = (0..nj)
            .map(|j| -0.3 * (j as f64 * 0.7).powi(2) * (1.0 + j as f64 * 0.7 * t).sin())
            .collect();
        (q, qd, qdd)
    };
    let (t, h) = (0.4, 1e-4);
    let (q, qd, qdd) = traj(t);
    let k = model
        .element_kinematics(&Configuration {
            q: &q,
            qdot: &qd,
            qddot: &qdd,
        })
        .unwrap();
    let (pp, p0, pm) = (
        positions(&model, &traj(t + h).0),
        positions(&model, &q),
        positions(&model, &traj(t - h).0),
    );
    for e in 0..model.n_elements() {
        for i in 0..3 {
            let v = (pp[e][i] - pm[e][i]) / (2.0 * h);
            let a = (pp[e][i] - 2.0 * p0[e][i] + pm[e][i]) / (h * h);
            assert!((k.velocity[e][i] - v).abs() < 1e-7 * (1.0 + v.abs()));
            assert!((k.acceleration[e][i] - a).abs() < 1e-5 * (1.0 + a.abs()));
        }
    }
}

/// The mass sums against their definitions computed directly from element
/// positions: J = sum m (|r|^2 1 - r r^T), Jdot by central differences in
/// time, sum m r x v', and the CM Jacobian by finite differences.
#[test]
fn mass_sums_match_direct_computation() {
    let model = random_tree(21, 8);
    let nj = model.n_joints();
    let mut rng = Rng(5);
    let q: Vec<f64> = (0..nj).map(|_| rng.next()).collect();
    let qd: Vec<f64> = (0..nj).map(|_| rng.next()).collect();
    let qdd: Vec<f64> = (0..nj).map(|_| rng.next()).collect();
    let s = model
        .mass_sums(&Configuration {
            q: &q,
            qdot: &qd,
            qddot: &qdd,
        })
        .unwrap();
    let m = model.element_masses();
    let inertia_at = |qq: &[f64]| -> [[f64; 3]; 3] {
        let r = positions(&model, qq);
        let mut j = [[0.0; 3]; 3];
        for (e, re) in r.iter().enumerate() {
            let r2 = re[0] * re[0] + re[1] * re[1] + re[2] * re[2];
            for a in 0..3 {
                for b in 0..3 {
                    j[a][b] += m[e] * ((if a == b { r2 } else { 0.0 }) - re[a] * re[b]);
                }
            }
        }
        j
    };
    let j0 = inertia_at(&q);
    let h = 1e-6;
    let qp: Vec<f64> = q.iter().zip(&qd).map(|(a, b)| a + h * b).collect();
    let qm: Vec<f64> = q.iter().zip(&qd).map(|(a, b)| a - h * b).collect();
    let (jp, jm) = (inertia_at(&qp), inertia_at(&qm));
    for a in 0..3 {
        for b in 0..3 {
            assert!((s.inertia[a][b] - j0[a][b]).abs() < 1e-12 * (1.0 + j0[a][b].abs()));
            let jd = (jp[a][b] - jm[a][b]) / (2.0 * h);
            assert!((s.inertia_rate[a][b] - jd).abs() < 1e-6 * (1.0 + jd.abs()));
        }
    }
    let total: f64 = m.iter().sum();
    for j in 0..nj {
        let mut qp = q.clone();
        let mut qm = q.clone();
        qp[j] += h;
        qm[j] -= h;
        let (pp, pm) = (positions(&model, &qp), positions(&model, &qm));
        for i in 0..3 {
            let fd: f64 = (0..m.len())
                .map(|e| m[e] * (pp[e][i] - pm[e][i]) / (2.0 * h))
                .sum::<f64>()
                / total;
            assert!((s.cm_jacobian[j][i] - fd).abs() < 1e-7 * (1.0 + fd.abs()));
        }
    }
}

/// A body given by (mass, CM, inertia) and by its six point masses is the
/// same body, and the parallel-axis theorem holds: J about O = I_cm +
/// m (|c|^2 1 - c c^T) (Goldstein, Classical Mechanics, Sec. 5.3).
#[test]
fn parallel_axis_theorem_and_point_mass_equivalence() {
    let inertia = [[2.0, -0.1, 0.3], [-0.1, 3.0, 0.05], [0.3, 0.05, 4.2]];
    let cm = [0.4, -0.3, 0.2];
    let pts = point_masses_from_inertia(5.0, cm, inertia).unwrap();
    let eb = vec![0; 6];
    let em: Vec<f64> = pts.iter().map(|p| p.0).collect();
    let ep: Vec<[f64; 3]> = pts.iter().map(|p| p.1).collect();
    let model = Model::new(&[0], &[], &eb, &em, &ep).unwrap();
    let s = model
        .mass_sums(&Configuration {
            q: &[],
            qdot: &[],
            qddot: &[],
        })
        .unwrap();
    let c2 = cm[0] * cm[0] + cm[1] * cm[1] + cm[2] * cm[2];
    for a in 0..3 {
        assert!((s.first_moment[a] - 5.0 * cm[a]).abs() < 1e-13);
        for b in 0..3 {
            let pa = inertia[a][b] + 5.0 * ((if a == b { c2 } else { 0.0 }) - cm[a] * cm[b]);
            assert!((s.inertia[a][b] - pa).abs() < 1e-12, "{a}{b}");
        }
    }
}

/// A prismatic and a revolute joint on one chain: a slider along x carrying
/// a hinge about x. Closed form: the point (x0, y0, 0) of the outer body is
/// at (x0 + q1, y0 cos q2, y0 sin q2) when the hinge passes through the
/// origin.
#[test]
fn prismatic_then_revolute_chain_closed_form() {
    let joints = [
        Joint {
            kind: JointKind::Prismatic,
            axis: [1.0, 0.0, 0.0],
            origin: [0.0; 3],
        },
        Joint {
            kind: JointKind::Revolute,
            axis: [1.0, 0.0, 0.0],
            origin: [0.0; 3],
        },
    ];
    let model = Model::new(&[0, 0, 1], &joints, &[2], &[1.0], &[[0.5, 2.0, 0.0]]).unwrap();
    let (q1, q2) = (0.3, 0.7);
    let r = positions(&model, &[q1, q2])[0];
    let expected = [0.5 + q1, 2.0 * q2.cos(), 2.0 * q2.sin()];
    for i in 0..3 {
        assert!((r[i] - expected[i]).abs() < 1e-15);
    }
    // The slider moves the point along x whatever the hinge angle; the
    // hinge about x moves it in y-z only.
    let j = jacobians(&model, &[q1, q2])[0].clone();
    assert_eq!(j[0], [1.0, 0.0, 0.0]);
    assert!(j[1][0].abs() < 1e-15);
}

/// Bad trees are refused, never a panic.
#[test]
fn bad_models_are_refused() {
    let j = Joint {
        kind: JointKind::Revolute,
        axis: [0.0; 3],
        origin: [0.0; 3],
    };
    assert!(Model::new(&[0, 0], &[j], &[1], &[1.0], &[[0.0; 3]]).is_err()); // zero axis
    let j = Joint {
        kind: JointKind::Revolute,
        axis: [1.0, 0.0, 0.0],
        origin: [0.0; 3],
    };
    assert!(Model::new(&[0, 1], &[j], &[1], &[1.0], &[[0.0; 3]]).is_err()); // parent not before child
    assert!(Model::new(&[0, 0], &[j], &[1], &[-1.0], &[[0.0; 3]]).is_err()); // negative mass
    assert!(Model::new(&[0, 0], &[j], &[5], &[1.0], &[[0.0; 3]]).is_err()); // unknown body
    let m = Model::new(&[0, 0], &[j], &[1], &[1.0], &[[0.0, 1.0, 0.0]]).unwrap();
    assert!(m
        .mass_sums(&Configuration {
            q: &[0.0, 1.0],
            qdot: &[0.0],
            qddot: &[0.0]
        })
        .is_err());
    assert!(m
        .mass_sums(&Configuration {
            q: &[f64::NAN],
            qdot: &[0.0],
            qddot: &[0.0]
        })
        .is_err());
}

/// The allocation-free evaluation (Hessian terms by suffix sums along each
/// path) equals the explicit Hessian contraction sum_jk r_jk qd_j qd_k of
/// docs/physics.md section 2, element by element; a reused workspace gives the same
/// sums as a fresh one.
#[test]
fn workspace_evaluation_matches_explicit_hessians() {
    let model = random_tree(31, 9);
    let nj = model.n_joints();
    let mut rng = Rng(77);
    let mut ws = model.workspace();
    for _ in 0..3 {
        let q: Vec<f64> = (0..nj).map(|_| rng.next()).collect();
        let qd: Vec<f64> = (0..nj).map(|_| 2.0 * rng.next()).collect();
        let qdd: Vec<f64> = (0..nj).map(|_| rng.next()).collect();
        let c = Configuration {
            q: &q,
            qdot: &qd,
            qddot: &qdd,
        };
        let explicit = model.element_kinematics(&c).unwrap();
        let sums = model.evaluate(&c, &mut ws).unwrap().clone();
        for e in 0..model.n_elements() {
            for i in 0..3 {
                let a = explicit.acceleration[e][i];
                assert!((ws.acceleration[e][i] - a).abs() < 1e-12 * (1.0 + a.abs()));
                assert!((ws.velocity[e][i] - explicit.velocity[e][i]).abs() < 1e-13);
            }
        }
        let mut m_a = [0.0; 3];
        let mut h_a = [0.0; 3];
        for (e, &m) in model.element_masses().iter().enumerate() {
            let (r, a) = (explicit.position[e], explicit.acceleration[e]);
            let rxa = [
                r[1] * a[2] - r[2] * a[1],
                r[2] * a[0] - r[0] * a[2],
                r[0] * a[1] - r[1] * a[0],
            ];
            for i in 0..3 {
                m_a[i] += m * a[i];
                h_a[i] += m * rxa[i];
            }
        }
        for i in 0..3 {
            assert!((sums.first_moment_accel[i] - m_a[i]).abs() < 1e-11 * (1.0 + m_a[i].abs()));
            assert!((sums.relative_angular_momentum_rate[i] - h_a[i]).abs() < 1e-11 * (1.0 + h_a[i].abs()));
        }
        assert_eq!(sums, model.mass_sums(&c).unwrap());
    }
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// docs/physics.md section 6: the one-pass generalized forces equal the direct sum
/// over elements built from the explicit Jacobians and Hessians (element by
/// element, every joint), for a random tree of revolute and prismatic
/// joints with point forces on several bodies; Q_Panel-Rate uses
/// d/dt r_j = sum_k r_jk qdot_k from the explicit Hessian.
#[test]
fn generalized_forces_match_the_direct_sum_over_elements() {
    let model = random_tree(5, 8);
    let nj = model.n_joints();
    let mut rng = Rng(11);
    let mut ws = model.workspace();
    let q: Vec<f64> = (0..nj).map(|_| rng.next()).collect();
    let qd: Vec<f64> = (0..nj).map(|_| 2.0 * rng.next()).collect();
    let qdd: Vec<f64> = (0..nj).map(|_| rng.next()).collect();
    let c = Configuration {
        q: &q,
        qdot: &qd,
        qddot: &qdd,
    };
    let motion = BodyMotion {
        velocity: [30.0, 1.0, -2.0],
        omega: rng.v3(),
        velocity_dot: rng.v3(),
        omega_dot: rng.v3(),
        gravity: [0.5, -1.0, 9.7],
    };
    let body: Vec<usize> = (0..12).map(|i| i % model.n_bodies()).collect();
    let point0: Vec<[f64; 3]> = (0..12).map(|_| rng.v3()).collect();
    let force: Vec<[f64; 3]> = (0..12).map(|_| rng.v3().map(|x| 50.0 * x)).collect();
    let pf = PointForces {
        body: &body,
        point0: &point0,
        force: &force,
    };
    let g = model.generalized_forces(&c, &motion, &pf, true, &mut ws).unwrap();

    let k = model.element_kinematics(&c).unwrap();
    let w = motion.omega;
    let vxw = cross(w, motion.velocity);
    let a_o = [
        motion.velocity_dot[0] + vxw[0],
        motion.velocity_dot[1] + vxw[1],
        motion.velocity_dot[2] + vxw[2],
    ];
    let mut total = vec![0.0; nj];
    let mut rate = vec![0.0; nj];
    for (e, &m) in model.element_masses().iter().enumerate() {
        let (r, v, a) = (k.position[e], k.velocity[e], k.acceleration[e]);
        let wr = cross(w, r);
        let wwr = cross(w, wr);
        let wdr = cross(motion.omega_dot, r);
        let wv = cross(w, v);
        let acc: Vec<f64> = (0..3)
            .map(|i| a_o[i] + wdr[i] + wwr[i] + 2.0 * wv[i] + a[i] - motion.gravity[i])
            .collect();
        for j in 0..nj {
            let rj = k.jacobian[e][j];
            total[j] += m * (acc[0] * rj[0] + acc[1] * rj[1] + acc[2] * rj[2]);
            let mut d = [0.0; 3];
            for l in 0..nj {
                for i in 0..3 {
                    d[i] += k.hessian[e][j][l][i] * qd[l];
                }
            }
            rate[j] += m * dot([wr[0] + v[0], wr[1] + v[1], wr[2] + v[2]], d);
        }
    }
    let poses = model.poses(&q).unwrap();
    for i in 0..body.len() {
        let (_, jac, _) = model.point_kinematics(&poses, body[i], point0[i], false);
        for j in 0..nj {
            total[j] -= dot(force[i], jac[j]);
        }
    }
    let scale = total.iter().fold(1.0f64, |s, v| s.max(v.abs()));
    for j in 0..nj {
        assert!(
            (g.total[j] - total[j]).abs() < 1e-11 * scale,
            "joint {j}: {} vs {}",
            g.total[j],
            total[j]
        );
        assert!(
            (g.paper_panel_rate[j] - rate[j]).abs() < 1e-11 * scale,
            "rate {j}"
        );
        let parts = g.cm[j]
            + g.rotation[j]
            + g.coriolis[j]
            + g.morph_accel[j]
            + g.morph_hessian[j]
            + g.aero[j]
            + g.gravity[j];
        assert!((parts - g.total[j]).abs() < 1e-12 * scale);
    }
    let bad_body = vec![model.n_bodies(); 1];
    let bad = PointForces {
        body: &bad_body,
        point0: &point0[..1],
        force: &force[..1],
    };
    assert!(model
        .generalized_forces(&c, &motion, &bad, true, &mut ws)
        .is_err());
    let nan = BodyMotion {
        omega: [f64::NAN, 0.0, 0.0],
        ..motion
    };
    assert!(model.generalized_forces(&c, &nan, &pf, true, &mut ws).is_err());
}
