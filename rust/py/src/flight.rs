//! Bindings of the flight kernel: the state derivative in one call.

use std::sync::{Arc, Mutex};

use morphwing_core::flight::{
    Actuators as CoreActuators, AeroModel, Drives, Flight, FlightEvaluation, FlightOptions, LatticeOptions,
    Loads, Panels, Surroundings, UnsteadyOptions,
};
use morphwing_core::record::{self, Size};
use morphwing_core::vlm::unsteady::WakeOptions;
use numpy::{PyArray1, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::{component_ids, flags, indices, slice, view_f64, view_i64};
use crate::errors::{InputError, PyCoreError};
use crate::model::MultibodyModel;

/// Two float64 arrays.
type Pair<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>);

/// The load-driven joints of a call: which, their drives' forces and their
/// reflected rotor inertias (docs/physics.md section 8).
type DriveArgs = (Vec<bool>, Vec<f64>, Vec<f64>);

/// The aerodynamic models, as the Python API spells them.
const AERO_MODELS: [&str; 4] = ["none", "quasi-steady", "quasi-unsteady", "unsteady"];

/// The state derivative of an aircraft in flight in one call (docs/physics.md
/// sections 3 to 6), as the stages of `morphwing_core::flight`, with the
/// aerodynamic model `aero`: "none", "quasi-steady" (the lattice reused
/// while the shape stays put, refitted, mirrored or interpolated when it
/// moves), "quasi-unsteady" (plus the unsteady pressure term and its
/// apparent mass) or "unsteady" (ring vortices and a wake shed once per
/// accepted step, `advance`; `dt` the flight's fixed step, `steps` its
/// number, `wake_*` the wake's options as `UnsteadyLattice`'s).
///
/// `corners` (n, 4, 3) float64 in F at q = 0, `strips` (n,) int64 and
/// `panel_body` (n,) int64 give the lattice (all three, or none for the
/// vacuum). The state layout is `morphwing.flight.StateLayout`.
#[derive(Debug)]
#[pyclass(frozen, module = "morphwing._core")]
pub struct FlightKernel {
    inner: Mutex<Flight>,
    n_joints: usize,
    state_len: usize,
}

impl FlightKernel {
    /// One evaluation at (x, qddot) in `env`: the derivative and, with
    /// `record_out`, the evaluation record.
    #[allow(clippy::too_many_arguments)] // the evaluation's inputs and two flags
    fn eval(
        &self,
        x: &Bound<'_, PyAny>,
        qddot: &Bound<'_, PyAny>,
        env: &Surroundings,
        accelerations: Option<[f64; 6]>,
        joint_loads: bool,
        record_out: bool,
        drives: Option<&DriveArgs>,
    ) -> PyResult<(Vec<f64>, Vec<f64>)> {
        let xv = view_f64(x, "x", &[Some(self.state_len)])?;
        let qv = view_f64(qddot, "qddot", &[Some(self.n_joints)])?;
        let (xs, qs) = (slice(&xv, "x")?, slice(&qv, "qddot")?);
        self.run(|k| {
            let mut ev = FlightEvaluation::default();
            match drives {
                Some((driven, force, inertia)) => k.evaluate_driven(
                    xs,
                    qs,
                    env,
                    &Drives {
                        driven,
                        force,
                        inertia,
                    },
                    &mut ev,
                ),
                None => k.evaluate_at(xs, qs, env, accelerations, joint_loads, &mut ev),
            }
            .map_err(PyCoreError::from)?;
            let mut rec = Vec::new();
            if record_out {
                record::write(&ev, &mut rec);
            }
            Ok((ev.dx, rec))
        })
    }

    /// The load-driven joints of a call: all three arrays, or none.
    fn drive_args(
        &self,
        driven: Option<&Bound<'_, PyAny>>,
        force: Option<&Bound<'_, PyAny>>,
        inertia: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Option<DriveArgs>> {
        let nj = self.n_joints;
        match (driven, force, inertia) {
            (None, None, None) => Ok(None),
            (Some(d), Some(f), Some(i)) => {
                let d = flags(d, "driven", nj)?;
                let f = slice(&view_f64(f, "drive_force", &[Some(nj)])?, "drive_force")?.to_vec();
                let i = slice(&view_f64(i, "drive_inertia", &[Some(nj)])?, "drive_inertia")?.to_vec();
                Ok(Some((d, f, i)))
            }
            _ => Err(InputError::new_err(
                "driven, drive_force and drive_inertia: give all three (load-driven joints) or none",
            )),
        }
    }

    fn run<T>(&self, f: impl FnOnce(&mut Flight) -> PyResult<T>) -> PyResult<T> {
        let mut k = self
            .inner
            .lock()
            .map_err(|_| InputError::new_err("the flight kernel was poisoned by an earlier panic"))?;
        f(&mut k)
    }
}

fn surroundings(
    density: f64,
    thrust: f64,
    force: Option<[f64; 3]>,
    moment: Option<[f64; 3]>,
) -> Surroundings {
    Surroundings {
        density,
        thrust,
        extra: Loads {
            force: force.unwrap_or([0.0; 3]),
            moment: moment.unwrap_or([0.0; 3]),
        },
    }
}

#[pymethods]
impl FlightKernel {
    #[new]
    #[pyo3(signature = (
        model, corners = None, strips = None, panel_body = None, *, aero = None,
        trailing = [-1.0, 0.0, 0.0], gravity = true, hessian = true, drag_area = 0.0,
        reference_point = [0.0; 3], thrust_point = [0.0; 3], thrust_direction = [1.0, 0.0, 0.0],
        reuse = true, shape_tolerance = 1e-12, interpolate = true, interpolation_step = 1e-4,
        incidence = None, placement = None, components = None, no_wake = None, chord_legs = None,
        dt = 0.0, steps = 0, wake_free = false, wake_core_radius = 0.0, wake_max_rows = 200,
        wake_coarsen = 0.25,
    ))]
    #[allow(clippy::too_many_arguments)] // one keyword per option of the kernel
    fn new(
        py: Python<'_>,
        model: &MultibodyModel,
        corners: Option<&Bound<'_, PyAny>>,
        strips: Option<&Bound<'_, PyAny>>,
        panel_body: Option<&Bound<'_, PyAny>>,
        aero: Option<&str>,
        trailing: [f64; 3],
        gravity: bool,
        hessian: bool,
        drag_area: f64,
        reference_point: [f64; 3],
        thrust_point: [f64; 3],
        thrust_direction: [f64; 3],
        reuse: bool,
        shape_tolerance: f64,
        interpolate: bool,
        interpolation_step: f64,
        incidence: Option<&Bound<'_, PyAny>>,
        placement: Option<&Bound<'_, PyAny>>,
        components: Option<&Bound<'_, PyAny>>,
        no_wake: Option<&Bound<'_, PyAny>>,
        chord_legs: Option<&Bound<'_, PyAny>>,
        dt: f64,
        steps: usize,
        wake_free: bool,
        wake_core_radius: f64,
        wake_max_rows: usize,
        wake_coarsen: f64,
    ) -> PyResult<Self> {
        let panels = match (corners, strips, panel_body) {
            (None, None, None) => None,
            (Some(c), Some(s), Some(b)) => {
                let s = view_i64(s, "strips", None)?;
                let n = s.shape()[0];
                let b = view_i64(b, "panel_body", Some(n))?;
                let c = view_f64(c, "corners", &[Some(n), Some(4), Some(3)])?;
                let incidence = match incidence {
                    None => Vec::new(),
                    Some(v) => slice(&view_f64(v, "incidence", &[Some(n)])?, "incidence")?.to_vec(),
                };
                let placement = match placement {
                    None => Vec::new(),
                    Some(v) => slice(&view_f64(v, "placement", &[Some(n), Some(3)])?, "placement")?.to_vec(),
                };
                let component = match components {
                    None => Vec::new(),
                    Some(v) => component_ids(v, n)?,
                };
                let no_wake = match no_wake {
                    None => Vec::new(),
                    Some(v) => flags(v, "no_wake", n)?,
                };
                let chord_legs = match chord_legs {
                    None => Vec::new(),
                    Some(v) => flags(v, "chord_legs", n)?,
                };
                Some(Panels {
                    corners0: slice(&c, "corners")?.to_vec(),
                    strips: indices(slice(&s, "strips")?, "strips")?,
                    body: indices(slice(&b, "panel_body")?, "panel_body")?,
                    trailing,
                    incidence,
                    placement,
                    component,
                    no_wake,
                    chord_legs,
                })
            }
            _ => {
                return Err(InputError::new_err(
                    "corners, strips and panel_body: give all three (a lattice) or none (vacuum)",
                ))
            }
        };
        let opts = FlightOptions {
            gravity,
            hessian,
            drag_area,
            reference_point,
            thrust_point,
            thrust_direction,
        };
        let lattice = LatticeOptions {
            reuse,
            shape_tolerance,
            interpolate,
            interpolation_step,
        };
        let name = aero.unwrap_or(if panels.is_some() { "quasi-steady" } else { "none" });
        let aero = match (name, panels.is_some()) {
            ("none", false) => AeroModel::None,
            ("quasi-steady", true) => AeroModel::QuasiSteady(lattice),
            ("quasi-unsteady", true) => AeroModel::QuasiUnsteady(lattice),
            ("unsteady", true) => AeroModel::Unsteady(UnsteadyOptions {
                wake: WakeOptions {
                    free: wake_free,
                    core_radius: wake_core_radius,
                    max_rows: wake_max_rows,
                    coarsen: wake_coarsen,
                },
                dt,
                steps,
            }),
            ("none", true) => {
                return Err(InputError::new_err(
                    "aero = 'none' takes no lattice: leave corners, strips and panel_body out",
                ))
            }
            (n, false) if AERO_MODELS.contains(&n) => {
                return Err(InputError::new_err(format!(
                    "aero = {n:?} needs the lattice: give corners, strips and panel_body"
                )))
            }
            (n, _) => {
                return Err(InputError::new_err(format!(
                    "aero = {n:?} is invalid: choose one of {}",
                    AERO_MODELS.join(", ")
                )))
            }
        };
        let m = Arc::clone(&model.inner);
        let flight = py
            .detach(|| Flight::new(m, panels, aero, opts))
            .map_err(PyCoreError::from)?;
        let (n_joints, state_len) = (flight.model().n_joints(), flight.state_len());
        Ok(Self {
            inner: Mutex::new(flight),
            n_joints,
            state_len,
        })
    }

    /// Number of joints.
    #[getter]
    fn n_joints(&self) -> usize {
        self.n_joints
    }

    /// Length of the state vector (13 + 2 n_joints).
    #[getter]
    fn state_len(&self) -> usize {
        self.state_len
    }

    /// Number of panels (0 without a lattice).
    #[getter]
    fn n_panels(&self) -> PyResult<usize> {
        self.run(|k| Ok(k.n_panels()))
    }

    /// The state derivative (state_len,) at state `x` with joint
    /// accelerations `qddot` (n_joints,), air density (kg/m^3), thrust (N)
    /// and further loads (body axes, moment about O). With `driven` (a bool
    /// array, one per joint), those joints are load-driven
    /// (docs/physics.md section 8): their qddot entries are solved from
    /// their drives' generalized forces `drive_force` (N m or N) and rotor
    /// inertias `drive_inertia` (kg m^2 or kg; both float64, one per joint).
    #[pyo3(signature = (
        x, qddot, density, thrust = 0.0, extra_force = None, extra_moment = None, driven = None,
        drive_force = None, drive_inertia = None
    ))]
    #[allow(clippy::too_many_arguments)] // the state, the joints and the surroundings
    fn derivative<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
        qddot: &Bound<'py, PyAny>,
        density: f64,
        thrust: f64,
        extra_force: Option<[f64; 3]>,
        extra_moment: Option<[f64; 3]>,
        driven: Option<&Bound<'py, PyAny>>,
        drive_force: Option<&Bound<'py, PyAny>>,
        drive_inertia: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let e = surroundings(density, thrust, extra_force, extra_moment);
        let drives = self.drive_args(driven, drive_force, drive_inertia)?;
        let (dx, _) = self.eval(x, qddot, &e, None, false, false, drives.as_ref())?;
        Ok(PyArray1::from_vec(py, dx))
    }

    /// `(dx, record)`: the state derivative and the evaluation record
    /// (float64, laid out by `record_fields(joint_loads)`: accelerations,
    /// F1..F4, M1..M4, the lattice, drag and thrust loads, g_b, and with
    /// `joint_loads` the generalized actuator forces by term).
    #[pyo3(signature = (
        x, qddot, density, thrust = 0.0, extra_force = None, extra_moment = None, joint_loads = false,
        driven = None, drive_force = None, drive_inertia = None
    ))]
    #[allow(clippy::too_many_arguments)] // the derivative's arguments and one flag
    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
        qddot: &Bound<'py, PyAny>,
        density: f64,
        thrust: f64,
        extra_force: Option<[f64; 3]>,
        extra_moment: Option<[f64; 3]>,
        joint_loads: bool,
        driven: Option<&Bound<'py, PyAny>>,
        drive_force: Option<&Bound<'py, PyAny>>,
        drive_inertia: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Pair<'py>> {
        let e = surroundings(density, thrust, extra_force, extra_moment);
        let drives = self.drive_args(driven, drive_force, drive_inertia)?;
        if drives.is_some() && !joint_loads {
            return Err(InputError::new_err(
                "joint_loads = False with driven joints: a load-driven evaluation computes the joint loads",
            ));
        }
        let (dx, rec) = self.eval(x, qddot, &e, None, joint_loads, true, drives.as_ref())?;
        Ok((PyArray1::from_vec(py, dx), PyArray1::from_vec(py, rec)))
    }

    /// `(dx, record)` as [`Self::evaluate`] with the joint loads, at the
    /// body accelerations `accelerations` = (Vdot_f, omegadot) (6,) given
    /// instead of solved (the loads of a prescribed motion).
    #[pyo3(signature = (x, qddot, accelerations, density, thrust = 0.0, extra_force = None, extra_moment = None))]
    #[allow(clippy::too_many_arguments)] // the derivative's arguments and the accelerations
    fn loads_at<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
        qddot: &Bound<'py, PyAny>,
        accelerations: [f64; 6],
        density: f64,
        thrust: f64,
        extra_force: Option<[f64; 3]>,
        extra_moment: Option<[f64; 3]>,
    ) -> PyResult<Pair<'py>> {
        let e = surroundings(density, thrust, extra_force, extra_moment);
        let (dx, rec) = self.eval(x, qddot, &e, Some(accelerations), true, true, None)?;
        Ok((PyArray1::from_vec(py, dx), PyArray1::from_vec(py, rec)))
    }

    /// Advance the aerodynamics' own state over an accepted step ending at
    /// time `t` in state `x` (joint accelerations `qddot`, air density).
    fn advance(&self, t: f64, x: &Bound<'_, PyAny>, qddot: &Bound<'_, PyAny>, density: f64) -> PyResult<()> {
        let xv = view_f64(x, "x", &[Some(self.state_len)])?;
        let qv = view_f64(qddot, "qddot", &[Some(self.n_joints)])?;
        let (xs, qs) = (slice(&xv, "x")?, slice(&qv, "qddot")?);
        self.run(|k| {
            k.advance(t, xs, qs, density)
                .map_err(|e| PyCoreError::from(e).into())
        })
    }

    /// Forget the aerodynamics' own state: the next evaluation of an unsteady
    /// lattice lays the wake of a steady flight at its state (as at the
    /// first evaluation).
    fn restart(&self) -> PyResult<()> {
        self.run(|k| {
            k.restart();
            Ok(())
        })
    }

    /// The shed wake of an unsteady lattice, or None: `(nodes, gamma)`, the
    /// nodes (rows + 1, n_strips, 2, 3) in earth (NED) axes, m (row 0 the
    /// shedding line of the last step), the ring circulations (rows,
    /// n_strips), m^2/s.
    fn wake<'py>(&self, py: Python<'py>) -> PyResult<Option<(Bound<'py, PyAny>, Bound<'py, PyAny>)>> {
        let Some((nodes, gamma, ns)) = self.run(|k| Ok(k.wake()))? else {
            return Ok(None);
        };
        let rows = gamma.len() / ns.max(1);
        let nodes = PyArray1::from_vec(py, nodes)
            .reshape([rows + 1, ns, 2, 3])?
            .into_any();
        let gamma = PyArray1::from_vec(py, gamma).reshape([rows, ns])?.into_any();
        Ok(Some((nodes, gamma)))
    }

    /// The aerodynamic model: "none", "quasi-steady", "quasi-unsteady" or
    /// "unsteady".
    #[getter]
    fn aero(&self) -> PyResult<&'static str> {
        self.run(|k| Ok(k.aero_name()))
    }

    /// Panel forces of the last evaluation (n, 3), N, at the force points of
    /// the shape evaluated.
    fn panel_forces<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let f = self.run(|k| Ok(k.panel_forces().to_vec()))?;
        let n = f.len() / 3;
        Ok(PyArray1::from_vec(py, f).reshape([n, 3])?.into_any())
    }

    /// Circulations of the last evaluation (n,), m^2/s.
    fn circulation<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let g = self.run(|k| Ok(k.circulation().to_vec()))?;
        Ok(PyArray1::from_vec(py, g))
    }

    /// What the lattice has done so far: `factorizations`, `refits`,
    /// `refactored`, `direct_solves`, `bases`, `superposed`, `mirrored`,
    /// `interpolants`, `segments`, `segments_rejected`, `interpolated`,
    /// `unsteady_solves`.
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = self.run(|k| Ok(k.stats()))?;
        let d = PyDict::new(py);
        d.set_item("factorizations", s.factorizations)?;
        d.set_item("refits", s.refits)?;
        d.set_item("refactored", s.refactored)?;
        d.set_item("direct_solves", s.direct_solves)?;
        d.set_item("bases", s.bases)?;
        d.set_item("superposed", s.superposed)?;
        d.set_item("mirrored", s.mirrored)?;
        d.set_item("interpolants", s.interpolants)?;
        d.set_item("segments", s.segments)?;
        d.set_item("segments_rejected", s.segments_rejected)?;
        d.set_item("interpolated", s.interpolated)?;
        d.set_item("unsteady_solves", s.unsteady_solves)?;
        Ok(d)
    }

    /// `[(name, size), ...]` of an evaluation record, in order; with
    /// `joint_loads`, the generalized-force terms follow (`joint_moment`
    /// and `joint_moment_<term>`, n_joints each).
    #[staticmethod]
    #[pyo3(signature = (n_joints, joint_loads = false))]
    fn record_fields(n_joints: usize, joint_loads: bool) -> Vec<(String, usize)> {
        record::fields(joint_loads)
            .map(|f| (f.name.to_string(), record::size(f, n_joints)))
            .collect()
    }

    /// The record's declaration: `[(name, unit, size, description), ...]`
    /// in order, size "axes" (x, y, z) or "joints" (one per joint), with
    /// the joint-load entries last.
    #[staticmethod]
    fn record_schema() -> Vec<(&'static str, &'static str, &'static str, &'static str)> {
        record::FIELDS
            .iter()
            .map(|f| {
                let size = match f.size {
                    Size::Axes => "axes",
                    Size::Joints => "joints",
                };
                (f.name, f.unit, size, f.description)
            })
            .collect()
    }
}

/// The second-order actuators of docs/physics.md section 4 (one per joint): the
/// joint accelerations for a command, with the angle and rate limits.
#[derive(Debug)]
#[pyclass(frozen, module = "morphwing._core")]
pub struct Actuators {
    inner: CoreActuators,
}

#[pymethods]
impl Actuators {
    /// `omega` rad/s, `zeta`, `q_min`, `q_max` (rad or m; +-inf for none),
    /// `rate_max` (rad/s or m/s; inf for none): (n_joints,) float64 each.
    #[new]
    fn new(
        omega: &Bound<'_, PyAny>,
        zeta: &Bound<'_, PyAny>,
        q_min: &Bound<'_, PyAny>,
        q_max: &Bound<'_, PyAny>,
        rate_max: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let w = view_f64(omega, "omega", &[None])?;
        let nj = Some(w.shape()[0]);
        let z = view_f64(zeta, "zeta", &[nj])?;
        let lo = view_f64(q_min, "q_min", &[nj])?;
        let hi = view_f64(q_max, "q_max", &[nj])?;
        let r = view_f64(rate_max, "rate_max", &[nj])?;
        let inner = CoreActuators::new(
            slice(&w, "omega")?,
            slice(&z, "zeta")?,
            slice(&lo, "q_min")?,
            slice(&hi, "q_max")?,
            slice(&r, "rate_max")?,
        )
        .map_err(PyCoreError::from)?;
        Ok(Self { inner })
    }

    /// Joint accelerations (n_joints,) at (q, qdot) for the command `qc`
    /// (clipped to the angle limits).
    fn accelerations<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qdot: &Bound<'py, PyAny>,
        qc: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let nj = Some(self.inner.len());
        let (q, qd, qc) = (
            view_f64(q, "q", &[nj])?,
            view_f64(qdot, "qdot", &[nj])?,
            view_f64(qc, "q_command", &[nj])?,
        );
        let mut out = vec![0.0; self.inner.len()];
        self.inner
            .accelerations(
                slice(&q, "q")?,
                slice(&qd, "qdot")?,
                slice(&qc, "q_command")?,
                &mut out,
            )
            .map_err(PyCoreError::from)?;
        Ok(PyArray1::from_vec(py, out))
    }

    /// `(q, qdot)` kept inside the limits (new arrays): the rate clipped, an
    /// outward rate at an angle limit zeroed, the angle clipped.
    fn limit<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qdot: &Bound<'py, PyAny>,
    ) -> PyResult<Pair<'py>> {
        let nj = Some(self.inner.len());
        let (qv, qdv) = (view_f64(q, "q", &[nj])?, view_f64(qdot, "qdot", &[nj])?);
        let mut q = slice(&qv, "q")?.to_vec();
        let mut qd = slice(&qdv, "qdot")?.to_vec();
        self.inner.limit(&mut q, &mut qd);
        Ok((PyArray1::from_vec(py, q), PyArray1::from_vec(py, qd)))
    }

    /// The joints' state rates `[qdot, qddot]` (2 n_joints,) at the joint
    /// state `y = [q, qdot]` for the command `qc` (as [`Self::accelerations`]).
    fn rates<'py>(
        &self,
        py: Python<'py>,
        y: &Bound<'py, PyAny>,
        qc: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let nj = self.inner.len();
        let (yv, qcv) = (
            view_f64(y, "y", &[Some(2 * nj)])?,
            view_f64(qc, "q_command", &[Some(nj)])?,
        );
        let y = slice(&yv, "y")?;
        let mut out = vec![0.0; 2 * nj];
        out[..nj].copy_from_slice(&y[nj..]);
        self.inner
            .accelerations(&y[..nj], &y[nj..], slice(&qcv, "q_command")?, &mut out[nj..])
            .map_err(PyCoreError::from)?;
        Ok(PyArray1::from_vec(py, out))
    }

    /// Whether a joint below its rate limit (by more than the fraction
    /// `riding` of it) at the joint state `y = [q, qdot]` could reach it
    /// within a step of `dt` whose commands take the values `commands` (a
    /// bound on the actuator law; false means none can).
    fn may_engage(
        &self,
        y: &Bound<'_, PyAny>,
        commands: Vec<Vec<f64>>,
        dt: f64,
        riding: f64,
    ) -> PyResult<bool> {
        let nj = self.inner.len();
        let yv = view_f64(y, "y", &[Some(2 * nj)])?;
        let y = slice(&yv, "y")?;
        let cs: Vec<&[f64]> = commands.iter().map(|c| c.as_slice()).collect();
        Ok(self
            .inner
            .may_engage(&y[..nj], &y[nj..], &cs, dt, riding)
            .map_err(PyCoreError::from)?)
    }

    /// The joint state `y = [q, qdot]` kept inside the limits (a new array,
    /// as [`Self::limit`]).
    fn limit_joints<'py>(
        &self,
        py: Python<'py>,
        y: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let nj = self.inner.len();
        let yv = view_f64(y, "y", &[Some(2 * nj)])?;
        let mut y = slice(&yv, "y")?.to_vec();
        let (q, qd) = y.split_at_mut(nj);
        self.inner.limit(q, qd);
        Ok(PyArray1::from_vec(py, y))
    }
}
