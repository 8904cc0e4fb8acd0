//! Kinematics of the mass elements and the sums the dynamics need, exact
//! (analytic Jacobians and Hessians; docs/physics.md section 2).

use super::{JointKind, Model};
use crate::error::{check_finite, check_len, CoreResult};

type V3 = [f64; 3];

#[inline]
pub(crate) fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[inline]
pub(crate) fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline]
pub(crate) fn add(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

#[inline]
pub(crate) fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

#[inline]
pub(crate) fn scale(s: f64, a: V3) -> V3 {
    [s * a[0], s * a[1], s * a[2]]
}

/// 3x3 rotation by `angle` about the unit `axis` (Rodrigues), row-major.
pub(crate) fn rotation(axis: V3, angle: f64) -> [[f64; 3]; 3] {
    let (s, c) = angle.sin_cos();
    let t = 1.0 - c;
    let [x, y, z] = axis;
    [
        [c + x * x * t, x * y * t - z * s, x * z * t + y * s],
        [y * x * t + z * s, c + y * y * t, y * z * t - x * s],
        [z * x * t - y * s, z * y * t + x * s, c + z * z * t],
    ]
}

/// `m v` for a row-major 3x3 `m`.
pub(crate) fn mat_vec(m: &[[f64; 3]; 3], v: V3) -> V3 {
    [dot(m[0], v), dot(m[1], v), dot(m[2], v)]
}

/// `a b` for row-major 3x3 matrices.
pub(crate) fn mat_mul(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let mut out = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            out[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
        }
    }
    out
}

/// Joint coordinates and their first two time derivatives (rad or m, per s,
/// per s^2), one per joint.
#[derive(Debug, Clone, Copy)]
pub struct Configuration<'a> {
    pub q: &'a [f64],
    pub qdot: &'a [f64],
    pub qddot: &'a [f64],
}

/// Pose of every body and the current axis and origin of every joint.
#[derive(Debug, Clone)]
pub struct Poses {
    /// `x = rot[b] x0 + trans[b]` maps body b's points from q = 0 to q.
    pub rot: Vec<[[f64; 3]; 3]>,
    pub trans: Vec<V3>,
    /// Current unit axis s_j and axis point c_j of each joint, in F.
    pub axis: Vec<V3>,
    pub origin: Vec<V3>,
}

/// Per-element kinematics at a configuration, in F.
#[derive(Debug, Clone, Default)]
pub struct ElementKinematics {
    /// Positions r_e, m.
    pub position: Vec<V3>,
    /// Jacobians dr_e/dq_j, `[e][j]`, m/rad or m/m.
    pub jacobian: Vec<Vec<V3>>,
    /// Hessians d2r_e/dq_a dq_b, `[e][a][b]` (symmetric).
    pub hessian: Vec<Vec<Vec<V3>>>,
    /// Body-frame velocities v'_e, m/s.
    pub velocity: Vec<V3>,
    /// Body-frame accelerations v'dot_e, m/s^2.
    pub acceleration: Vec<V3>,
}

/// Per-evaluation state of a [`Model`]: body poses, element kinematics and
/// the mass sums, preallocated so that [`Model::evaluate`] never allocates.
/// One model, any number of workspaces (one per thread or sweep case).
#[derive(Debug, Clone)]
pub struct Workspace {
    pub poses: Poses,
    /// Element positions r_e, m.
    pub position: Vec<V3>,
    /// Element Jacobians, `[e * n_joints + j]` (zero off the element's path).
    pub jacobian: Vec<V3>,
    /// Element body-frame velocities v'_e, m/s.
    pub velocity: Vec<V3>,
    /// Element body-frame accelerations v'dot_e, m/s^2.
    pub acceleration: Vec<V3>,
    /// Include the second-order geometric (Hessian) terms in v'dot_e (default
    /// true); false is the paper's first-order approximation (its Eq. 34).
    pub hessian: bool,
    suffix: Vec<V3>,
    sums: MassSums,
}

impl Workspace {
    /// The mass sums of the last evaluation.
    pub fn sums(&self) -> &MassSums {
        &self.sums
    }
}

/// Kinematics of body-fixed points (panel points) at a configuration, in F.
#[derive(Debug, Clone, Default)]
pub struct PointKinematics {
    /// Positions x_i, m.
    pub position: Vec<V3>,
    /// Body-frame velocities xdot_i, m/s.
    pub velocity: Vec<V3>,
    /// Jacobians dx_i/dq_j, `[i][j]`.
    pub jacobian: Vec<Vec<V3>>,
}

/// The mass sums of docs/physics.md section 2 at a configuration (about O, in F).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MassSums {
    /// Total mass m, kg.
    pub mass: f64,
    /// m dr_cm = sum m_e r_e, kg m.
    pub first_moment: V3,
    /// Its time derivative sum m_e v'_e, kg m/s.
    pub first_moment_rate: V3,
    /// Its second time derivative sum m_e v'dot_e, kg m/s^2.
    pub first_moment_accel: V3,
    /// J = sum m_e (|r_e|^2 1 - r_e r_e^T) about O, kg m^2 (row-major).
    pub inertia: [[f64; 3]; 3],
    /// Jdot = sum m_e (2 (r_e . v'_e) 1 - v'_e r_e^T - r_e v'_e^T), kg m^2/s.
    pub inertia_rate: [[f64; 3]; 3],
    /// sum m_e r_e x v'_e, kg m^2/s (the bracket of the paper's M3).
    pub relative_angular_momentum: V3,
    /// sum m_e r_e x v'dot_e, kg m^2/s^2 (the paper's -M4).
    pub relative_angular_momentum_rate: V3,
    /// d(dr_cm)/dq_j, `[j]`, m/rad or m/m.
    pub cm_jacobian: Vec<V3>,
}

impl Model {
    fn check_configuration(&self, c: &Configuration<'_>) -> CoreResult<()> {
        let nj = self.n_joints();
        check_len("q", c.q, nj, 1)?;
        check_len("qdot", c.qdot, nj, 1)?;
        check_len("qddot", c.qddot, nj, 1)?;
        check_finite("q", c.q)?;
        check_finite("qdot", c.qdot)?;
        check_finite("qddot", c.qddot)
    }

    /// Body poses and current joint axes at `q`.
    pub fn poses(&self, q: &[f64]) -> CoreResult<Poses> {
        let mut p = Poses {
            rot: vec![[[0.0; 3]; 3]; self.n_bodies()],
            trans: vec![[0.0; 3]; self.n_bodies()],
            axis: vec![[0.0; 3]; self.n_joints()],
            origin: vec![[0.0; 3]; self.n_joints()],
        };
        self.poses_into(q, &mut p)?;
        Ok(p)
    }

    /// [`Self::poses`] into preallocated storage (no allocation).
    pub fn poses_into(&self, q: &[f64], out: &mut Poses) -> CoreResult<()> {
        let nj = self.n_joints();
        check_len("q", q, nj, 1)?;
        check_finite("q", q)?;
        let nb = self.n_bodies();
        let eye = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        out.rot.resize(nb, eye);
        out.trans.resize(nb, [0.0; 3]);
        out.axis.resize(nj, [0.0; 3]);
        out.origin.resize(nj, [0.0; 3]);
        out.rot[0] = eye;
        out.trans[0] = [0.0; 3];
        for b in 1..nb {
            let j = b - 1;
            let p = self.parent[b];
            let jt = self.joints[j];
            let (rj, tj) = match jt.kind {
                JointKind::Revolute => {
                    let r = rotation(jt.axis, q[j]);
                    let rc = mat_vec(&r, jt.origin);
                    (
                        r,
                        [jt.origin[0] - rc[0], jt.origin[1] - rc[1], jt.origin[2] - rc[2]],
                    )
                }
                JointKind::Prismatic => (eye, jt.axis.map(|s| s * q[j])),
            };
            let rp = out.rot[p];
            let tp = out.trans[p];
            out.rot[b] = mat_mul(&rp, &rj);
            let rt = mat_vec(&rp, tj);
            out.trans[b] = [rt[0] + tp[0], rt[1] + tp[1], rt[2] + tp[2]];
            out.axis[j] = mat_vec(&rp, jt.axis);
            let ro = mat_vec(&rp, jt.origin);
            out.origin[j] = [ro[0] + tp[0], ro[1] + tp[1], ro[2] + tp[2]];
        }
        Ok(())
    }

    /// dr/dq_j of a point at `r` (in F) moved by joint `j` at `poses`:
    /// `s_j x (r - c_j)` for a revolute joint, `s_j` for a prismatic one
    /// (docs/physics.md section 2).
    #[inline]
    pub fn joint_jacobian(&self, poses: &Poses, j: usize, r: V3) -> V3 {
        match self.joints[j].kind {
            JointKind::Revolute => {
                let o = poses.origin[j];
                cross(poses.axis[j], [r[0] - o[0], r[1] - o[1], r[2] - o[2]])
            }
            JointKind::Prismatic => poses.axis[j],
        }
    }

    /// A workspace sized for this model, for [`Self::evaluate`].
    pub fn workspace(&self) -> Workspace {
        let (nb, nj, ne) = (self.n_bodies(), self.n_joints(), self.n_elements());
        Workspace {
            poses: Poses {
                rot: vec![[[0.0; 3]; 3]; nb],
                trans: vec![[0.0; 3]; nb],
                axis: vec![[0.0; 3]; nj],
                origin: vec![[0.0; 3]; nj],
            },
            position: vec![[0.0; 3]; ne],
            jacobian: vec![[0.0; 3]; ne * nj],
            velocity: vec![[0.0; 3]; ne],
            acceleration: vec![[0.0; 3]; ne],
            hessian: true,
            suffix: vec![[0.0; 3]; nj],
            sums: MassSums {
                cm_jacobian: vec![[0.0; 3]; nj],
                ..Default::default()
            },
        }
    }

    /// Evaluate the element kinematics and the mass sums at a configuration
    /// into `ws`, without allocating (the per-step path of the dynamics).
    ///
    /// The Hessian terms of the accelerations are summed along each
    /// element's path without forming the Hessian:
    /// `sum_ab r_ab qd_a qd_b = sum_a qd_a s_a x (2 W_a - qd_a r_a)` over
    /// revolute `a`, with `W_a = sum_{b >= a} qd_b r_b` the suffix sum of
    /// the path (docs/physics.md section 2's Hessian, a ancestor-or-equal of b).
    pub fn evaluate<'w>(&self, c: &Configuration<'_>, ws: &'w mut Workspace) -> CoreResult<&'w MassSums> {
        self.check_configuration(c)?;
        let nj = self.n_joints();
        if ws.jacobian.len() != self.n_elements() * nj || ws.suffix.len() != nj {
            let hessian = ws.hessian;
            *ws = self.workspace();
            ws.hessian = hessian;
        }
        self.poses_into(c.q, &mut ws.poses)?;
        let s = &mut ws.sums;
        s.mass = self.total_mass;
        s.first_moment = [0.0; 3];
        s.first_moment_rate = [0.0; 3];
        s.first_moment_accel = [0.0; 3];
        s.inertia = [[0.0; 3]; 3];
        s.inertia_rate = [[0.0; 3]; 3];
        s.relative_angular_momentum = [0.0; 3];
        s.relative_angular_momentum_rate = [0.0; 3];
        s.cm_jacobian.clear();
        s.cm_jacobian.resize(nj, [0.0; 3]);
        let poses = &ws.poses;
        for e in 0..self.n_elements() {
            let b = self.element_body[e];
            let x0 = self.element_pos0[e];
            let rb = mat_vec(&poses.rot[b], x0);
            let t = poses.trans[b];
            let r = [rb[0] + t[0], rb[1] + t[1], rb[2] + t[2]];
            let jac = &mut ws.jacobian[e * nj..(e + 1) * nj];
            let path = &self.path[b];
            let mut v = [0.0; 3];
            let mut a = [0.0; 3];
            for &j in path {
                let jv = self.joint_jacobian(poses, j, r);
                jac[j] = jv;
                for k in 0..3 {
                    v[k] += jv[k] * c.qdot[j];
                    a[k] += jv[k] * c.qddot[j];
                }
            }
            // Suffix sums W along the path (root-most first), then the Hessian terms.
            let mut w = [0.0; 3];
            for &j in path.iter().rev() {
                for k in 0..3 {
                    w[k] += c.qdot[j] * jac[j][k];
                }
                ws.suffix[j] = w;
            }
            for &j in path {
                let rotates = match self.joints[j].kind {
                    JointKind::Revolute => true,
                    JointKind::Prismatic => false,
                };
                if ws.hessian && rotates {
                    let qd = c.qdot[j];
                    let wj = ws.suffix[j];
                    let h = cross(
                        poses.axis[j],
                        [
                            2.0 * wj[0] - qd * jac[j][0],
                            2.0 * wj[1] - qd * jac[j][1],
                            2.0 * wj[2] - qd * jac[j][2],
                        ],
                    );
                    for k in 0..3 {
                        a[k] += qd * h[k];
                    }
                }
            }
            ws.position[e] = r;
            ws.velocity[e] = v;
            ws.acceleration[e] = a;
            let m = self.element_mass[e];
            let r2 = dot(r, r);
            let rv = dot(r, v);
            for i in 0..3 {
                s.first_moment[i] += m * r[i];
                s.first_moment_rate[i] += m * v[i];
                s.first_moment_accel[i] += m * a[i];
                for k in 0..3 {
                    let delta = if i == k { 1.0 } else { 0.0 };
                    s.inertia[i][k] += m * (r2 * delta - r[i] * r[k]);
                    s.inertia_rate[i][k] += m * (2.0 * rv * delta - v[i] * r[k] - r[i] * v[k]);
                }
            }
            let h = cross(r, v);
            let hd = cross(r, a);
            for i in 0..3 {
                s.relative_angular_momentum[i] += m * h[i];
                s.relative_angular_momentum_rate[i] += m * hd[i];
            }
            for &j in path {
                for i in 0..3 {
                    s.cm_jacobian[j][i] += m * jac[j][i];
                }
            }
        }
        if s.mass > 0.0 {
            for j in 0..nj {
                for i in 0..3 {
                    s.cm_jacobian[j][i] /= s.mass;
                }
            }
        }
        Ok(&ws.sums)
    }

    /// Position, Jacobian and Hessian (`with_hessian`) of points `x0`
    /// (in F at q = 0) fixed to `body`, at `q`.
    pub fn point_kinematics(
        &self,
        poses: &Poses,
        body: usize,
        x0: V3,
        with_hessian: bool,
    ) -> (V3, Vec<V3>, Vec<Vec<V3>>) {
        let nj = self.n_joints();
        let rb = mat_vec(&poses.rot[body], x0);
        let t = poses.trans[body];
        let r = [rb[0] + t[0], rb[1] + t[1], rb[2] + t[2]];
        let mut jac = vec![[0.0; 3]; nj];
        let path = &self.path[body];
        for &j in path {
            jac[j] = self.joint_jacobian(poses, j, r);
        }
        let mut hess = Vec::new();
        if with_hessian {
            hess = vec![vec![[0.0; 3]; nj]; nj];
            // path is root-most first: a = path[ia] is an ancestor-or-equal of b = path[ib] for ia <= ib.
            for (ia, &a) in path.iter().enumerate() {
                match self.joints[a].kind {
                    // a translation's Jacobian does not turn with the joints
                    JointKind::Prismatic => continue,
                    JointKind::Revolute => {}
                }
                for &b in &path[ia..] {
                    let h = cross(poses.axis[a], jac[b]);
                    hess[a][b] = h;
                    hess[b][a] = h;
                }
            }
        }
        (r, jac, hess)
    }

    /// Positions, body-frame velocities and Jacobians of points fixed to
    /// bodies (panel points), at joint coordinates `q` and rates `qdot`:
    /// `x_i`, `xdot_i = sum_j x_{i,j} qdot_j`, `x_{i,j}` (docs/physics.md sections 2, 5).
    pub fn point_kinematics_many(
        &self,
        body: &[usize],
        x0: &[V3],
        q: &[f64],
        qdot: &[f64],
    ) -> CoreResult<PointKinematics> {
        let nj = self.n_joints();
        check_len("qdot", qdot, nj, 1)?;
        check_finite("qdot", qdot)?;
        if body.len() != x0.len() {
            return Err(crate::error::CoreError::Shape {
                name: "points",
                expected: format!("{} points (one per body index)", body.len()),
                got: format!("{}", x0.len()),
            });
        }
        if let Some(&b) = body.iter().find(|&&b| b >= self.n_bodies()) {
            return Err(crate::error::CoreError::InvalidArgument {
                name: "point body",
                value: b as f64,
                rule: "every point must belong to a body of the model",
            });
        }
        for p in x0 {
            check_finite("points", p)?;
        }
        let poses = self.poses(q)?;
        let mut pos = Vec::with_capacity(x0.len());
        let mut vel = Vec::with_capacity(x0.len());
        let mut jacs = Vec::with_capacity(x0.len());
        for (&b, &p) in body.iter().zip(x0) {
            let (r, jac, _) = self.point_kinematics(&poses, b, p, false);
            let mut v = [0.0; 3];
            for j in 0..nj {
                for k in 0..3 {
                    v[k] += jac[j][k] * qdot[j];
                }
            }
            pos.push(r);
            vel.push(v);
            jacs.push(jac);
        }
        Ok(PointKinematics {
            position: pos,
            velocity: vel,
            jacobian: jacs,
        })
    }

    /// Kinematics of every mass element at a configuration.
    pub fn element_kinematics(&self, c: &Configuration<'_>) -> CoreResult<ElementKinematics> {
        self.check_configuration(c)?;
        let poses = self.poses(c.q)?;
        let ne = self.n_elements();
        let nj = self.n_joints();
        let mut out = ElementKinematics::default();
        for e in 0..ne {
            let b = self.element_body[e];
            let (r, jac, hess) = self.point_kinematics(&poses, b, self.element_pos0[e], true);
            let mut v = [0.0; 3];
            let mut a = [0.0; 3];
            for j in 0..nj {
                for k in 0..3 {
                    v[k] += jac[j][k] * c.qdot[j];
                    a[k] += jac[j][k] * c.qddot[j];
                }
                for l in 0..nj {
                    let w = c.qdot[j] * c.qdot[l];
                    for k in 0..3 {
                        a[k] += hess[j][l][k] * w;
                    }
                }
            }
            out.position.push(r);
            out.jacobian.push(jac);
            out.hessian.push(hess);
            out.velocity.push(v);
            out.acceleration.push(a);
        }
        Ok(out)
    }

    /// The mass sums of docs/physics.md section 2 at a configuration (allocates a
    /// workspace; use [`Self::evaluate`] in loops).
    pub fn mass_sums(&self, c: &Configuration<'_>) -> CoreResult<MassSums> {
        self.mass_sums_with(c, true)
    }

    /// [`Self::mass_sums`], with (`hessian = true`) or without the
    /// second-order geometric terms of v'dot (the paper's Eq. 34).
    pub fn mass_sums_with(&self, c: &Configuration<'_>, hessian: bool) -> CoreResult<MassSums> {
        let mut ws = self.workspace();
        ws.hessian = hessian;
        Ok(self.evaluate(c, &mut ws)?.clone())
    }
}
