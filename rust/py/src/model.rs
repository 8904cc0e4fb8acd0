//! Bindings of the multibody model (bodies, joints, mass elements).

use std::sync::Arc;

use morphwing_core::model::{
    point_masses_from_inertia as core_point_masses, BodyMotion, Configuration, Joint, JointKind, MassSums,
    Model, PointForces,
};
use morphwing_core::CoreError;
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::{indices, slice, view_f64, view_i64};
use crate::errors::{InputError, PyCoreError};

fn vec3s(v: &[f64]) -> Vec<[f64; 3]> {
    v.chunks(3).map(|c| [c[0], c[1], c[2]]).collect()
}

fn mat<'py>(py: Python<'py>, flat: Vec<f64>, shape: &[usize]) -> PyResult<Bound<'py, PyAny>> {
    Ok(PyArray1::from_vec(py, flat).reshape(shape.to_vec())?.into_any())
}

/// A frozen tree of rigid bodies carrying point masses (docs/physics.md section 2).
///
/// Bodies are in topological order (body 0 is the root; every parent before
/// its children); joint j attaches body j + 1. Every coordinate is in the
/// body frame F at q = 0.
#[derive(Debug)]
#[pyclass(frozen, module = "morphwing._core")]
pub struct MultibodyModel {
    pub(crate) inner: Arc<Model>,
}

#[pymethods]
impl MultibodyModel {
    /// `parents`: (nb,) int64 (entry 0 ignored). `joint_types`: (nb - 1)
    /// strings, "revolute" or "prismatic". `axes`, `origins`: (nb - 1, 3)
    /// float64, in F at q = 0. `element_body`: (ne,) int64; `element_mass`:
    /// (ne,) kg; `element_position`: (ne, 3) m, in F at q = 0.
    #[new]
    #[allow(clippy::too_many_arguments)] // one argument per array of the model
    fn new(
        py: Python<'_>,
        parents: &Bound<'_, PyAny>,
        joint_types: Vec<String>,
        axes: &Bound<'_, PyAny>,
        origins: &Bound<'_, PyAny>,
        element_body: &Bound<'_, PyAny>,
        element_mass: &Bound<'_, PyAny>,
        element_position: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let p = view_i64(parents, "parents", None)?;
        let nb = p.shape()[0];
        let nj = nb.saturating_sub(1);
        if joint_types.len() != nj {
            return Err(InputError::new_err(format!(
                "joint_types: expected {nj} (one per non-root body), got {}",
                joint_types.len()
            )));
        }
        let ax = view_f64(axes, "axes", &[Some(nj), Some(3)])?;
        let or = view_f64(origins, "origins", &[Some(nj), Some(3)])?;
        let eb = view_i64(element_body, "element_body", None)?;
        let ne = eb.shape()[0];
        let em = view_f64(element_mass, "element_mass", &[Some(ne)])?;
        let ep = view_f64(element_position, "element_position", &[Some(ne), Some(3)])?;
        let parents = indices(slice(&p, "parents")?, "parents")?;
        let bodies = indices(slice(&eb, "element_body")?, "element_body")?;
        let (ax, or) = (vec3s(slice(&ax, "axes")?), vec3s(slice(&or, "origins")?));
        let joints = (0..nj)
            .map(|j| {
                let kind = match joint_types[j].as_str() {
                    "revolute" => JointKind::Revolute,
                    "prismatic" => JointKind::Prismatic,
                    other => {
                        return Err(InputError::new_err(format!(
                        "joint_types[{j}] = {other:?} is invalid: a joint is \"revolute\" or \"prismatic\""
                    )))
                    }
                };
                Ok(Joint {
                    kind,
                    axis: ax[j],
                    origin: or[j],
                })
            })
            .collect::<PyResult<Vec<Joint>>>()?;
        let masses = slice(&em, "element_mass")?;
        let pos = vec3s(slice(&ep, "element_position")?);
        let model = py
            .detach(|| Model::new(&parents, &joints, &bodies, masses, &pos))
            .map_err(PyCoreError::from)?;
        Ok(Self {
            inner: Arc::new(model),
        })
    }

    /// Number of joints.
    #[getter]
    fn n_joints(&self) -> usize {
        self.inner.n_joints()
    }

    /// Number of bodies.
    #[getter]
    fn n_bodies(&self) -> usize {
        self.inner.n_bodies()
    }

    /// Number of mass elements.
    #[getter]
    fn n_elements(&self) -> usize {
        self.inner.n_elements()
    }

    /// Total mass, kg.
    #[getter]
    fn mass(&self) -> f64 {
        self.inner.mass()
    }

    /// The mass sums at one configuration, as a dict of arrays (docs/physics.md
    /// section 2): `mass` kg, `first_moment` (3,) kg m (= m dr_cm),
    /// `first_moment_rate` (3,), `first_moment_accel` (3,), `inertia` (3, 3)
    /// kg m^2 about O, `inertia_rate` (3, 3), `relative_angular_momentum`
    /// (3,) (sum m r x v'), `relative_angular_momentum_rate` (3,)
    /// (sum m r x v'dot), `cm_jacobian` (3, n_joints) m/rad.
    /// `hessian=False` drops the second-order geometric terms of v'dot (the
    /// paper's Eq. 34).
    #[pyo3(signature = (q, qdot, qddot, hessian = true))]
    fn mass_sums<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qdot: &Bound<'py, PyAny>,
        qddot: &Bound<'py, PyAny>,
        hessian: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let nj = Some(self.inner.n_joints());
        let (q, qd, qdd) = (
            view_f64(q, "q", &[nj])?,
            view_f64(qdot, "qdot", &[nj])?,
            view_f64(qddot, "qddot", &[nj])?,
        );
        let c = Configuration {
            q: slice(&q, "q")?,
            qdot: slice(&qd, "qdot")?,
            qddot: slice(&qdd, "qddot")?,
        };
        let s = py
            .detach(|| self.inner.mass_sums_with(&c, hessian))
            .map_err(PyCoreError::from)?;
        sums_dict(py, std::slice::from_ref(&s), self.inner.n_joints(), &[])
    }

    /// Element kinematics at one configuration: `(position (ne, 3),
    /// jacobian (ne, n_joints, 3), hessian (ne, n_joints, n_joints, 3),
    /// velocity (ne, 3), acceleration (ne, 3))`, in F.
    #[allow(clippy::type_complexity)]
    fn element_kinematics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qdot: &Bound<'py, PyAny>,
        qddot: &Bound<'py, PyAny>,
    ) -> PyResult<(
        Bound<'py, PyAny>,
        Bound<'py, PyAny>,
        Bound<'py, PyAny>,
        Bound<'py, PyAny>,
        Bound<'py, PyAny>,
    )> {
        let nj = self.inner.n_joints();
        let (q, qd, qdd) = (
            view_f64(q, "q", &[Some(nj)])?,
            view_f64(qdot, "qdot", &[Some(nj)])?,
            view_f64(qddot, "qddot", &[Some(nj)])?,
        );
        let c = Configuration {
            q: slice(&q, "q")?,
            qdot: slice(&qd, "qdot")?,
            qddot: slice(&qdd, "qddot")?,
        };
        let k = py
            .detach(|| self.inner.element_kinematics(&c))
            .map_err(PyCoreError::from)?;
        let ne = self.inner.n_elements();
        let flat = |v: &[[f64; 3]]| -> Vec<f64> { v.iter().flatten().copied().collect() };
        let jac: Vec<f64> = k
            .jacobian
            .iter()
            .flat_map(|e| e.iter().flatten().copied())
            .collect();
        let hes: Vec<f64> = k
            .hessian
            .iter()
            .flat_map(|e| e.iter().flat_map(|r| r.iter().flatten().copied()))
            .collect();
        Ok((
            mat(py, flat(&k.position), &[ne, 3])?,
            mat(py, jac, &[ne, nj, 3])?,
            mat(py, hes, &[ne, nj, nj, 3])?,
            mat(py, flat(&k.velocity), &[ne, 3])?,
            mat(py, flat(&k.acceleration), &[ne, 3])?,
        ))
    }

    /// Pose of every body at `q`: `(rotation (nb, 3, 3), translation (nb, 3))`
    /// such that a point `x0` of body b (F at q = 0) is at
    /// `rotation[b] @ x0 + translation[b]`, bodies in topological order.
    fn body_poses<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let nj = self.inner.n_joints();
        let q = view_f64(q, "q", &[Some(nj)])?;
        let q = slice(&q, "q")?;
        let poses = self.inner.poses(q).map_err(PyCoreError::from)?;
        let nb = self.inner.n_bodies();
        let rot: Vec<f64> = poses
            .rot
            .iter()
            .flat_map(|m| m.iter().flatten().copied())
            .collect();
        let tr: Vec<f64> = poses.trans.iter().flatten().copied().collect();
        Ok((mat(py, rot, &[nb, 3, 3])?, mat(py, tr, &[nb, 3])?))
    }

    /// Kinematics of points fixed to bodies (panel points): `body` (np,)
    /// int64 body index (topological order), `points` (np, 3) m in F at
    /// q = 0; returns `(position (np, 3) m, velocity (np, 3) m/s,
    /// jacobian (np, n_joints, 3) m/rad)` at `q`, `qdot`, in F.
    #[allow(clippy::type_complexity)]
    fn point_kinematics<'py>(
        &self,
        py: Python<'py>,
        body: &Bound<'py, PyAny>,
        points: &Bound<'py, PyAny>,
        q: &Bound<'py, PyAny>,
        qdot: &Bound<'py, PyAny>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let nj = self.inner.n_joints();
        let b = view_i64(body, "body", None)?;
        let np_ = b.shape()[0];
        let p = view_f64(points, "points", &[Some(np_), Some(3)])?;
        let q = view_f64(q, "q", &[Some(nj)])?;
        let qd = view_f64(qdot, "qdot", &[Some(nj)])?;
        let bodies: Vec<usize> = slice(&b, "body")?
            .iter()
            .map(|&x| usize::try_from(x).unwrap_or(usize::MAX))
            .collect();
        let pts = vec3s(slice(&p, "points")?);
        let (q, qd) = (slice(&q, "q")?, slice(&qd, "qdot")?);
        let k = py
            .detach(|| self.inner.point_kinematics_many(&bodies, &pts, q, qd))
            .map_err(PyCoreError::from)?;
        let (pos, vel, jac) = (k.position, k.velocity, k.jacobian);
        let flat = |v: &[[f64; 3]]| -> Vec<f64> { v.iter().flatten().copied().collect() };
        let jf: Vec<f64> = jac.iter().flat_map(|e| e.iter().flatten().copied()).collect();
        Ok((
            mat(py, flat(&pos), &[np_, 3])?,
            mat(py, flat(&vel), &[np_, 3])?,
            mat(py, jf, &[np_, nj, 3])?,
        ))
    }

    /// Generalized actuator forces at one instant (docs/physics.md section 6), a dict
    /// of (n_joints,) arrays, N m (N for prismatic joints): `total` and the
    /// terms that sum to it (`cm`, `rotation`, `coriolis`, `morph_accel`,
    /// `morph_hessian`, `aero`, `gravity`), and the paper's Eqs. 27-30
    /// (`paper_panel`, `paper_panel_rate`, `paper_mixed`,
    /// `paper_mixed_literal`). Body motion: `velocity_body`, `omega_body`,
    /// `velocity_dot_body`, `omega_dot_body`, `gravity_body` (3,) body axes.
    /// External point forces: `point_body` (np,) int64, `points` (np, 3) m in
    /// F at q = 0, `forces` (np, 3) N in F. `hessian=False` drops the
    /// second-order geometric terms (the paper's Eq. 34).
    #[pyo3(signature = (q, qdot, qddot, velocity_body, omega_body, velocity_dot_body, omega_dot_body, gravity_body, point_body, points, forces, hessian = true))]
    #[allow(clippy::too_many_arguments)]
    fn generalized_forces<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qdot: &Bound<'py, PyAny>,
        qddot: &Bound<'py, PyAny>,
        velocity_body: [f64; 3],
        omega_body: [f64; 3],
        velocity_dot_body: [f64; 3],
        omega_dot_body: [f64; 3],
        gravity_body: [f64; 3],
        point_body: &Bound<'py, PyAny>,
        points: &Bound<'py, PyAny>,
        forces: &Bound<'py, PyAny>,
        hessian: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let nj = self.inner.n_joints();
        let (q, qd, qdd) = (
            view_f64(q, "q", &[Some(nj)])?,
            view_f64(qdot, "qdot", &[Some(nj)])?,
            view_f64(qddot, "qddot", &[Some(nj)])?,
        );
        let b = view_i64(point_body, "point_body", None)?;
        let np_ = b.shape()[0];
        let p = view_f64(points, "points", &[Some(np_), Some(3)])?;
        let f = view_f64(forces, "forces", &[Some(np_), Some(3)])?;
        let bodies: Vec<usize> = slice(&b, "point_body")?
            .iter()
            .map(|&x| usize::try_from(x).unwrap_or(usize::MAX))
            .collect();
        let pts = vec3s(slice(&p, "points")?);
        let frc = vec3s(slice(&f, "forces")?);
        let c = Configuration {
            q: slice(&q, "q")?,
            qdot: slice(&qd, "qdot")?,
            qddot: slice(&qdd, "qddot")?,
        };
        let motion = BodyMotion {
            velocity: velocity_body,
            omega: omega_body,
            velocity_dot: velocity_dot_body,
            omega_dot: omega_dot_body,
            gravity: gravity_body,
        };
        let model = &self.inner;
        let g = py
            .detach(|| {
                let mut ws = model.workspace();
                let pf = PointForces {
                    body: &bodies,
                    point0: &pts,
                    force: &frc,
                };
                model.generalized_forces(&c, &motion, &pf, hessian, &mut ws)
            })
            .map_err(PyCoreError::from)?;
        let d = PyDict::new(py);
        for (name, v) in [
            ("total", g.total),
            ("cm", g.cm),
            ("rotation", g.rotation),
            ("coriolis", g.coriolis),
            ("morph_accel", g.morph_accel),
            ("morph_hessian", g.morph_hessian),
            ("aero", g.aero),
            ("gravity", g.gravity),
            ("paper_panel", g.paper_panel),
            ("paper_panel_rate", g.paper_panel_rate),
            ("paper_mixed", g.paper_mixed),
            ("paper_mixed_literal", g.paper_mixed_literal),
        ] {
            d.set_item(name, PyArray1::from_vec(py, v))?;
        }
        Ok(d)
    }

    /// Mass sums at many configurations: `q`, `qdot`, `qddot` are
    /// (n_cases, n_joints); returns the dict of `mass_sums` with a leading
    /// (n_cases,) axis on every array.
    fn mass_sums_batch<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qdot: &Bound<'py, PyAny>,
        qddot: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let nj = self.inner.n_joints();
        let qv = view_f64(q, "q", &[None, Some(nj)])?;
        let nc = qv.shape()[0];
        let qdv = view_f64(qdot, "qdot", &[Some(nc), Some(nj)])?;
        let qddv = view_f64(qddot, "qddot", &[Some(nc), Some(nj)])?;
        let (qs, qds, qdds) = (slice(&qv, "q")?, slice(&qdv, "qdot")?, slice(&qddv, "qddot")?);
        let model = &self.inner;
        let sums: Result<Vec<_>, CoreError> = py.detach(|| {
            let mut ws = model.workspace();
            (0..nc)
                .map(|c| {
                    let r = c * nj..(c + 1) * nj;
                    let conf = Configuration {
                        q: &qs[r.clone()],
                        qdot: &qds[r.clone()],
                        qddot: &qdds[r],
                    };
                    model.evaluate(&conf, &mut ws).cloned()
                })
                .collect()
        });
        let sums = sums.map_err(PyCoreError::from)?;
        sums_dict(py, &sums, nj, &[nc])
    }

    fn __repr__(&self) -> String {
        format!(
            "MultibodyModel(n_bodies={}, n_joints={}, n_elements={}, mass={})",
            self.inner.n_bodies(),
            self.inner.n_joints(),
            self.inner.n_elements(),
            self.inner.mass()
        )
    }
}

/// The mass sums as a dict of arrays, each with the leading shape `lead`
/// (empty for one configuration, `[n_cases]` for a batch).
fn sums_dict<'py>(
    py: Python<'py>,
    sums: &[MassSums],
    nj: usize,
    lead: &[usize],
) -> PyResult<Bound<'py, PyDict>> {
    let shape = |tail: &[usize]| -> Vec<usize> { lead.iter().chain(tail).copied().collect() };
    let v3 = |f: &dyn Fn(&MassSums) -> [f64; 3]| -> Vec<f64> { sums.iter().flat_map(f).collect() };
    let m33 = |f: &dyn Fn(&MassSums) -> [[f64; 3]; 3]| -> Vec<f64> {
        sums.iter().flat_map(|s| f(s).into_iter().flatten()).collect()
    };
    let d = PyDict::new(py);
    if lead.is_empty() {
        d.set_item("mass", sums[0].mass)?;
    } else {
        d.set_item(
            "mass",
            PyArray1::from_vec(py, sums.iter().map(|s| s.mass).collect()),
        )?;
    }
    d.set_item("first_moment", mat(py, v3(&|s| s.first_moment), &shape(&[3]))?)?;
    d.set_item(
        "first_moment_rate",
        mat(py, v3(&|s| s.first_moment_rate), &shape(&[3]))?,
    )?;
    d.set_item(
        "first_moment_accel",
        mat(py, v3(&|s| s.first_moment_accel), &shape(&[3]))?,
    )?;
    d.set_item("inertia", mat(py, m33(&|s| s.inertia), &shape(&[3, 3]))?)?;
    d.set_item(
        "inertia_rate",
        mat(py, m33(&|s| s.inertia_rate), &shape(&[3, 3]))?,
    )?;
    d.set_item(
        "relative_angular_momentum",
        mat(py, v3(&|s| s.relative_angular_momentum), &shape(&[3]))?,
    )?;
    d.set_item(
        "relative_angular_momentum_rate",
        mat(py, v3(&|s| s.relative_angular_momentum_rate), &shape(&[3]))?,
    )?;
    let cj: Vec<f64> = sums
        .iter()
        .flat_map(|s| (0..3).flat_map(move |i| s.cm_jacobian.iter().map(move |j| j[i])))
        .collect();
    d.set_item("cm_jacobian", mat(py, cj, &shape(&[3, nj]))?)?;
    Ok(d)
}

/// Six point masses (6, 4) rows `[m, x, y, z]` that reproduce `mass` (kg),
/// `cm` (3,) m and `inertia` (3, 3) kg m^2 about the CM (off-diagonals minus
/// the products of inertia) exactly (docs/physics.md section 2).
#[pyfunction]
pub fn point_masses_from_inertia<'py>(
    py: Python<'py>,
    mass: f64,
    cm: [f64; 3],
    inertia: [[f64; 3]; 3],
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let pts = core_point_masses(mass, cm, inertia).map_err(PyCoreError::from)?;
    let flat: Vec<f64> = pts.iter().flat_map(|(m, r)| [*m, r[0], r[1], r[2]]).collect();
    PyArray1::from_vec(py, flat).reshape([6, 4])
}
