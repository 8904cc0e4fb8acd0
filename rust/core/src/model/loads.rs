//! Generalized actuator forces Q_j (docs/physics.md section 6): what each joint's
//! actuator must supply to make the joint follow its motion, exactly, split
//! into the terms that sum to it, and the paper's Eqs. 27-30 beside them.
//!
//! ```text
//! Q_j = sum_e m_e a_e . r_{e,j} - sum_i F_i . x_{i,j} - m g_b . dr_cm,j
//! a_e = a_O + omegadot x r_e + omega x (omega x r_e) + 2 omega x v'_e + v'dot_e
//! ```
//!
//! One pass over the elements serves every joint: each element contributes
//! to the joints on its body's path only.

use super::eval::{add, cross, dot, Configuration, Workspace};
use super::{JointKind, Model};
use crate::error::{check_finite, CoreError, CoreResult};

type V3 = [f64; 3];

/// Motion of the body frame and gravity at one instant, body axes.
#[derive(Debug, Clone, Copy, Default)]
pub struct BodyMotion {
    /// V_f, m/s.
    pub velocity: V3,
    /// omega, rad/s.
    pub omega: V3,
    /// Vdot_f (body-axis derivative), m/s^2.
    pub velocity_dot: V3,
    /// omegadot, rad/s^2.
    pub omega_dot: V3,
    /// g_b = C^T g, m/s^2.
    pub gravity: V3,
}

/// External point forces on bodies (panel forces): `body[i]` carries the
/// force `force[i]` (N, body axes, at the current configuration) applied at
/// the point `point0[i]` (m, F at q = 0).
#[derive(Debug, Clone, Copy)]
pub struct PointForces<'a> {
    pub body: &'a [usize],
    pub point0: &'a [V3],
    pub force: &'a [V3],
}

/// Per-joint generalized forces, N m (N for prismatic joints), in the
/// model's joint order.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct GeneralizedForces {
    /// The exact Q_j: the sum of the seven terms below.
    pub total: Vec<f64>,
    /// m a_O . dr_cm,j (the paper's Q_CM, Eq. 27).
    pub cm: Vec<f64>,
    /// sum m (omegadot x r + omega x (omega x r)) . r_j.
    pub rotation: Vec<f64>,
    /// sum m (2 omega x v') . r_j.
    pub coriolis: Vec<f64>,
    /// sum m (sum_k r_k qddot_k) . r_j.
    pub morph_accel: Vec<f64>,
    /// sum m (sum_kl r_kl qdot_k qdot_l) . r_j (zero when Hessians are dropped).
    pub morph_hessian: Vec<f64>,
    /// -sum_i F_i . x_{i,j}.
    pub aero: Vec<f64>,
    /// -m g_b . dr_cm,j.
    pub gravity: Vec<f64>,
    /// The paper's Q_Panel (Eq. 28, Coriolis factor 3).
    pub paper_panel: Vec<f64>,
    /// The paper's Q_Panel-Rate (Eq. 29): sum m (omega x r + v') . d/dt r_j.
    pub paper_panel_rate: Vec<f64>,
    /// The paper's Q_Mixed (Eq. 30) read with dr_e/dq_j inside the integral.
    pub paper_mixed: Vec<f64>,
    /// Q_Mixed read literally, with dr_cm/dq_j inside the integral.
    pub paper_mixed_literal: Vec<f64>,
}

impl GeneralizedForces {
    /// All terms zero for `nj` joints.
    pub fn zeros(nj: usize) -> Self {
        let z = vec![0.0; nj];
        Self {
            total: z.clone(),
            cm: z.clone(),
            rotation: z.clone(),
            coriolis: z.clone(),
            morph_accel: z.clone(),
            morph_hessian: z.clone(),
            aero: z.clone(),
            gravity: z.clone(),
            paper_panel: z.clone(),
            paper_panel_rate: z.clone(),
            paper_mixed: z.clone(),
            paper_mixed_literal: z,
        }
    }
}

impl Model {
    /// The generalized actuator forces at one instant (docs/physics.md section 6).
    ///
    /// `hessian = false` drops every second-order geometric term (the
    /// paper's first-order Taylor approximation, its Eq. 34): the
    /// `morph_hessian` term and Q_Panel-Rate are zero and v'dot keeps only
    /// its Jacobian part. Evaluates the model into `ws` first (setting
    /// `ws.hessian`).
    pub fn generalized_forces(
        &self,
        c: &Configuration<'_>,
        motion: &BodyMotion,
        forces: &PointForces<'_>,
        hessian: bool,
        ws: &mut Workspace,
    ) -> CoreResult<GeneralizedForces> {
        for (name, v) in [
            ("velocity_body", &motion.velocity),
            ("omega_body", &motion.omega),
            ("velocity_dot_body", &motion.velocity_dot),
            ("omega_dot_body", &motion.omega_dot),
            ("gravity_body", &motion.gravity),
        ] {
            check_finite(name, v)?;
        }
        let np = forces.body.len();
        if forces.point0.len() != np || forces.force.len() != np {
            return Err(CoreError::Shape {
                name: "point forces",
                expected: format!("{np} points and {np} forces (one per body index)"),
                got: format!("{} points, {} forces", forces.point0.len(), forces.force.len()),
            });
        }
        if let Some(&b) = forces.body.iter().find(|&&b| b >= self.n_bodies()) {
            return Err(CoreError::InvalidArgument {
                name: "force body",
                value: b as f64,
                rule: "every force must act on a body of the model",
            });
        }
        for i in 0..np {
            check_finite("points", &forces.point0[i])?;
            check_finite("forces", &forces.force[i])?;
        }
        ws.hessian = hessian;
        self.evaluate(c, ws)?;
        let nj = self.n_joints();
        let mut g = GeneralizedForces::zeros(nj);
        let w = motion.omega;
        let wd = motion.omega_dot;
        let a_o = add(motion.velocity_dot, cross(w, motion.velocity));
        let m_total = ws.sums().mass;
        let md = ws.sums().first_moment;
        let md_rate = ws.sums().first_moment_rate;
        for j in 0..nj {
            let mj = {
                let cj = ws.sums().cm_jacobian[j];
                [m_total * cj[0], m_total * cj[1], m_total * cj[2]]
            };
            g.cm[j] = dot(a_o, mj);
            g.gravity[j] = -dot(motion.gravity, mj);
            // literal Eq. 30: (omega x m dr_cm + m dr_cm') . (omega x dr_cm,j)
            let lhs = add(cross(w, md), md_rate);
            g.paper_mixed_literal[j] = dot(lhs, cross(w, ws.sums().cm_jacobian[j]));
        }
        for e in 0..self.n_elements() {
            let m = self.element_mass[e];
            let r = ws.position[e];
            let v = ws.velocity[e];
            let jac = &ws.jacobian[e * nj..(e + 1) * nj];
            let path = &self.path[self.element_body[e]];
            let mut acc_j = [0.0; 3];
            for &k in path {
                for i in 0..3 {
                    acc_j[i] += jac[k][i] * c.qddot[k];
                }
            }
            let a_full = ws.acceleration[e];
            let a_h = if hessian {
                [a_full[0] - acc_j[0], a_full[1] - acc_j[1], a_full[2] - acc_j[2]]
            } else {
                [0.0; 3]
            };
            let w_r = cross(w, r);
            let rot = add(cross(wd, r), cross(w, w_r));
            let cor = cross(w, v);
            let cor2 = [2.0 * cor[0], 2.0 * cor[1], 2.0 * cor[2]];
            let rel = add(w_r, v); // omega x r + v'
                                   // Per joint on the path; d/dt r_j = sum_k r_jk qdot_k for Q_Panel-Rate.
            for (ij, &j) in path.iter().enumerate() {
                let rj = jac[j];
                g.rotation[j] += m * dot(rot, rj);
                g.coriolis[j] += m * dot(cor2, rj);
                g.morph_accel[j] += m * dot(acc_j, rj);
                g.morph_hessian[j] += m * dot(a_h, rj);
                let panel = add(
                    add(rot, [3.0 * cor[0], 3.0 * cor[1], 3.0 * cor[2]]),
                    add(acc_j, a_h),
                );
                g.paper_panel[j] += m * dot(panel, rj);
                g.paper_mixed[j] += m * dot(rel, cross(w, rj));
                if hessian {
                    // d/dt r_j = sum_k r_jk qdot_k (docs/physics.md section 2's Hessian)
                    let mut rate = [0.0; 3];
                    for &k in &path[..=ij] {
                        match self.joints[k].kind {
                            JointKind::Revolute => {
                                let h = cross(ws.poses.axis[k], rj);
                                for i in 0..3 {
                                    rate[i] += c.qdot[k] * h[i];
                                }
                            }
                            JointKind::Prismatic => {}
                        }
                    }
                    let rotates = match self.joints[j].kind {
                        JointKind::Revolute => true,
                        JointKind::Prismatic => false,
                    };
                    if rotates {
                        let mut tail = [0.0; 3];
                        for &k in &path[ij + 1..] {
                            for i in 0..3 {
                                tail[i] += c.qdot[k] * jac[k][i];
                            }
                        }
                        let h = cross(ws.poses.axis[j], tail);
                        for i in 0..3 {
                            rate[i] += h[i];
                        }
                    }
                    g.paper_panel_rate[j] += m * dot(rel, rate);
                }
            }
        }
        for i in 0..np {
            let b = forces.body[i];
            let x0 = forces.point0[i];
            let rb = {
                let rm = &ws.poses.rot[b];
                [dot(rm[0], x0), dot(rm[1], x0), dot(rm[2], x0)]
            };
            let x = add(rb, ws.poses.trans[b]);
            let f = forces.force[i];
            for &j in &self.path[b] {
                g.aero[j] -= dot(f, self.joint_jacobian(&ws.poses, j, x));
            }
        }
        for j in 0..nj {
            g.total[j] = g.cm[j]
                + g.rotation[j]
                + g.coriolis[j]
                + g.morph_accel[j]
                + g.morph_hessian[j]
                + g.aero[j]
                + g.gravity[j];
        }
        Ok(g)
    }
}
