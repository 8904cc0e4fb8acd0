//! Bindings of the vortex-lattice core.

use std::sync::Arc;

use morphwing_core::vlm::solver::MIRROR_TOLERANCE;
use morphwing_core::vlm::{self, Lattice, Mirror, SteadySolver};
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::arrays::{component_ids, flags, slice, view_f64, view_i64};
use crate::errors::{InputError, PyCoreError};

/// `(gamma (n,), force (n, 3), velocity (n, 3))` arrays of a solution.
#[allow(clippy::type_complexity)]
fn solution_arrays(
    py: Python<'_>,
    sol: vlm::Solution,
) -> PyResult<(
    Bound<'_, PyArray1<f64>>,
    Bound<'_, PyArray2<f64>>,
    Bound<'_, PyArray2<f64>>,
)> {
    Ok((
        PyArray1::from_vec(py, sol.gamma),
        rows3(py, sol.force)?,
        rows3(py, sol.velocity)?,
    ))
}

fn rows3<'py>(py: Python<'py>, v: Vec<f64>) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let n = v.len() / 3;
    PyArray1::from_vec(py, v).reshape([n, 3])
}

/// Validated `(corners, strip ids)` of a lattice from the Python arrays.
fn lattice_input(corners: &Bound<'_, PyAny>, strips: &Bound<'_, PyAny>) -> PyResult<(Vec<f64>, Vec<usize>)> {
    let c = view_f64(corners, "corners", &[None, Some(4), Some(3)])?;
    let n = c.shape()[0];
    let s = view_i64(strips, "strips", Some(n))?;
    let strip_ids = slice(&s, "strips")?;
    if let Some(k) = strip_ids.iter().position(|&v| v < 0) {
        return Err(InputError::new_err(format!(
            "strips[{k}] = {} is invalid: strip ids must be >= 0",
            strip_ids[k]
        )));
    }
    let strip_ids: Vec<usize> = strip_ids.iter().map(|&v| v as usize).collect();
    Ok((slice(&c, "corners")?.to_vec(), strip_ids))
}

/// Velocity (m, 3), m/s, induced at `points` (m, 3) by the horseshoes of the
/// panels `corners` (n, 4, 3) with circulations `gamma` (n,), without
/// assembling or factoring any system (for the geometry of a moving lattice
/// at a nearby instant).
#[pyfunction]
#[pyo3(signature = (corners, strips, points, gamma, trailing = [-1.0, 0.0, 0.0]))]
pub fn induced_velocity<'py>(
    py: Python<'py>,
    corners: &Bound<'py, PyAny>,
    strips: &Bound<'py, PyAny>,
    points: &Bound<'py, PyAny>,
    gamma: &Bound<'py, PyAny>,
    trailing: [f64; 3],
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let (corners, strip_ids) = lattice_input(corners, strips)?;
    let lat = py
        .detach(|| Lattice::new(&corners, &strip_ids, trailing))
        .map_err(PyCoreError::from)?;
    induced_velocity_impl(py, &lat, points, gamma, None)
}

/// A vortex lattice with its influence matrix assembled and LU-factored.
///
/// One horseshoe vortex per quadrilateral panel (docs/physics.md section 5). Build it
/// once per geometry; each `solve` with a new onset reuses the factorization.
#[derive(Debug)]
#[pyclass(frozen, module = "morphwing._core")]
pub struct VortexLattice {
    inner: Arc<SteadySolver>,
}

#[pymethods]
impl VortexLattice {
    /// `corners`: (n, 4, 3) float64, corners `[le_a, le_b, te_a, te_b]` of
    /// each panel, m, body axes. `strips`: (n,) int64 strip of each panel
    /// (panels of a strip from leading to trailing edge). `trailing`: unit
    /// direction of the trailing legs, body axes. `incidence`: (n,) float64
    /// turn of each panel's normal towards its trailing edge, rad (the
    /// boundary condition's incidence; the panels stay in place).
    /// `placement`: (n, 3) float64 fractions `[f_b, f_c, f_s]` placing each
    /// horseshoe in its panel (bound leg at `f_b` of the chord, collocation
    /// point at `f_c` of the chord and `f_s` of the span); None: the
    /// quarter-chord rule. `components`: (n,) int64 component of each
    /// panel (None: one component): points of one component see the
    /// horseshoes of another through a finite core of twice their bound
    /// legs' y-z width. `no_wake`: (n,) bool, the panels whose strips shed
    /// no wake (their circulations summing to zero; None: none). `mach`:
    /// the Prandtl-Glauert lattice of a subsonic stream (0: incompressible).
    /// `chord_legs`: (n,) bool, the panels whose trailing legs follow their
    /// strip's side edges to the trailing edge before leaving along
    /// `trailing` (None: none). `mirror`: solve a lattice that is its own mirror image in y as its
    /// two half systems (the same solutions to round-off, a quarter of the
    /// factorization; `normalwash_matrix` is then not available).
    #[new]
    #[pyo3(signature = (
        corners, strips, trailing = [-1.0, 0.0, 0.0], incidence = None, mirror = true, placement = None,
        components = None, no_wake = None, mach = 0.0, chord_legs = None
    ))]
    #[allow(clippy::too_many_arguments)] // one keyword per option of the lattice
    fn new(
        py: Python<'_>,
        corners: &Bound<'_, PyAny>,
        strips: &Bound<'_, PyAny>,
        trailing: [f64; 3],
        incidence: Option<&Bound<'_, PyAny>>,
        mirror: bool,
        placement: Option<&Bound<'_, PyAny>>,
        components: Option<&Bound<'_, PyAny>>,
        no_wake: Option<&Bound<'_, PyAny>>,
        mach: f64,
        chord_legs: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let (corners, strip_ids) = lattice_input(corners, strips)?;
        let incidence = match incidence {
            None => None,
            Some(v) => {
                Some(slice(&view_f64(v, "incidence", &[Some(strip_ids.len())])?, "incidence")?.to_vec())
            }
        };
        let placement = match placement {
            None => None,
            Some(v) => Some(
                slice(
                    &view_f64(v, "placement", &[Some(strip_ids.len()), Some(3)])?,
                    "placement",
                )?
                .to_vec(),
            ),
        };
        let components = match components {
            None => None,
            Some(v) => Some(component_ids(v, strip_ids.len())?),
        };
        let no_wake = match no_wake {
            None => None,
            Some(v) => Some(flags(v, "no_wake", strip_ids.len())?),
        };
        let chord_legs = match chord_legs {
            None => None,
            Some(v) => Some(flags(v, "chord_legs", strip_ids.len())?),
        };
        let solver = py
            .detach(|| {
                let lat = Lattice::new_placed(&corners, &strip_ids, trailing, placement.as_deref())?;
                let lat = match &incidence {
                    Some(t) => lat.with_incidence(t)?,
                    None => lat,
                };
                let lat = match &components {
                    Some(c) => lat.with_components(c, morphwing_core::vlm::lattice::COMPONENT_CORE_WIDTH)?,
                    None => lat,
                };
                let lat = match &no_wake {
                    Some(f) => lat.with_no_wake(f)?,
                    None => lat,
                };
                let lat = match &chord_legs {
                    Some(f) => lat.with_chord_legs(f)?,
                    None => lat,
                };
                let lat = if mach != 0.0 { lat.with_mach(mach)? } else { lat };
                // a lattice that is its own mirror image: two half systems
                match Mirror::find(&lat, MIRROR_TOLERANCE).filter(|_| mirror) {
                    Some(m) => SteadySolver::new_mirrored(lat, Arc::new(m)),
                    None => SteadySolver::new(lat),
                }
            })
            .map_err(PyCoreError::from)?;
        Ok(Self {
            inner: Arc::new(solver),
        })
    }

    /// Number of panels.
    #[getter]
    fn n_panels(&self) -> usize {
        self.inner.lattice().len()
    }

    /// Number of strips.
    #[getter]
    fn n_strips(&self) -> usize {
        self.inner.lattice().n_strips()
    }

    /// Whether the lattice is solved as its two mirror halves (a lattice
    /// that is its own mirror image in y, built with `mirror=True`); its
    /// `pivot_ratio` is then the smaller of the two halves'.
    #[getter]
    fn mirrored(&self) -> bool {
        self.inner.mirror().is_some()
    }

    /// Unit direction of the trailing legs, body axes.
    #[getter]
    fn trailing(&self) -> [f64; 3] {
        self.inner.lattice().trailing()
    }

    /// Smallest over largest LU pivot magnitude (conditioning indicator).
    #[getter]
    fn pivot_ratio(&self) -> f64 {
        self.inner.pivot_ratio()
    }

    /// (n, 3) collocation points, m, body axes.
    #[getter]
    fn collocation_points<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        rows3(py, self.inner.lattice().collocation_points())
    }

    /// (n, 3) unit normals, body axes.
    #[getter]
    fn normals<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        rows3(py, self.inner.lattice().normals())
    }

    /// (n, 3) force points (bound-leg midpoints), m, body axes.
    #[getter]
    fn force_points<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        rows3(py, self.inner.lattice().force_points())
    }

    /// (n, 3) bound-leg vectors b - a, m, body axes.
    #[getter]
    fn bound_vectors<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        rows3(py, self.inner.lattice().bound_vectors())
    }

    /// ((n, 3), (n, 3)) bound-leg endpoints a and b, m, body axes.
    #[getter]
    #[allow(clippy::type_complexity)]
    fn bound_legs<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<f64>>)> {
        let (a, b) = self.inner.lattice().bound_legs();
        Ok((rows3(py, a)?, rows3(py, b)?))
    }

    /// (n,) panel areas, m^2.
    #[getter]
    fn areas<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.inner.lattice().areas())
    }

    /// (n,) strip of each panel.
    #[getter]
    fn strips<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        let v: Vec<i64> = self.inner.lattice().strips().iter().map(|&s| s as i64).collect();
        PyArray1::from_vec(py, v)
    }

    /// (n,) position of each panel in its strip from the leading edge.
    #[getter]
    fn chord_indices<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        let v: Vec<i64> = self
            .inner
            .lattice()
            .chord_indices()
            .iter()
            .map(|&s| s as i64)
            .collect();
        PyArray1::from_vec(py, v)
    }

    /// Solve for the onset flow; return `(gamma, force, velocity)`.
    ///
    /// `onset_collocation`, `onset_force`: (n, 3) air velocity relative to
    /// each collocation point and force point, m/s, body axes. `density`:
    /// kg/m^3. Returns the circulations (n,) m^2/s, the panel forces (n, 3)
    /// N, and the local velocity at the force points (n, 3) m/s.
    #[allow(clippy::type_complexity)]
    fn solve<'py>(
        &self,
        py: Python<'py>,
        onset_collocation: &Bound<'py, PyAny>,
        onset_force: &Bound<'py, PyAny>,
        density: f64,
    ) -> PyResult<(
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray2<f64>>,
        Bound<'py, PyArray2<f64>>,
    )> {
        let n = Some(self.inner.lattice().len());
        let uc = view_f64(onset_collocation, "onset_collocation", &[n, Some(3)])?;
        let uf = view_f64(onset_force, "onset_force", &[n, Some(3)])?;
        let (uc, uf) = (slice(&uc, "onset_collocation")?, slice(&uf, "onset_force")?);
        let sol = py
            .detach(|| self.inner.solve(uc, uf, density))
            .map_err(PyCoreError::from)?;
        solution_arrays(py, sol)
    }

    /// Solve for the rigid-body onset `-(V_f + omega x x)`; return
    /// `(gamma, force, velocity)` as `solve` does.
    ///
    /// The first call solves directly; later calls superpose six unit
    /// solutions (made on the second call) and cost O(n). `velocity_body`: V_f, m/s; `omega_body`: rad/s;
    /// body axes; `density`: kg/m^3.
    #[allow(clippy::type_complexity)]
    fn solve_rigid<'py>(
        &self,
        py: Python<'py>,
        velocity_body: [f64; 3],
        omega_body: [f64; 3],
        density: f64,
    ) -> PyResult<(
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray2<f64>>,
        Bound<'py, PyArray2<f64>>,
    )> {
        let mut sol = vlm::Solution::default();
        py.detach(|| {
            self.inner
                .solve_rigid(velocity_body, omega_body, density, &mut sol)
        })
        .map_err(PyCoreError::from)?;
        solution_arrays(py, sol)
    }

    /// Trefftz-plane induced drag, N, along the trailing direction.
    fn trefftz_drag(&self, py: Python<'_>, gamma: &Bound<'_, PyAny>, density: f64) -> PyResult<f64> {
        let n = Some(self.inner.lattice().len());
        let g = view_f64(gamma, "gamma", &[n])?;
        let g = slice(&g, "gamma")?;
        Ok(py
            .detach(|| vlm::trefftz_drag(self.inner.lattice(), g, density))
            .map_err(PyCoreError::from)?)
    }

    /// Velocity (m, 3), m/s, induced at `points` (m, 3) by circulations `gamma` (n,).
    /// `components`: (m,) int64 component of each point (None: each
    /// horseshoe's own): points of one component see the horseshoes of
    /// another through their finite cores, as the lattice's own points do.
    #[pyo3(signature = (points, gamma, components = None))]
    fn induced_velocity<'py>(
        &self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
        gamma: &Bound<'py, PyAny>,
        components: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        induced_velocity_impl(py, self.inner.lattice(), points, gamma, components)
    }

    /// Solve `A X = rhs` with the factored normal-wash matrix: `rhs` (n,) or
    /// (n, k) normal velocities, m/s; returns X with the shape of `rhs`,
    /// m^2/s (circulations per right-hand side).
    fn solve_system<'py>(&self, py: Python<'py>, rhs: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let n = self.inner.lattice().len();
        let nd = rhs.getattr("ndim")?.extract::<usize>().unwrap_or(0);
        let (b, k) = if nd == 1 {
            let v = view_f64(rhs, "rhs", &[Some(n)])?;
            (slice(&v, "rhs")?.to_vec(), 1)
        } else {
            let v = view_f64(rhs, "rhs", &[Some(n), None])?;
            let k = v.shape()[1];
            let rows = slice(&v, "rhs")?;
            // row-major (n, k) -> column-major n x k
            let mut col = vec![0.0; n * k];
            for i in 0..n {
                for j in 0..k {
                    col[j * n + i] = rows[i * k + j];
                }
            }
            (col, k)
        };
        let mut x = b;
        py.detach(|| self.inner.solve_system_in_place(&mut x, k))
            .map_err(PyCoreError::from)?;
        if nd == 1 {
            return Ok(PyArray1::from_vec(py, x).into_any());
        }
        let arr = PyArray1::from_vec(py, x).reshape([k, n])?;
        Ok(arr.transpose()?.into_any())
    }

    /// Unit solutions for superposition: `onset_collocation`, `onset_force`
    /// (k, n, 3) unit onsets (air velocity relative to the points, m/s per
    /// unit coefficient). Returns a `LatticeBasis` whose `solve(coefficients,
    /// density)` solves any combination in O(n k).
    fn superposition(
        &self,
        py: Python<'_>,
        onset_collocation: &Bound<'_, PyAny>,
        onset_force: &Bound<'_, PyAny>,
    ) -> PyResult<LatticeBasis> {
        let n = self.inner.lattice().len();
        let uc = view_f64(onset_collocation, "onset_collocation", &[None, Some(n), Some(3)])?;
        let k = uc.shape()[0];
        let uf = view_f64(onset_force, "onset_force", &[Some(k), Some(n), Some(3)])?;
        let (uc, uf) = (slice(&uc, "onset_collocation")?, slice(&uf, "onset_force")?);
        let basis = py
            .detach(|| self.inner.basis(uc, uf, k))
            .map_err(PyCoreError::from)?;
        Ok(LatticeBasis {
            solver: Arc::clone(&self.inner),
            basis,
        })
    }

    /// The (n, n) normal-wash influence matrix, 1/m: entry (i, j) is the
    /// normal velocity at collocation point i per unit circulation of panel j.
    fn normalwash_matrix<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let n = self.inner.lattice().len();
        // Column-major n x n is the transpose of a row-major array.
        let arr = PyArray1::from_slice(
            py,
            self.inner.normalwash().ok_or_else(|| {
                InputError::new_err(
                    "this lattice is solved as its two mirror halves and holds no whole matrix: \
                         build it with VortexLattice(..., mirror=False) for the matrix",
                )
            })?,
        )
        .reshape([n, n])?;
        Ok(arr.transpose()?.cast_into::<PyArray2<f64>>()?)
    }

    fn __repr__(&self) -> String {
        let lat = self.inner.lattice();
        format!(
            "VortexLattice(n_panels={}, n_strips={})",
            lat.len(),
            lat.n_strips()
        )
    }
}

/// Unit solutions of a factored lattice, for superposition (made by
/// `VortexLattice.superposition`).
#[derive(Debug)]
#[pyclass(frozen, module = "morphwing._core")]
pub struct LatticeBasis {
    solver: Arc<SteadySolver>,
    basis: vlm::OnsetBasis,
}

#[pymethods]
impl LatticeBasis {
    /// Number of unit onsets.
    #[getter]
    fn n_units(&self) -> usize {
        self.basis.len()
    }

    /// Solve the onset `sum_u coefficients[u] * unit_u`; return `(gamma,
    /// force, velocity)` as `VortexLattice.solve` does.
    #[allow(clippy::type_complexity)]
    fn solve<'py>(
        &self,
        py: Python<'py>,
        coefficients: &Bound<'py, PyAny>,
        density: f64,
    ) -> PyResult<(
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray2<f64>>,
        Bound<'py, PyArray2<f64>>,
    )> {
        let c = view_f64(coefficients, "coefficients", &[Some(self.basis.len())])?;
        let c = slice(&c, "coefficients")?;
        let mut sol = vlm::Solution::default();
        py.detach(|| self.solver.solve_basis(&self.basis, c, density, &mut sol))
            .map_err(PyCoreError::from)?;
        solution_arrays(py, sol)
    }

    fn __repr__(&self) -> String {
        format!(
            "LatticeBasis(n_panels={}, n_units={})",
            self.solver.lattice().len(),
            self.basis.len()
        )
    }
}

fn induced_velocity_impl<'py>(
    py: Python<'py>,
    lat: &Lattice,
    points: &Bound<'py, PyAny>,
    gamma: &Bound<'py, PyAny>,
    components: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let p = view_f64(points, "points", &[None, Some(3)])?;
    let g = view_f64(gamma, "gamma", &[Some(lat.len())])?;
    let (p, g) = (slice(&p, "points")?, slice(&g, "gamma")?);
    let targets = match components {
        None => None,
        Some(c) => Some(component_ids(c, p.len() / 3)?),
    };
    let targets = targets.as_deref();
    let v = py
        .detach(|| vlm::induced_velocity_in(lat, p, targets, g))
        .map_err(PyCoreError::from)?;
    rows3(py, v)
}
