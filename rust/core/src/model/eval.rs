//! Kinematics of the mass elements and the sums the dynamics need, exact
//! (analytic Jacobians and Hessians; SPEC.md section 2).

use super::{JointKind, Model};
use crate::error::{check_finite, check_len, CoreResult};

type V3 = [f64; 3];

#[inline]
fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[inline]
fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// 3x3 rotation by `angle` about the unit `axis` (Rodrigues), row-major.
fn rotation(axis: V3, angle: f64) -> [[f64; 3]; 3] {
    let (s, c) = angle.sin_cos();
    let t = 1.0 - c;
    let [x, y, z] = axis;
    [
        [c + x * x * t, x * y * t - z * s, x * z * t + y * s],
        [y * x * t + z * s, c + y * y * t, y * z * t - x * s],
        [z * x * t - y * s, z * y * t + x * s, c + z * z * t],
    ]
}

fn mat_vec(m: &[[f64; 3]; 3], v: V3) -> V3 {
    [dot(m[0], v), dot(m[1], v), dot(m[2], v)]
}

fn mat_mul(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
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
    /// x = rot[b] x0 + trans[b] maps body b's points from q = 0 to q.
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

/// The mass sums of SPEC.md section 2 at a configuration (about O, in F).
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
        let nj = self.n_joints();
        check_len("q", q, nj, 1)?;
        check_finite("q", q)?;
        let nb = self.n_bodies();
        let eye = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let mut rot = vec![eye; nb];
        let mut trans = vec![[0.0; 3]; nb];
        let mut axis = vec![[0.0; 3]; nj];
        let mut origin = vec![[0.0; 3]; nj];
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
            let rp = rot[p];
            let tp = trans[p];
            rot[b] = mat_mul(&rp, &rj);
            let rt = mat_vec(&rp, tj);
            trans[b] = [rt[0] + tp[0], rt[1] + tp[1], rt[2] + tp[2]];
            axis[j] = mat_vec(&rp, jt.axis);
            let ro = mat_vec(&rp, jt.origin);
            origin[j] = [ro[0] + tp[0], ro[1] + tp[1], ro[2] + tp[2]];
        }
        Ok(Poses {
            rot,
            trans,
            axis,
            origin,
        })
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
            jac[j] = match self.joints[j].kind {
                JointKind::Revolute => {
                    let c = poses.origin[j];
                    cross(poses.axis[j], [r[0] - c[0], r[1] - c[1], r[2] - c[2]])
                }
                JointKind::Prismatic => poses.axis[j],
            };
        }
        let mut hess = Vec::new();
        if with_hessian {
            hess = vec![vec![[0.0; 3]; nj]; nj];
            // path is root-most first: a = path[ia] is an ancestor-or-equal of b = path[ib] for ia <= ib.
            for (ia, &a) in path.iter().enumerate() {
                if self.joints[a].kind == JointKind::Prismatic {
                    continue;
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
    /// `x_i`, `xdot_i = sum_j x_{i,j} qdot_j`, `x_{i,j}` (SPEC.md sections 2, 5).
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

    /// The mass sums of SPEC.md section 2 at a configuration.
    pub fn mass_sums(&self, c: &Configuration<'_>) -> CoreResult<MassSums> {
        let k = self.element_kinematics(c)?;
        let nj = self.n_joints();
        let mut s = MassSums {
            mass: self.total_mass,
            cm_jacobian: vec![[0.0; 3]; nj],
            ..Default::default()
        };
        for e in 0..self.n_elements() {
            let m = self.element_mass[e];
            let (r, v, a) = (k.position[e], k.velocity[e], k.acceleration[e]);
            let r2 = dot(r, r);
            let rv = dot(r, v);
            for i in 0..3 {
                s.first_moment[i] += m * r[i];
                s.first_moment_rate[i] += m * v[i];
                s.first_moment_accel[i] += m * a[i];
                for j in 0..3 {
                    let delta = if i == j { 1.0 } else { 0.0 };
                    s.inertia[i][j] += m * (r2 * delta - r[i] * r[j]);
                    s.inertia_rate[i][j] += m * (2.0 * rv * delta - v[i] * r[j] - r[i] * v[j]);
                }
            }
            let h = cross(r, v);
            let hd = cross(r, a);
            for i in 0..3 {
                s.relative_angular_momentum[i] += m * h[i];
                s.relative_angular_momentum_rate[i] += m * hd[i];
            }
            for j in 0..nj {
                for i in 0..3 {
                    s.cm_jacobian[j][i] += m * k.jacobian[e][j][i];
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
        Ok(s)
    }
}
