//! The state derivative of a morphing aircraft in flight, in one call
//! (docs/physics.md sections 3 to 6): the per-evaluation path of the integrators,
//! of trim, of the linear models and of the actuator loads.
//!
//! [`Flight::evaluate`] runs named stages in order, each reading what the
//! previous ones wrote:
//!
//! 1. [`Flight::kinematics`]: attitude, gravity in body axes, the body and
//!    joint motion read from the state;
//! 2. the mass sums of the multibody model at (q, qdot, qddot)
//!    (`model::Model::evaluate`);
//! 3. [`Flight::external_loads`]: the aerodynamics (an [`Aerodynamics`]
//!    model: none, quasi-steady, quasi-unsteady, unsteady), non-lifting drag, thrust
//!    and the caller's further loads;
//! 4. [`Flight::solve`] ([`equations`]): the coupled 6 x 6 equations about O (the
//!    aerodynamics' apparent mass on the left-hand side), the morphing
//!    forces F1..F4 and moments M1..M4; or the body accelerations given;
//! 5. [`Flight::joint_loads`]: the exact generalized actuator forces Q_j
//!    (docs/physics.md section 6), when asked for;
//! 6. the record: the state derivative and everything computed with it
//!    ([`FlightEvaluation`], laid out for Python by [`crate::record`]).
//!
//! With load-driven joints ([`Flight::evaluate_driven`], docs/physics.md
//! section 8) their accelerations come out of the same evaluation: the
//! generalized forces are affine in qddot, so the stages run at the
//! prescribed accelerations and once more per load-driven joint give the
//! joints' rows of the eliminated mass matrix exactly, and one solve the
//! accelerations at which each such joint's load equals its drive's.
//!
//! State layout (as `morphwing.flight.StateLayout`): NED position (3),
//! attitude quaternion scalar first (4), V_f (3), omega (3), q (nj),
//! qdot (nj). The actuators ([`Actuators`]) give qddot; the commands stay
//! with the caller.

pub mod actuators;
pub mod equations;

pub use crate::aero::{
    AeroLoads, Aerodynamics, LatticeOptions, LatticeStats, Loads, Motion, Panels, PointLoads, UnsteadyOptions,
};
pub use actuators::Actuators;
pub use equations::Accelerations;

use crate::aero::{QuasiSteady, QuasiUnsteady, Unsteady, Vacuum, V3};
use crate::error::{check_finite, check_len, CoreError, CoreResult};
use crate::model::{
    mat_vec, scale, BodyMotion, Configuration, GeneralizedForces, Model, PointForces, Workspace,
};
use crate::vlm::solver::check_density;
use std::sync::Arc;

/// Standard gravity, m/s^2 (docs/physics.md section 1).
pub const G0: f64 = 9.80665;

/// Entries of the state vector before the joint coordinates.
pub const RIGID_STATE: usize = 13;

/// The aerodynamic model of a kernel.
#[derive(Debug, Clone, Copy)]
pub enum AeroModel {
    /// The vacuum.
    None,
    /// The quasi-steady lattice.
    QuasiSteady(LatticeOptions),
    /// The quasi-steady lattice with the unsteady pressure term.
    QuasiUnsteady(LatticeOptions),
    /// Ring vortices with a wake shed once per accepted step.
    Unsteady(UnsteadyOptions),
}

/// Everything of the aircraft besides the model and its aerodynamics.
#[derive(Debug, Clone, Copy)]
pub struct FlightOptions {
    /// Include gravity (m g_b at the CM).
    pub gravity: bool,
    /// Keep the second-order geometric terms of v'dot (false: the paper's
    /// first-order approximation, its Eq. 34).
    pub hessian: bool,
    /// Non-lifting drag area CD0 S + fuselage drag area, m^2 (acts at
    /// `reference_point`, only with a lattice).
    pub drag_area: f64,
    pub reference_point: V3,
    /// Thrust line: point and unit direction, body axes.
    pub thrust_point: V3,
    pub thrust_direction: V3,
}

/// What acts on the aircraft besides its aerodynamics, gravity and its own
/// motion, at one instant.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Surroundings {
    /// Air density, kg/m^3 (the caller's atmosphere).
    pub density: f64,
    /// Thrust magnitude along the thrust line, N.
    pub thrust: f64,
    /// Further external loads (body axes, moment about O).
    pub extra: Loads,
}

/// One evaluation of the state derivative.
#[derive(Debug, Clone, Default)]
pub struct FlightEvaluation {
    /// The state derivative (the q and qdot entries are qdot and qddot).
    pub dx: Vec<f64>,
    /// Vdot_f (body-axis derivative), m/s^2, and omegadot, rad/s^2.
    pub velocity_dot: V3,
    pub omega_dot: V3,
    /// F1..F4 (N) and M1..M4 (N m about O), docs/physics.md section 3.
    pub morphing_force: [V3; 4],
    pub morphing_moment: [V3; 4],
    /// Aerodynamic loads at the solved accelerations, non-lifting drag and
    /// thrust loads.
    pub aero: Loads,
    pub drag: Loads,
    pub thrust: Loads,
    /// g_b = C^T g, m/s^2.
    pub gravity: V3,
    /// The generalized actuator forces, if asked for.
    pub joint_loads: Option<GeneralizedForces>,
}

/// The load-driven joints of an evaluation (docs/physics.md section 8):
/// the drive's generalized force on each (N m, N for a prismatic joint) and
/// the inertia a rotor adds to its own row (kg m^2, kg), reflected through
/// its gear.
#[derive(Debug, Clone, Copy)]
pub struct Drives<'a> {
    /// Whether each joint is load-driven (its qddot solved, not given).
    pub driven: &'a [bool],
    /// The drive's generalized force tau_j on each joint (read where driven).
    pub force: &'a [f64],
    /// The reflected rotor inertia of each joint (read where driven).
    pub inertia: &'a [f64],
}

/// Stage 1's output: the motion read from the state.
#[derive(Debug, Clone, Copy)]
pub struct Kinematics {
    /// The rotation matrix of the normalized attitude quaternion (body to
    /// NED).
    pub rotation: [[f64; 3]; 3],
    /// g_b, m/s^2 (zero without gravity), body axes.
    pub gravity: V3,
    /// V_f, m/s, and omega, rad/s, body axes.
    pub velocity: V3,
    pub omega: V3,
}

/// Stage 3's output.
#[derive(Debug, Clone, Copy, Default)]
pub struct ExternalLoads {
    pub aero: AeroLoads,
    pub drag: Loads,
    pub thrust: Loads,
    pub extra: Loads,
}

impl ExternalLoads {
    /// Everything independent of the body accelerations.
    pub fn fixed(&self) -> Loads {
        self.aero.loads.plus(self.drag).plus(self.thrust).plus(self.extra)
    }
}

/// The compiled flight model with its per-step workspace.
#[derive(Debug)]
pub struct Flight {
    model: Arc<Model>,
    aero: Box<dyn Aerodynamics>,
    opts: FlightOptions,
    ws: Workspace,
    points: PointLoads,
}

impl Flight {
    /// The kernel of `model` with `aero` on `panels` (required by the
    /// lattices, ignored by `AeroModel::None`). Fails on panels that do not
    /// fit the model or do not form a lattice, and on bad options.
    pub fn new(
        model: impl Into<Arc<Model>>,
        panels: Option<Panels>,
        aero: AeroModel,
        opts: FlightOptions,
    ) -> CoreResult<Self> {
        let model = model.into();
        let lattice = |panels: Option<Panels>| {
            panels.map(Arc::new).ok_or(CoreError::InvalidArgument {
                name: "panels",
                value: 0.0,
                rule: "a lattice model needs the panels of the lifting surfaces",
            })
        };
        let aero: Box<dyn Aerodynamics> = match aero {
            AeroModel::None => Box::new(Vacuum),
            AeroModel::QuasiSteady(o) => Box::new(QuasiSteady::new(Arc::clone(&model), lattice(panels)?, o)?),
            AeroModel::QuasiUnsteady(o) => {
                Box::new(QuasiUnsteady::new(Arc::clone(&model), lattice(panels)?, o)?)
            }
            AeroModel::Unsteady(o) => Box::new(Unsteady::new(Arc::clone(&model), lattice(panels)?, o)?),
        };
        Self::with_aerodynamics(model, aero, opts)
    }

    /// The kernel of `model` with any aerodynamic model.
    pub fn with_aerodynamics(
        model: Arc<Model>,
        aero: Box<dyn Aerodynamics>,
        opts: FlightOptions,
    ) -> CoreResult<Self> {
        for (name, v) in [
            ("reference_point", &opts.reference_point),
            ("thrust_point", &opts.thrust_point),
            ("thrust_direction", &opts.thrust_direction),
        ] {
            check_finite(name, v)?;
        }
        if !(opts.drag_area.is_finite() && opts.drag_area >= 0.0) {
            return Err(CoreError::InvalidArgument {
                name: "drag_area",
                value: opts.drag_area,
                rule: "the drag area must be finite and >= 0 m^2",
            });
        }
        if model.mass() <= 0.0 {
            return Err(CoreError::InvalidArgument {
                name: "mass",
                value: model.mass(),
                rule: "the aircraft needs a positive mass to fly",
            });
        }
        let mut ws = model.workspace();
        ws.hessian = opts.hessian;
        Ok(Self {
            model,
            aero,
            opts,
            ws,
            points: PointLoads::default(),
        })
    }

    /// Length of the state vector.
    pub fn state_len(&self) -> usize {
        RIGID_STATE + 2 * self.model.n_joints()
    }

    /// The model flown.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The aerodynamic model's name.
    pub fn aero_name(&self) -> &'static str {
        self.aero.name()
    }

    /// Number of panels (0 without a lattice).
    pub fn n_panels(&self) -> usize {
        self.aero.n_panels()
    }

    /// What the lattice has done so far.
    pub fn stats(&self) -> LatticeStats {
        self.aero.stats()
    }

    /// The quasi-steady panel forces of the last evaluation (`n x 3`, N, at
    /// the force points of the current shape), empty without a lattice.
    pub fn panel_forces(&mut self) -> &[f64] {
        self.aero.panel_forces()
    }

    /// The circulations of the last evaluation, m^2/s.
    pub fn circulation(&mut self) -> &[f64] {
        self.aero.circulation()
    }

    /// Forget the aerodynamics' own state (see [`Aerodynamics::restart`]).
    pub fn restart(&mut self) {
        self.aero.restart();
    }

    /// The aerodynamics' shed wake, if it has one (see
    /// [`Aerodynamics::wake`]).
    pub fn wake(&self) -> Option<(Vec<f64>, Vec<f64>, usize)> {
        self.aero.wake()
    }

    /// The state derivative at state `x` with joint accelerations `qddot`
    /// in `surroundings`; with `joint_loads`, also the generalized actuator
    /// forces.
    pub fn evaluate(
        &mut self,
        x: &[f64],
        qddot: &[f64],
        surroundings: &Surroundings,
        joint_loads: bool,
        out: &mut FlightEvaluation,
    ) -> CoreResult<()> {
        self.evaluate_at(x, qddot, surroundings, None, joint_loads, out)
    }

    /// [`Self::evaluate`] with the body accelerations `(Vdot_f, omegadot)`
    /// given instead of solved (the loads of a prescribed motion); the
    /// derivative then holds them.
    pub fn evaluate_at(
        &mut self,
        x: &[f64],
        qddot: &[f64],
        surroundings: &Surroundings,
        accelerations: Option<[f64; 6]>,
        joint_loads: bool,
        out: &mut FlightEvaluation,
    ) -> CoreResult<()> {
        let nj = self.model.n_joints();
        check_len("state", x, self.state_len(), 1)?;
        check_len("qddot", qddot, nj, 1)?;
        check_finite("state", x)?;
        check_finite("qddot", qddot)?;
        check_surroundings(surroundings)?;
        if let Some(a) = &accelerations {
            check_finite("accelerations", a)?;
        }
        let q = &x[RIGID_STATE..RIGID_STATE + nj];
        let qd = &x[RIGID_STATE + nj..RIGID_STATE + 2 * nj];
        let kin = self.kinematics(x)?;
        let cfg = Configuration { q, qdot: qd, qddot };
        self.ws.hessian = self.opts.hessian;
        self.model.evaluate(&cfg, &mut self.ws)?;
        let motion = Motion {
            rotation: kin.rotation,
            position: [x[0], x[1], x[2]],
            velocity: kin.velocity,
            omega: kin.omega,
            q,
            qdot: qd,
            qddot,
            density: surroundings.density,
        };
        let ext = self.external_loads(&motion, surroundings, joint_loads)?;
        let acc = match accelerations {
            None => self.solve(&kin, &ext)?,
            Some(a) => equations::morphing(self.ws.sums(), &kin, [a[0], a[1], a[2]], [a[3], a[4], a[5]]),
        };
        out.joint_loads = if joint_loads {
            Some(self.joint_loads(&cfg, &kin, &acc)?)
        } else {
            None
        };
        // The record.
        out.dx.clear();
        out.dx.resize(self.state_len(), 0.0);
        out.dx[..3].copy_from_slice(&mat_vec(&kin.rotation, kin.velocity));
        let [ow, ox, oy, oz] = [x[3], x[4], x[5], x[6]];
        let [p, qq, r] = kin.omega;
        out.dx[3] = 0.5 * (-ox * p - oy * qq - oz * r);
        out.dx[4] = 0.5 * (ow * p + oy * r - oz * qq);
        out.dx[5] = 0.5 * (ow * qq + oz * p - ox * r);
        out.dx[6] = 0.5 * (ow * r + ox * qq - oy * p);
        out.dx[7..10].copy_from_slice(&acc.velocity_dot);
        out.dx[10..13].copy_from_slice(&acc.omega_dot);
        out.dx[RIGID_STATE..RIGID_STATE + nj].copy_from_slice(qd);
        out.dx[RIGID_STATE + nj..].copy_from_slice(qddot);
        out.velocity_dot = acc.velocity_dot;
        out.omega_dot = acc.omega_dot;
        out.morphing_force = acc.morphing_force;
        out.morphing_moment = acc.morphing_moment;
        out.aero = ext.aero.at(&acc.body());
        out.drag = ext.drag;
        out.thrust = ext.thrust;
        out.gravity = kin.gravity;
        Ok(())
    }

    /// [`Self::evaluate`] with the joints of `drives.driven` load-driven
    /// (docs/physics.md section 8): their entries of `qddot` are ignored and
    /// solved so that each such joint's generalized force Q_j plus its rotor
    /// inertia times qddot_j equals its drive's force tau_j, the others
    /// prescribed. Q is affine in qddot (the mass sums, the body's 6 x 6
    /// solve with the lattice's apparent mass, the aerodynamics' loads), so
    /// evaluations at the prescribed accelerations and at a unit step of
    /// each load-driven joint give the columns of dQ/dqddot exactly, and one
    /// solve the accelerations; the last evaluation is at the solution, its
    /// joint loads (always computed) those of the drives. The derivative's
    /// qddot entries are the solved accelerations.
    pub fn evaluate_driven(
        &mut self,
        x: &[f64],
        qddot: &[f64],
        surroundings: &Surroundings,
        drives: &Drives<'_>,
        out: &mut FlightEvaluation,
    ) -> CoreResult<()> {
        let nj = self.model.n_joints();
        check_len("qddot", qddot, nj, 1)?;
        if drives.driven.len() != nj {
            return Err(CoreError::Shape {
                name: "driven",
                expected: format!("{nj} flags (one per joint)"),
                got: format!("{} flags", drives.driven.len()),
            });
        }
        check_len("drive force", drives.force, nj, 1)?;
        check_len("drive inertia", drives.inertia, nj, 1)?;
        let free: Vec<usize> = (0..nj).filter(|&j| drives.driven[j]).collect();
        if free.is_empty() {
            return self.evaluate_at(x, qddot, surroundings, None, true, out);
        }
        for &j in &free {
            let (f, i) = (drives.force[j], drives.inertia[j]);
            if !f.is_finite() {
                return Err(CoreError::NotFinite {
                    name: "drive force",
                    index: j,
                    value: f,
                });
            }
            if !(i.is_finite() && i >= 0.0) {
                return Err(CoreError::InvalidArgument {
                    name: "drive inertia",
                    value: i,
                    rule: "a rotor's reflected inertia must be finite and >= 0",
                });
            }
        }
        let mut acc: Vec<f64> = (0..nj)
            .map(|j| if drives.driven[j] { 0.0 } else { qddot[j] })
            .collect();
        let loads = |k: &mut Self, acc: &[f64], out: &mut FlightEvaluation| -> CoreResult<Vec<f64>> {
            k.evaluate_at(x, acc, surroundings, None, true, out)?;
            Ok(out
                .joint_loads
                .as_ref()
                .map(|g| g.total.clone())
                .unwrap_or_default())
        };
        let q0 = loads(self, &acc, out)?;
        let m = free.len();
        let mut k_mat = nalgebra::DMatrix::<f64>::zeros(m, m);
        for (c, &j) in free.iter().enumerate() {
            acc[j] = 1.0;
            let qj = loads(self, &acc, out)?;
            acc[j] = 0.0;
            for (r, &i) in free.iter().enumerate() {
                k_mat[(r, c)] = qj[i] - q0[i];
            }
            k_mat[(c, c)] += drives.inertia[j];
        }
        let rhs = nalgebra::DVector::from_iterator(m, free.iter().map(|&i| drives.force[i] - q0[i]));
        let lu = k_mat.clone().lu();
        let sol = lu.solve(&rhs);
        let scale = k_mat.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let pivots = lu.u().diagonal();
        if let Some((r, p)) = pivots
            .iter()
            .enumerate()
            .find(|(_, p)| !p.is_finite() || p.abs() <= 1e-12 * scale)
        {
            return Err(CoreError::SingularDrivenJoints {
                joint: free[r],
                pivot: *p,
            });
        }
        let sol = sol.ok_or(CoreError::SingularDrivenJoints {
            joint: free[0],
            pivot: 0.0,
        })?;
        for (r, &j) in free.iter().enumerate() {
            acc[j] = sol[r];
        }
        check_finite("joint accelerations", &acc)?;
        self.evaluate_at(x, &acc, surroundings, None, true, out)
    }

    /// Stage 1: the attitude (the quaternion normalized), gravity in body
    /// axes, the body's velocity and rates.
    pub fn kinematics(&self, x: &[f64]) -> CoreResult<Kinematics> {
        let quat = [x[3], x[4], x[5], x[6]];
        let qn = (quat.iter().map(|v| v * v).sum::<f64>()).sqrt();
        if qn < 1e-12 {
            return Err(CoreError::InvalidArgument {
                name: "attitude quaternion norm",
                value: qn,
                rule: "the attitude quaternion must be non-zero",
            });
        }
        let [qw, qx, qy, qz] = quat.map(|v| v / qn);
        let c = [
            [
                1.0 - 2.0 * (qy * qy + qz * qz),
                2.0 * (qx * qy - qw * qz),
                2.0 * (qx * qz + qw * qy),
            ],
            [
                2.0 * (qx * qy + qw * qz),
                1.0 - 2.0 * (qx * qx + qz * qz),
                2.0 * (qy * qz - qw * qx),
            ],
            [
                2.0 * (qx * qz - qw * qy),
                2.0 * (qy * qz + qw * qx),
                1.0 - 2.0 * (qx * qx + qy * qy),
            ],
        ];
        let gravity = if self.opts.gravity {
            [c[2][0] * G0, c[2][1] * G0, c[2][2] * G0]
        } else {
            [0.0; 3]
        };
        Ok(Kinematics {
            rotation: c,
            gravity,
            velocity: [x[7], x[8], x[9]],
            omega: [x[10], x[11], x[12]],
        })
    }

    /// Stage 3: the aerodynamics, non-lifting drag (with a lattice), thrust
    /// and the further loads.
    pub fn external_loads(
        &mut self,
        motion: &Motion<'_>,
        env: &Surroundings,
        forces: bool,
    ) -> CoreResult<ExternalLoads> {
        let aero = self.aero.loads(motion, forces)?;
        let mut drag = Loads::default();
        if self.aero.n_panels() > 0 && self.opts.drag_area > 0.0 {
            let u = scale(-1.0, motion.velocity);
            let speed = (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt();
            drag = Loads::at(
                self.opts.reference_point,
                scale(0.5 * motion.density * speed * self.opts.drag_area, u),
            );
        }
        let thrust = Loads::at(
            self.opts.thrust_point,
            scale(env.thrust, self.opts.thrust_direction),
        );
        Ok(ExternalLoads {
            aero,
            drag,
            thrust,
            extra: env.extra,
        })
    }

    /// Stage 4: the coupled equations of motion (`equations::solve`).
    pub fn solve(&self, kin: &Kinematics, ext: &ExternalLoads) -> CoreResult<Accelerations> {
        equations::solve(self.ws.sums(), kin, ext)
    }

    /// Stage 5: the generalized actuator forces at the accelerations of
    /// stage 4, with the aerodynamics' point forces there.
    pub fn joint_loads(
        &mut self,
        cfg: &Configuration<'_>,
        kin: &Kinematics,
        acc: &Accelerations,
    ) -> CoreResult<GeneralizedForces> {
        let motion = BodyMotion {
            velocity: kin.velocity,
            omega: kin.omega,
            velocity_dot: acc.velocity_dot,
            omega_dot: acc.omega_dot,
            gravity: kin.gravity,
        };
        self.aero.point_loads(&acc.body(), &mut self.points);
        let pf = PointForces {
            body: &self.points.body,
            point0: &self.points.point0,
            force: &self.points.force,
        };
        self.model
            .generalized_forces(cfg, &motion, &pf, self.opts.hessian, &mut self.ws)
    }

    /// Advance the aerodynamics' own state over an accepted step ending at
    /// time `t` in state `x` with joint accelerations `qddot`.
    pub fn advance(&mut self, t: f64, x: &[f64], qddot: &[f64], density: f64) -> CoreResult<()> {
        let nj = self.model.n_joints();
        check_len("state", x, self.state_len(), 1)?;
        check_len("qddot", qddot, nj, 1)?;
        check_finite("state", x)?;
        let kin = self.kinematics(x)?;
        let motion = Motion {
            rotation: kin.rotation,
            position: [x[0], x[1], x[2]],
            velocity: kin.velocity,
            omega: kin.omega,
            q: &x[RIGID_STATE..RIGID_STATE + nj],
            qdot: &x[RIGID_STATE + nj..RIGID_STATE + 2 * nj],
            qddot,
            density,
        };
        self.aero.advance(t, &motion)
    }
}

fn check_surroundings(s: &Surroundings) -> CoreResult<()> {
    check_finite("extra force", &s.extra.force)?;
    check_finite("extra moment", &s.extra.moment)?;
    check_density(s.density)?;
    if !s.thrust.is_finite() {
        return Err(CoreError::InvalidArgument {
            name: "thrust",
            value: s.thrust,
            rule: "thrust must be a finite number of N",
        });
    }
    Ok(())
}
