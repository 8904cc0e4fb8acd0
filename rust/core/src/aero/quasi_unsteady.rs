//! The quasi-unsteady vortex lattice (docs/physics.md section 5): the quasi-steady
//! lattice plus the unsteady pressure term of the lumped-vortex form,
//!
//! ```text
//! F_i = rho A_i n_i d(dphi_i)/dt,   dphi_i = sum of Gamma over panel i and
//!                                            the panels ahead of it in its strip,
//! ```
//!
//! applied at the panel centroid. `dGamma/dt` is the time derivative of the
//! linear system `A Gamma = b` itself, `A dGamma/dt = bdot - Adot Gamma`,
//! nothing lagged. `bdot` holds the body accelerations `(Vdot_f,
//! omegadot)`, unknowns of the same instant: the term is returned as a part
//! independent of them and a 6 x 6 matrix per unit acceleration (the
//! apparent mass), which the coupled solve moves to its left-hand side.
//!
//! With the circulation `Gamma = sum_u c_u Gamma_u(q)` over unit solutions
//! (coefficients `c = (V_f, omega, qdot)`), `dGamma/dt = sum_u cdot_u
//! Gamma_u + sum_u c_u (dGamma_u/dq) qdot`. The columns of `Vdot_f` and
//! `omegadot` are the six rigid unit solutions; the rest is computed two
//! ways:
//!
//! * on an exact shape, from the differentiated system: `bdot` from the
//!   collocation points' velocities and accelerations and the normals'
//!   rates, `Adot Gamma` the rate of the normal wash of the moving
//!   horseshoes at fixed circulation; the accelerations and `Adot Gamma`
//!   are central differences along the instantaneous motion (`q +- h
//!   qdot`, `qdot +- h qddot`, `h max|qdot| = 1e-5`), one solve;
//! * on a shape interpolated along a straight path of the joints (`q =
//!   q(s)`, `qdot = sdot u`, `qddot = sddot u`), from the interpolant's
//!   own derivative `dGamma_u/ds`: `dGamma/dt = sum_(r<6) cdot_r Gamma_r +
//!   sddot Gamma_u + sdot (sum_(r<6) c_r Gamma_r' + sdot Gamma_u')`, no
//!   solve. The unsteady loads of such a shape are seven load vectors per
//!   unit density and their seven derivatives, made once per shape: O(1)
//!   per evaluation.

use super::quasi_steady::{Current, LatticeOptions, QuasiSteady};
use super::{AeroLoads, Aerodynamics, LatticeStats, LoadRate, Loads, Motion, Panels, PointLoads, V3};
use crate::error::{check_finite, CoreResult};
use crate::model::{add, cross, dot, mat_vec, scale, sub, Model, Poses};
use crate::vlm::solver::induced_velocity_in;
use std::sync::Arc;

/// The unsteady terms of the current shape that do not depend on the
/// motion.
#[derive(Debug, Default)]
struct ShapeTerms {
    generation: u64,
    /// Normals and centroids at the shape, body axes.
    normal: Vec<V3>,
    centroid: Vec<V3>,
    /// Upstream sums of the unit circulations (`n x 6` rigid, column-major;
    /// on a path `n x 7` with the path's unit, and their derivatives along
    /// it in `dphi_rate`).
    dphi: Vec<f64>,
    dphi_rate: Vec<f64>,
    /// Per unit density: the loads of `A_i n_i dphi_u` per unit `u`, and of
    /// the derivatives (path only).
    unit: Vec<Loads>,
    unit_rate: Vec<Loads>,
}

/// What the last evaluation needs to give its point forces.
#[derive(Debug, Default, Clone)]
enum Last {
    #[default]
    None,
    /// Exact shape: the upstream sums of the part independent of the
    /// accelerations (`n`).
    Exact { dphi0: Vec<f64>, density: f64 },
    /// Path: the coefficients of the seven units and of their derivatives.
    Path {
        coef: [f64; 7],
        rate: [f64; 7],
        density: f64,
    },
}

/// The quasi-unsteady lattice.
#[derive(Debug)]
pub struct QuasiUnsteady {
    steady: QuasiSteady,
    model: Arc<Model>,
    panels: Arc<Panels>,
    /// Panel areas (rigid with their bodies), normals, collocation points
    /// and centroids in F at q = 0.
    area: Vec<f64>,
    normal0: Vec<V3>,
    collocation0: Vec<V3>,
    centroid0: Vec<V3>,
    /// Panels ordered by (strip, chord index), and the position in that
    /// order where each panel's strip starts.
    order: Vec<usize>,
    start: Vec<usize>,
    terms: ShapeTerms,
    last: Last,
    poses: Poses,
    stats_exact: usize,
}

/// The step of the central differences along the motion, `h max(1,
/// max|qdot|)`, rad or m.
const STEP: f64 = 1e-5;

impl QuasiUnsteady {
    /// The lattice of `panels` on `model` (as [`QuasiSteady::new`]).
    pub fn new(model: Arc<Model>, panels: Arc<Panels>, opts: LatticeOptions) -> CoreResult<Self> {
        let steady = QuasiSteady::new(Arc::clone(&model), Arc::clone(&panels), opts)?.with_derivatives();
        let p = &*panels;
        let n = p.strips.len();
        let lat = p.lattice(&p.corners0)?;
        let soa = |a: &[Vec<f64>; 3]| -> Vec<V3> { (0..n).map(|i| [a[0][i], a[1][i], a[2][i]]).collect() };
        let centroid0 = (0..n)
            .map(|i| {
                let c = &p.corners0[12 * i..12 * i + 12];
                [0, 1, 2].map(|d| 0.25 * (c[d] + c[3 + d] + c[6 + d] + c[9 + d]))
            })
            .collect();
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by_key(|&i| (lat.strip[i], lat.chord_index[i]));
        let mut start = vec![0; n];
        for k in 1..n {
            start[k] = if lat.strip[order[k]] == lat.strip[order[k - 1]] {
                start[k - 1]
            } else {
                k
            };
        }
        let poses = model.poses(&vec![0.0; model.n_joints()])?;
        Ok(Self {
            area: lat.area.clone(),
            normal0: soa(&lat.normal),
            collocation0: soa(&lat.collocation),
            centroid0,
            order,
            start,
            steady,
            model,
            panels,
            terms: ShapeTerms::default(),
            last: Last::None,
            poses,
            stats_exact: 0,
        })
    }

    fn n(&self) -> usize {
        self.area.len()
    }

    /// Upstream sums of `k` columns (`n x k`, column-major) in place.
    fn upstream(&self, values: &mut [f64], k: usize) {
        let n = self.n();
        for c in 0..k {
            let col = &mut values[c * n..(c + 1) * n];
            let mut sum = 0.0;
            for (pos, &i) in self.order.iter().enumerate() {
                if self.start[pos] == pos {
                    sum = 0.0;
                }
                sum += col[i];
                col[i] = sum;
            }
        }
    }

    /// Loads per unit density of the panel forces `A_i n_i dphi_i` at the
    /// centroids, for each of `k` columns of `dphi`.
    fn unit_loads(&self, dphi: &[f64], k: usize) -> Vec<Loads> {
        let n = self.n();
        let t = &self.terms;
        (0..k)
            .map(|c| {
                let mut l = Loads::default();
                for i in 0..n {
                    let f = scale(self.area[i] * dphi[c * n + i], t.normal[i]);
                    l = l.plus(Loads::at(t.centroid[i], f));
                }
                l
            })
            .collect()
    }

    /// Normals and centroids posed at `q`, into `terms`.
    fn pose_terms(&mut self, q: &[f64]) -> CoreResult<()> {
        self.model.poses_into(q, &mut self.poses)?;
        let t = &mut self.terms;
        t.normal.clear();
        t.centroid.clear();
        for (i, &b) in self.panels.body.iter().enumerate() {
            let r = &self.poses.rot[b];
            t.normal.push(mat_vec(r, self.normal0[i]));
            t.centroid
                .push(add(mat_vec(r, self.centroid0[i]), self.poses.trans[b]));
        }
        Ok(())
    }

    /// The apparent mass of the current terms at `density`.
    fn rate_matrix(&self, density: f64) -> LoadRate {
        let mut b = [[0.0; 6]; 6];
        for (c, l) in self.terms.unit.iter().take(6).enumerate() {
            for r in 0..3 {
                b[r][c] = density * l.force[r];
                b[3 + r][c] = density * l.moment[r];
            }
        }
        b
    }

    /// The unsteady loads on an exact shape.
    fn exact(&mut self, m: &Motion<'_>) -> CoreResult<AeroLoads> {
        let n = self.n();
        let generation = self.steady.generation();
        let Current::Exact { q: q_shape, .. } = self.steady.current() else {
            return Ok(AeroLoads::default());
        };
        let q_shape = q_shape.to_vec();
        if self.terms.generation != generation || self.terms.unit.is_empty() {
            self.pose_terms(&q_shape)?;
            let Current::Exact { solver, .. } = self.steady.current() else {
                return Ok(AeroLoads::default());
            };
            // The columns of Vdot_f and omegadot: b = n and x_c x n.
            let lat = solver.lattice();
            let mut rhs = vec![0.0; 6 * n];
            for i in 0..n {
                let x = [0, 1, 2].map(|d| lat.collocation[d][i]);
                let nrm = self.terms.normal[i];
                let xn = cross(x, nrm);
                for d in 0..3 {
                    rhs[d * n + i] = nrm[d];
                    rhs[(3 + d) * n + i] = xn[d];
                }
            }
            solver.solve_system_in_place(&mut rhs, 6)?;
            self.upstream(&mut rhs, 6);
            self.terms.unit = self.unit_loads(&rhs, 6);
            self.terms.dphi = rhs;
            self.terms.dphi_rate.clear();
            self.terms.unit_rate.clear();
            self.terms.generation = generation;
        }
        let (qd, qdd) = (m.qdot, m.qddot);
        let moving = qd.iter().any(|&v| v != 0.0);
        let accelerating = qdd.iter().any(|&v| v != 0.0);
        let mut dphi0 = vec![0.0; n];
        if moving || accelerating {
            dphi0 = self.exact_rate(m, &q_shape)?;
            self.stats_exact += 1;
        }
        let mut loads = Loads::default();
        for i in 0..n {
            let f = scale(m.density * self.area[i] * dphi0[i], self.terms.normal[i]);
            loads = loads.plus(Loads::at(self.terms.centroid[i], f));
        }
        self.last = Last::Exact {
            dphi0,
            density: m.density,
        };
        Ok(AeroLoads {
            loads,
            rate: Some(self.rate_matrix(m.density)),
        })
    }

    /// The upstream sums of `dGamma/dt` at zero body accelerations on the
    /// current exact shape (posed at `q`): one solve of `A x = bdot0 - Adot
    /// Gamma`.
    fn exact_rate(&mut self, m: &Motion<'_>, q: &[f64]) -> CoreResult<Vec<f64>> {
        let n = self.n();
        let nj = q.len();
        let (qd, qdd, v, w) = (m.qdot, m.qddot, m.velocity, m.omega);
        let gamma = self.steady.circulation().to_vec();
        let panels = Arc::clone(&self.panels);
        let model = Arc::clone(&self.model);
        let Current::Exact { solver, jac_c, .. } = self.steady.current() else {
            return Ok(vec![0.0; n]);
        };
        let lat = solver.lattice();
        let body = &panels.body;
        model.poses_into(q, &mut self.poses)?;
        // Velocities of body-fixed points x0 at (poses, rates).
        let velocity = |poses: &Poses, b: usize, x0: V3, rates: &[f64]| -> (V3, V3) {
            let x = add(mat_vec(&poses.rot[b], x0), poses.trans[b]);
            let mut u = [0.0; 3];
            for &j in model.path(b) {
                u = add(u, scale(rates[j], model.joint_jacobian(poses, j, x)));
            }
            (x, u)
        };
        // Normal rates from the corner velocities: n = N/|N|, N = (te_b -
        // le_a) x (le_b - te_a).
        let mut n_dot = vec![[0.0; 3]; n];
        for i in 0..n {
            let b = body[i];
            let c0 = &panels.corners0[12 * i..12 * i + 12];
            let corner = |k: usize| velocity(&self.poses, b, [c0[3 * k], c0[3 * k + 1], c0[3 * k + 2]], qd);
            let [(x0, v0), (x1, v1), (x2, v2), (x3, v3)] = [0, 1, 2, 3].map(corner);
            let (a, bb) = (sub(x3, x0), sub(x1, x2));
            let (da, db) = (sub(v3, v0), sub(v1, v2));
            let big = cross(a, bb);
            let big_dot = add(cross(da, bb), cross(a, db));
            let size = dot(big, big).sqrt();
            let ng = scale(1.0 / size, big); // the panel's own (geometric) normal
            let ng_dot = scale(1.0 / size, sub(big_dot, scale(dot(ng, big_dot), ng)));
            let theta = panels.incidence.get(i).copied().unwrap_or(0.0);
            n_dot[i] = if theta == 0.0 {
                ng_dot
            } else {
                // n' = N/|N|, N = e_c x e_b, e_c = u cos(theta) - n
                // sin(theta), u the unit mean chord in the panel's plane, e_b
                // the bound leg (Lattice::with_incidence)
                let c = scale(0.5, sub(add(x2, x3), add(x0, x1)));
                let c_dot = scale(0.5, sub(add(v2, v3), add(v0, v1)));
                let cn = dot(c, ng);
                let cp = sub(c, scale(cn, ng));
                let cp_dot = sub(
                    sub(c_dot, scale(dot(c_dot, ng) + dot(c, ng_dot), ng)),
                    scale(cn, ng_dot),
                );
                let m = dot(cp, cp).sqrt();
                let u = scale(1.0 / m, cp);
                let u_dot = scale(1.0 / m, sub(cp_dot, scale(dot(u, cp_dot), u)));
                let (sn, cs) = theta.sin_cos();
                let ec = sub(scale(cs, u), scale(sn, ng));
                let ec_dot = sub(scale(cs, u_dot), scale(sn, ng_dot));
                let fb = panels.placement.get(3 * i).copied().unwrap_or(0.25);
                // e_b = (le_b + fb (te_b - le_b)) - (le_a + fb (te_a - le_a))
                let eb = sub(add(x1, scale(fb, sub(x3, x1))), add(x0, scale(fb, sub(x2, x0))));
                let eb_dot = sub(add(v1, scale(fb, sub(v3, v1))), add(v0, scale(fb, sub(v2, v0))));
                let big = cross(ec, eb);
                let big_dot = add(cross(ec_dot, eb), cross(ec, eb_dot));
                let size = dot(big, big).sqrt();
                let nn = scale(1.0 / size, big);
                scale(1.0 / size, sub(big_dot, scale(dot(nn, big_dot), nn)))
            };
        }
        // Collocation-point accelerations along the motion (central difference).
        let size = qd.iter().fold(1.0f64, |s, x| s.max(x.abs()));
        let h = STEP / size;
        let shifted = |sign: f64| -> (Vec<f64>, Vec<f64>) {
            let qs: Vec<f64> = (0..nj).map(|j| q[j] + sign * h * qd[j]).collect();
            let rs: Vec<f64> = (0..nj).map(|j| qd[j] + sign * h * qdd[j]).collect();
            (qs, rs)
        };
        let mut poses_s = model.poses(q)?;
        let mut acc = vec![[0.0; 3]; n];
        for sign in [1.0, -1.0] {
            let (qs, rs) = shifted(sign);
            model.poses_into(&qs, &mut poses_s)?;
            for i in 0..n {
                let (_, u) = velocity(&poses_s, body[i], self.collocation0[i], &rs);
                acc[i] = add(acc[i], scale(sign / (2.0 * h), u));
            }
        }
        // Adot Gamma: the rate of the normal wash at fixed circulation.
        let mut adot = vec![0.0; n];
        if qd.iter().any(|&x| x != 0.0) {
            let mut corners = vec![0.0; 12 * n];
            let mut points = vec![0.0; 3 * n];
            for sign in [1.0, -1.0] {
                let (qs, _) = shifted(sign);
                model.poses_into(&qs, &mut poses_s)?;
                for i in 0..n {
                    let (r, t) = (&poses_s.rot[body[i]], poses_s.trans[body[i]]);
                    for k in 0..4 {
                        let o = 12 * i + 3 * k;
                        let x0 = [panels.corners0[o], panels.corners0[o + 1], panels.corners0[o + 2]];
                        corners[o..o + 3].copy_from_slice(&add(mat_vec(r, x0), t));
                    }
                    points[3 * i..3 * i + 3].copy_from_slice(&add(mat_vec(r, self.collocation0[i]), t));
                }
                let lat_s = panels.lattice(&corners)?;
                // the collocation points of each component (finite cores across them)
                let targets = (!lat_s.components().is_empty()).then(|| lat_s.components());
                let vind = induced_velocity_in(&lat_s, &points, targets, &gamma)?;
                for i in 0..n {
                    let ns = mat_vec(&poses_s.rot[body[i]], self.normal0[i]);
                    let u = [vind[3 * i], vind[3 * i + 1], vind[3 * i + 2]];
                    adot[i] += sign * dot(u, ns) / (2.0 * h);
                }
            }
        }
        let mut rhs = vec![0.0; n];
        for i in 0..n {
            let x = [0, 1, 2].map(|d| lat.collocation[d][i]);
            let mut vc = [0.0; 3];
            for j in 0..nj {
                vc = add(vc, scale(qd[j], jac_c[i * nj + j]));
            }
            let uc = scale(-1.0, add(add(v, cross(w, x)), vc));
            let du0 = scale(-1.0, add(cross(w, vc), acc[i]));
            let nrm = self.terms.normal[i];
            rhs[i] = -(dot(du0, nrm) + dot(uc, n_dot[i])) - adot[i];
        }
        check_finite("unsteady right-hand side", &rhs)?;
        solver.solve_system_in_place(&mut rhs, 1)?;
        self.upstream(&mut rhs, 1);
        Ok(rhs)
    }

    /// The unsteady loads on a shape of a straight path, or None if the
    /// joint accelerations leave the path's direction.
    fn path(&mut self, m: &Motion<'_>) -> CoreResult<Option<AeroLoads>> {
        let generation = self.steady.generation();
        let fresh = self.terms.generation != generation || self.terms.unit_rate.is_empty();
        let Current::Path {
            gamma,
            rate,
            direction,
        } = self.steady.current()
        else {
            return Ok(None);
        };
        let along = |x: &[f64]| super::quasi_steady::rate_along(x, direction);
        let (Some(sdot), Some(sddot)) = (along(m.qdot), along(m.qddot)) else {
            return Ok(None);
        };
        if fresh {
            let (mut dphi, mut dphi_rate) = (gamma.to_vec(), rate.to_vec());
            self.pose_terms(m.q)?;
            self.upstream(&mut dphi, 7);
            self.upstream(&mut dphi_rate, 7);
            self.terms.unit = self.unit_loads(&dphi, 7);
            self.terms.unit_rate = self.unit_loads(&dphi_rate, 7);
            self.terms.dphi = dphi;
            self.terms.dphi_rate = dphi_rate;
            self.terms.generation = generation;
        }
        let (v, w) = (m.velocity, m.omega);
        let mut coef = [0.0; 7];
        coef[6] = sddot;
        let mut rates = [0.0; 7];
        for d in 0..3 {
            rates[d] = sdot * v[d];
            rates[3 + d] = sdot * w[d];
        }
        rates[6] = sdot * sdot;
        let mut loads = Loads::default();
        for (c, l) in coef
            .iter()
            .zip(&self.terms.unit)
            .chain(rates.iter().zip(&self.terms.unit_rate))
        {
            if *c != 0.0 {
                loads = loads.plus(Loads {
                    force: scale(m.density * c, l.force),
                    moment: scale(m.density * c, l.moment),
                });
            }
        }
        self.last = Last::Path {
            coef,
            rate: rates,
            density: m.density,
        };
        Ok(Some(AeroLoads {
            loads,
            rate: Some(self.rate_matrix(m.density)),
        }))
    }
}

impl Aerodynamics for QuasiUnsteady {
    fn name(&self) -> &'static str {
        "quasi-unsteady"
    }

    fn n_panels(&self) -> usize {
        self.n()
    }

    fn loads(&mut self, m: &Motion<'_>, forces: bool) -> CoreResult<AeroLoads> {
        self.last = Last::None; // until this evaluation succeeds
        check_finite("qddot", m.qddot)?;
        let mut steady = self
            .steady
            .lattice_loads(m.q, m.qdot, m.velocity, m.omega, m.density, forces)?;
        let unsteady = match self.path(m)? {
            Some(u) => u,
            None => {
                if !matches!(self.steady.current(), Current::Exact { .. }) {
                    // Joint accelerations off the path's direction: this
                    // shape is solved exactly.
                    self.steady.make_exact(m.q)?;
                    steady = self
                        .steady
                        .lattice_loads(m.q, m.qdot, m.velocity, m.omega, m.density, forces)?;
                }
                self.exact(m)?
            }
        };
        Ok(AeroLoads {
            loads: steady.plus(unsteady.loads),
            rate: unsteady.rate,
        })
    }

    fn point_loads(&mut self, accelerations: &[f64; 6], out: &mut PointLoads) {
        out.body.clear();
        out.point0.clear();
        out.force.clear();
        self.steady.append_point_loads(out);
        let n = self.n();
        let t = &self.terms;
        let body = &self.panels.body;
        let mut dphi = vec![0.0; n];
        let density = match &self.last {
            Last::None => return,
            Last::Exact { dphi0, density } => {
                dphi.copy_from_slice(dphi0);
                *density
            }
            Last::Path { coef, rate, density } => {
                for (c, &k) in coef.iter().enumerate() {
                    if k != 0.0 {
                        for i in 0..n {
                            dphi[i] += k * t.dphi[c * n + i];
                        }
                    }
                }
                for (c, &k) in rate.iter().enumerate() {
                    if k != 0.0 {
                        for i in 0..n {
                            dphi[i] += k * t.dphi_rate[c * n + i];
                        }
                    }
                }
                *density
            }
        };
        for (c, &a) in accelerations.iter().enumerate() {
            if a != 0.0 {
                for i in 0..n {
                    dphi[i] += a * t.dphi[c * n + i];
                }
            }
        }
        for i in 0..n {
            out.body.push(body[i]);
            out.point0.push(self.centroid0[i]);
            out.force
                .push(scale(density * self.area[i] * dphi[i], t.normal[i]));
        }
    }

    fn panel_forces(&mut self) -> &[f64] {
        self.steady.panel_forces()
    }

    fn circulation(&mut self) -> &[f64] {
        self.steady.circulation()
    }

    fn stats(&self) -> LatticeStats {
        let mut s = self.steady.stats();
        s.unsteady_solves = self.stats_exact;
        s
    }
}
