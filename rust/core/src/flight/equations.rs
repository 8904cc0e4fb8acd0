//! The equations of motion of docs/physics.md section 3: the extended rigid-body
//! equations about the body-frame origin O, with the morphing forces F1..F4
//! and moments M1..M4 from the mass sums, and the aerodynamics' apparent
//! mass on the left-hand side (stage 4 of the flight kernel).

use super::{ExternalLoads, Kinematics};
use crate::aero::V3;
use crate::error::{check_finite, CoreError, CoreResult};
use crate::model::{add, cross, mat_vec, scale, MassSums};
use nalgebra::{Matrix6, Vector6};

/// The body accelerations and the morphing loads (stage 4's output).
#[derive(Debug, Clone, Copy, Default)]
pub struct Accelerations {
    /// Vdot_f (m/s^2) and omegadot (rad/s^2), body axes.
    pub velocity_dot: V3,
    pub omega_dot: V3,
    /// F1..F4, N, and M1..M4, N m about O, body axes.
    pub morphing_force: [V3; 4],
    pub morphing_moment: [V3; 4],
}

impl Accelerations {
    /// `(Vdot_f, omegadot)`.
    pub fn body(&self) -> [f64; 6] {
        let (v, w) = (self.velocity_dot, self.omega_dot);
        [v[0], v[1], v[2], w[0], w[1], w[2]]
    }
}

/// The morphing forces and moments at body accelerations (Vdot_f,
/// omegadot), from the mass sums of stage 2.
pub fn morphing(s: &MassSums, kin: &Kinematics, v_dot: V3, w_dot: V3) -> Accelerations {
    let (v, w) = (kin.velocity, kin.omega);
    let md = s.first_moment;
    let a_o = add(v_dot, cross(w, v));
    Accelerations {
        velocity_dot: v_dot,
        omega_dot: w_dot,
        morphing_force: [
            scale(-1.0, s.first_moment_accel),
            scale(-2.0, cross(w, s.first_moment_rate)),
            scale(-1.0, cross(w_dot, md)),
            scale(-1.0, cross(w, cross(w, md))),
        ],
        morphing_moment: [
            scale(-1.0, mat_vec(&s.inertia_rate, w)),
            scale(-1.0, cross(md, a_o)),
            scale(-1.0, cross(w, s.relative_angular_momentum)),
            scale(-1.0, s.relative_angular_momentum_rate),
        ],
    }
}

/// The coupled equations of docs/physics.md section 3 about O,
///
/// ```text
/// m a_O + m omegadot x dr_cm = F_ext + m g_b + F1 + F2 + F4
/// J omegadot + m dr_cm x a_O = tau_ext + m dr_cm x g_b - omega x J omega + M1 + M3 + M4
/// ```
///
/// (a_O = Vdot_f + omega x V_f), one 6 x 6 system whose matrix is the
/// spatial inertia at O minus the aerodynamics' apparent mass, solved
/// every evaluation (nothing lagged).
pub fn solve(s: &MassSums, kin: &Kinematics, ext: &ExternalLoads) -> CoreResult<Accelerations> {
    let (v, w, g_b) = (kin.velocity, kin.omega, kin.gravity);
    let m = s.mass;
    let md = s.first_moment;
    let f1 = scale(-1.0, s.first_moment_accel);
    let f2 = scale(-2.0, cross(w, s.first_moment_rate));
    let f4 = scale(-1.0, cross(w, cross(w, md)));
    let m1 = scale(-1.0, mat_vec(&s.inertia_rate, w));
    let m3 = scale(-1.0, cross(w, s.relative_angular_momentum));
    let m4 = scale(-1.0, s.relative_angular_momentum_rate);
    let fixed = ext.fixed();
    let rhs_f = add(add(fixed.force, scale(m, g_b)), add(add(f1, f2), f4));
    let rhs_m = add(
        add(fixed.moment, cross(md, g_b)),
        add(
            add(scale(-1.0, cross(w, mat_vec(&s.inertia, w))), m1),
            add(m3, m4),
        ),
    );
    // Spatial inertia at O: [[m 1, -[md x]], [[md x], J]].
    let mut a = Matrix6::<f64>::zeros();
    let dx = [[0.0, -md[2], md[1]], [md[2], 0.0, -md[0]], [-md[1], md[0], 0.0]];
    for i in 0..3 {
        a[(i, i)] = m;
        for k in 0..3 {
            a[(i, 3 + k)] = -dx[i][k];
            a[(3 + i, k)] = dx[i][k];
            a[(3 + i, 3 + k)] = s.inertia[i][k];
        }
    }
    let mut b = Vector6::new(rhs_f[0], rhs_f[1], rhs_f[2], rhs_m[0], rhs_m[1], rhs_m[2]);
    if let Some(rate) = &ext.aero.rate {
        // Loads L0 + B_V Vdot_f + B_w omegadot with Vdot_f = a_O - omega x V_f.
        let wv = cross(w, v);
        for r in 0..6 {
            for c in 0..6 {
                a[(r, c)] -= rate[r][c];
            }
            b[r] -= rate[r][0] * wv[0] + rate[r][1] * wv[1] + rate[r][2] * wv[2];
        }
    }
    let sol = a.lu().solve(&b).ok_or(CoreError::SingularInertia {
        mass: m,
        apparent_mass: ext.aero.rate.is_some(),
    })?;
    let a_o = [sol[0], sol[1], sol[2]];
    let w_dot = [sol[3], sol[4], sol[5]];
    let v_dot = add(a_o, scale(-1.0, cross(w, v)));
    check_finite(
        "accelerations",
        &[v_dot[0], v_dot[1], v_dot[2], w_dot[0], w_dot[1], w_dot[2]],
    )?;
    Ok(morphing(s, kin, v_dot, w_dot))
}
