//! The quasi-steady vortex lattice in flight (docs/physics.md section 5): the
//! circulation follows the instantaneous boundary condition of the panels
//! posed with their bodies at q, the onset of every collocation and force
//! point `-(V_f + omega x x + sum_j x_j qdot_j)`.
//!
//! [`QuasiSteady`] keeps the lattice of the current shape, and reuses it
//! six ways:
//!
//! * while the shape stays put (q within `shape_tolerance` of the cached
//!   shape), the onset is linear in the 6 + nj coefficients (V_f, omega,
//!   qdot): each evaluation superposes unit solutions (O(n k), no n x n
//!   work). A shape met first gets seven units (the six rigid motions and
//!   the morphing onset of the current qdot, enough for the evaluations
//!   that share that qdot, as the two stages of a Runge-Kutta half step
//!   do); from its third evaluation on with another qdot it gets the full
//!   6 + nj; from its fifth, when the panel forces are not asked for, its
//!   loads are a quadratic form of the coefficients (`LoadTensor`, O(k^2));
//! * shapes between exact ones are interpolated (`crate::shapes`): on a
//!   straight path of the joints met before (three exact shapes in a row
//!   on a line of joint space), from exact shapes at the Chebyshev nodes of
//!   segments of the path whose estimated error is below
//!   [`SEGMENT_TOLERANCE`]; a settling shape off such a path, from a
//!   quadratic through a stencil of exact shapes about it;
//! * a new shape assembles its influence matrix and solves with the last
//!   factorization as the preconditioner of the refinement
//!   ([`SteadySolver::refit`]); once the borrowed factors need more than
//!   [`REFIT_MAX_STEPS`] refinement steps, the next shape is factored afresh;
//! * a shape that is its own mirror image (the aircraft is symmetric at
//!   q = 0 and the joints moved symmetrically) is solved as two half
//!   systems (`vlm::mirror`): half the assembly, a quarter of the
//!   factorization, the same solutions;
//! * the induced velocities of a refitted lattice are summed without
//!   assembling the velocity influence at the force points.
//!
//! With `reuse = false` every evaluation poses, assembles, factors and
//! solves from scratch (the baseline of the benchmarks).

use super::{AeroLoads, Aerodynamics, LatticeStats, Loads, Motion, Panels, PointLoads, V3};
use crate::error::{check_finite, check_len, CoreError, CoreResult};
use crate::model::{add, cross, mat_vec, scale, Model, Poses};
use crate::shapes::{directions, stencil, Line, Segment, ShapeInterpolant};
use crate::vlm::solver::{check_density, superpose_units, MIRROR_TOLERANCE};
use crate::vlm::{Lattice, Mirror, OnsetBasis, Solution, SteadySolver};
use std::sync::Arc;

/// Evaluations of one shape that may make units for one joint-rate vector
/// (seven units); later evaluations with another rate make the full 6 + nj.
const DIRECT_USES: usize = 2;

/// How the lattice is reused between evaluations.
#[derive(Debug, Clone, Copy)]
pub struct LatticeOptions {
    /// Reuse the lattice while the shape stays put and refit it when it
    /// moves (false: the from-scratch baseline).
    pub reuse: bool,
    /// Joint motion (rad or m) below which the shape counts as unchanged.
    pub shape_tolerance: f64,
    /// Interpolate shapes between exact ones (`crate::shapes`): along a
    /// straight path of the joints, and through a stencil about a settling
    /// shape (with `reuse` only).
    pub interpolate: bool,
    /// Step (rad or m) of the stencil about a settling shape; 0 for none.
    pub interpolation_step: f64,
}

impl Default for LatticeOptions {
    fn default() -> Self {
        Self {
            reuse: true,
            shape_tolerance: 1e-12,
            interpolate: true,
            interpolation_step: 1e-4,
        }
    }
}

/// The quasi-steady lattice with its shape cache.
#[derive(Debug)]
pub struct QuasiSteady {
    model: Arc<Model>,
    panels: Arc<Panels>,
    /// Force points in F at q = 0 (the points of the panel forces).
    force_points0: Vec<V3>,
    /// The pairing of the panels with their mirror images at q = 0, if the
    /// aircraft is symmetric there.
    mirror: Option<Arc<Mirror>>,
    opts: LatticeOptions,
    poses: Poses,
    shape: Option<Shape>,
    solution: Solution,
    onset_c: Vec<f64>,
    onset_f: Vec<f64>,
    stats: LatticeStats,
    /// The interpolant of the settling shape, if one is built.
    interpolant: Option<Interpolant>,
    /// The current shape when it came from an interpolant.
    interpolated: Option<Interpolated>,
    /// The last exact shapes met by evaluations (not the stencils'), oldest
    /// first.
    history: Vec<Vec<f64>>,
    /// Interpolants in a row that served fewer shapes than they cost.
    misses: i32,
    /// Straight paths of the joints met so far, newest last, with the
    /// interpolants built along them.
    lines: Vec<LinePath>,
    /// The coefficients and density of the last evaluation if its loads
    /// came from a [`LoadTensor`]: its panel forces are made when asked for.
    pending: Option<(Vec<f64>, f64)>,
    /// Counts changes of the current shape (exact or interpolated).
    generation: u64,
    /// Keep the circulations' derivative along a straight path (for the
    /// unsteady term), and build no stencils.
    derivatives: bool,
}

/// The current shape, as the unsteady term sees it.
#[derive(Debug)]
pub(crate) enum Current<'a> {
    /// An exact shape: its lattice and the joint Jacobians at its
    /// collocation points (`[i * nj + j]`).
    Exact {
        solver: &'a SteadySolver,
        jac_c: &'a [V3],
        q: &'a [f64],
    },
    /// A shape on a straight path: the seven unit circulations (`n x 7`,
    /// the six rigid motions and the path's direction), their derivative
    /// along the path, and the path's unit direction.
    Path {
        gamma: &'a [f64],
        rate: &'a [f64],
        direction: &'a [f64],
    },
    /// A shape from a stencil's quadratic (not built with derivatives).
    Stencil,
    /// No shape yet.
    None,
}

impl QuasiSteady {
    /// The lattice of `panels` on `model`. Fails on panels that do not fit
    /// the model (a body index out of range, a length mismatch) or do not
    /// form a lattice, and on bad options.
    pub fn new(model: Arc<Model>, panels: Arc<Panels>, opts: LatticeOptions) -> CoreResult<Self> {
        if !(opts.interpolation_step.is_finite() && opts.interpolation_step >= 0.0) {
            return Err(CoreError::InvalidArgument {
                name: "interpolation_step",
                value: opts.interpolation_step,
                rule: "the interpolation step must be finite and >= 0 (0: no interpolation)",
            });
        }
        if !(opts.shape_tolerance.is_finite() && opts.shape_tolerance >= 0.0) {
            return Err(CoreError::InvalidArgument {
                name: "shape_tolerance",
                value: opts.shape_tolerance,
                rule: "the shape tolerance must be finite and >= 0",
            });
        }
        let p = &*panels;
        let n = p.strips.len();
        check_len("corners0", &p.corners0, n, 12)?;
        if p.body.len() != n {
            return Err(CoreError::Shape {
                name: "panel body",
                expected: format!("{n} bodies (one per panel)"),
                got: format!("{}", p.body.len()),
            });
        }
        if let Some(&b) = p.body.iter().find(|&&b| b >= model.n_bodies()) {
            return Err(CoreError::InvalidArgument {
                name: "panel body",
                value: b as f64,
                rule: "every panel must belong to a body of the model",
            });
        }
        let lat = p.lattice(&p.corners0)?;
        let mirror = Mirror::find(&lat, MIRROR_TOLERANCE).map(Arc::new);
        let force_points0 = (0..n).map(|i| [0, 1, 2].map(|d| lat.force_point[d][i])).collect();
        let poses = model.poses(&vec![0.0; model.n_joints()])?;
        Ok(Self {
            model,
            panels,
            force_points0,
            mirror,
            opts,
            poses,
            shape: None,
            solution: Solution::default(),
            onset_c: Vec::new(),
            onset_f: Vec::new(),
            stats: LatticeStats::default(),
            interpolant: None,
            interpolated: None,
            history: Vec::new(),
            misses: 0,
            lines: Vec::new(),
            pending: None,
            generation: 0,
            derivatives: false,
        })
    }

    /// Keep the circulations' derivative along straight paths and build no
    /// stencils (what the unsteady term needs).
    pub(crate) fn with_derivatives(mut self) -> Self {
        self.derivatives = true;
        self
    }

    /// The panels.
    pub fn panels(&self) -> &Panels {
        &self.panels
    }

    /// A number that changes whenever the current shape does.
    pub(crate) fn generation(&self) -> u64 {
        self.generation
    }

    /// The current shape (after [`Self::lattice_loads`]).
    pub(crate) fn current(&self) -> Current<'_> {
        if let Some(it) = &self.interpolated {
            return match (&it.morph, &it.rate) {
                (Some(u), Some(rate)) => Current::Path {
                    gamma: &it.values[..7 * self.n_panels()],
                    rate,
                    direction: u,
                },
                _ => Current::Stencil,
            };
        }
        match &self.shape {
            Some(s) => Current::Exact {
                solver: &s.solver,
                jac_c: &s.jac_c,
                q: &s.q,
            },
            None => Current::None,
        }
    }

    /// Make `q` an exact shape (the current one, posed and solved afresh
    /// if it was interpolated).
    pub(crate) fn make_exact(&mut self, q: &[f64]) -> CoreResult<()> {
        if self.interpolated.take().is_some() || self.shape.as_ref().is_none_or(|s| s.q != q) {
            self.new_shape(q)?;
        }
        Ok(())
    }

    /// The quasi-steady point forces of the last evaluation (at the force
    /// points), appended to `out`.
    pub(crate) fn append_point_loads(&mut self, out: &mut PointLoads) {
        self.refresh();
        let n = self.solution.force.len() / 3;
        out.body.extend_from_slice(&self.panels.body[..n]);
        out.point0.extend_from_slice(&self.force_points0[..n]);
        out.force
            .extend(self.solution.force.chunks_exact(3).map(|f| [f[0], f[1], f[2]]));
    }
}

impl Aerodynamics for QuasiSteady {
    fn name(&self) -> &'static str {
        "quasi-steady"
    }

    fn n_panels(&self) -> usize {
        QuasiSteady::n_panels(self)
    }

    fn loads(&mut self, motion: &Motion<'_>, forces: bool) -> CoreResult<AeroLoads> {
        let loads = self.lattice_loads(
            motion.q,
            motion.qdot,
            motion.velocity,
            motion.omega,
            motion.density,
            forces,
        )?;
        Ok(AeroLoads { loads, rate: None })
    }

    fn point_loads(&mut self, _accelerations: &[f64; 6], out: &mut PointLoads) {
        out.body.clear();
        out.point0.clear();
        out.force.clear();
        self.append_point_loads(out);
    }

    fn panel_forces(&mut self) -> &[f64] {
        QuasiSteady::panel_forces(self)
    }

    fn circulation(&mut self) -> &[f64] {
        QuasiSteady::circulation(self)
    }

    fn stats(&self) -> LatticeStats {
        QuasiSteady::stats(self)
    }
}

/// The lattice of one shape.
#[derive(Debug)]
struct Shape {
    q: Vec<f64>,
    solver: SteadySolver,
    /// Joint Jacobians at the collocation and force points, `[i * nj + j]`.
    jac_c: Vec<V3>,
    jac_f: Vec<V3>,
    /// Unit solutions and, for a basis made for one joint-rate vector, that
    /// vector (its morphing onset is the seventh unit).
    basis: Option<(OnsetBasis, Option<Vec<f64>>)>,
    uses: usize,
    /// The lattice loads as a quadratic form in the basis' coefficients,
    /// made for a shape held over many evaluations.
    tensor: Option<LoadTensor>,
}

/// The onset -(V_f + omega x x + sum_j x_j qdot_j) at the collocation and
/// force points of a shape (`n x 3` each).
fn onset(shape: &Shape, qd: &[f64], v: V3, w: V3, oc: &mut Vec<f64>, of: &mut Vec<f64>) {
    let lat = shape.solver.lattice();
    let n = lat.len();
    let nj = qd.len();
    oc.resize(3 * n, 0.0);
    of.resize(3 * n, 0.0);
    for (pts, jac, out) in [
        (&lat.collocation, &shape.jac_c, oc),
        (&lat.force_point, &shape.jac_f, of),
    ] {
        for i in 0..n {
            let x = [pts[0][i], pts[1][i], pts[2][i]];
            let mut u = add(v, cross(w, x));
            for j in 0..nj {
                u = add(u, scale(qd[j], jac[i * nj + j]));
            }
            out[3 * i..3 * i + 3].copy_from_slice(&scale(-1.0, u));
        }
    }
}

/// `k` unit onsets at the collocation and force points (`k` blocks of
/// `n x 3`): V_f = e_d -> -e_d, omega = e_d -> -(e_d x x), then either one
/// per joint (qdot_j = 1 -> -x_j) or, with `morph`, the one morphing onset
/// -sum_j x_j morph_j.
fn units(shape: &Shape, morph: Option<&[f64]>, k: usize) -> (Vec<f64>, Vec<f64>) {
    let lat = shape.solver.lattice();
    let n = lat.len();
    let nj = shape.jac_c.len() / n.max(1);
    let mut uc = vec![0.0; k * n * 3];
    let mut uf = vec![0.0; k * n * 3];
    for (pts, jac, out) in [
        (&lat.collocation, &shape.jac_c, &mut uc),
        (&lat.force_point, &shape.jac_f, &mut uf),
    ] {
        for i in 0..n {
            let x = [pts[0][i], pts[1][i], pts[2][i]];
            for d in 0..3 {
                let mut e = [0.0; 3];
                e[d] = 1.0;
                out[(d * n + i) * 3 + d] = -1.0;
                let ex = cross(e, x);
                for c in 0..3 {
                    out[((3 + d) * n + i) * 3 + c] = -ex[c];
                }
            }
            match morph {
                Some(qd) => {
                    let mut u = [0.0; 3];
                    for j in 0..nj {
                        u = add(u, scale(qd[j], jac[i * nj + j]));
                    }
                    for c in 0..3 {
                        out[(6 * n + i) * 3 + c] = -u[c];
                    }
                }
                None => {
                    for j in 0..nj {
                        let jv = jac[i * nj + j];
                        for c in 0..3 {
                            out[((6 + j) * n + i) * 3 + c] = -jv[c];
                        }
                    }
                }
            }
        }
    }
    (uc, uf)
}

/// Refinement steps with borrowed factors beyond which the next shape is
/// factored afresh: a fresh f32 factorization converges in two or three, and
/// each step costs an `n x n` product and two triangular solves per unit
/// while the factorization costs about four steps' worth of seven units.
pub const REFIT_MAX_STEPS: usize = 4;

/// Whether the next shape should be factored rather than refitted: this
/// one's borrowed factors took more than [`REFIT_MAX_STEPS`] steps.
fn stale(s: &Shape) -> bool {
    let sys = &s.solver;
    sys.is_refit() && sys.borrows_factors() && sys.last_refinements() > REFIT_MAX_STEPS
}

/// Whether a refitted shape's borrowed factors stopped converging fast, so
/// that its own matrix was factored.
fn refactored(s: &Shape) -> bool {
    let sys = &s.solver;
    sys.is_refit() && !sys.borrows_factors()
}

/// A straight path of the joints and the segments interpolated along it.
#[derive(Debug)]
struct LinePath {
    line: Line,
    segments: Vec<Segment>,
    /// Length of the next segment up and down the path (rad or m).
    next_length: [f64; 2],
    /// Segments rejected in a row.
    rejected: usize,
}

/// Degree of the interpolant of a segment of a straight path
/// (`SEGMENT_DEGREE + 1` exact shapes).
pub const SEGMENT_DEGREE: usize = 12;

/// Largest estimated error of a segment's interpolant relative to the
/// size of each of its quantities (the last Chebyshev coefficients); a
/// segment above it is solved again over a shorter length.
pub const SEGMENT_TOLERANCE: f64 = 1e-12;

/// Length of the first segment of a path (rad or m); later ones adapt to
/// the error of the last.
const FIRST_SEGMENT: f64 = 0.2;

/// Paths kept, segments per path, and segments rejected in a row after
/// which a path is given up.
const MAX_LINES: usize = 2;
const MAX_SEGMENTS: usize = 16;
const MAX_REJECTED: usize = 3;

/// Numbers all segments of a kernel may hold (128 MiB): 70 segments of the
/// 508-panel gull wing, 11 at 3200 panels; beyond it, shapes are solved
/// exactly.
const MAX_SEGMENT_VALUES: usize = 16 << 20;

/// A shape evaluated from an interpolant.
#[derive(Debug)]
struct Interpolated {
    q: Vec<f64>,
    /// Laid out as [`snapshot`].
    values: Vec<f64>,
    /// The joint-rate direction of the seventh unit (a straight path), or
    /// None for the full 6 + nj units.
    morph: Option<Vec<f64>>,
    /// On a straight path, with [`QuasiSteady::derivatives`]: the unit
    /// circulations' derivative along the path (`n x 7`, per rad or m).
    rate: Option<Vec<f64>>,
    uses: usize,
    tensor: Option<LoadTensor>,
}

impl Interpolated {
    fn new(q: &[f64], values: Vec<f64>, morph: Option<Vec<f64>>) -> Self {
        Self {
            q: q.to_vec(),
            values,
            morph,
            rate: None,
            uses: 0,
            tensor: None,
        }
    }
}

/// Evaluations of one shape after which its lattice loads come from a
/// [`LoadTensor`] (when the panel forces themselves are not asked for).
const TENSOR_USES: usize = 4;

/// The lattice loads of a shape as a quadratic form in the coefficients
/// `c` of its unit onsets: with circulations `Gamma = sum_u c_u Gamma_u`
/// and local velocities `v = sum_w c_w v_w`, the Kutta-Joukowski forces
/// `rho Gamma_i v_i x l_i` sum to `F = rho sum_uw c_u c_w T_uw`, `T_uw =
/// sum_i Gamma_u,i (v_w,i x l_i)`, and their moments about O to `M = rho
/// sum_uw c_u c_w sum_i x_i x (Gamma_u,i (v_w,i x l_i))`: O(k^2) per
/// evaluation instead of O(n k).
#[derive(Debug, Clone)]
struct LoadTensor {
    k: usize,
    force: Vec<V3>,
    moment: Vec<V3>,
}

impl LoadTensor {
    /// From unit circulations (`n x k` column-major) and unit velocities
    /// (`k` blocks of `n x 3`), with the bound leg and force point of panel
    /// `i` from `geometry(i)`.
    fn new(
        gamma: &[f64],
        velocity: &[f64],
        n: usize,
        k: usize,
        geometry: impl Fn(usize) -> (V3, V3),
    ) -> Self {
        let mut force = vec![[0.0; 3]; k * k];
        let mut moment = vec![[0.0; 3]; k * k];
        let mut vxl = vec![[0.0; 3]; k];
        for i in 0..n {
            let (l, x) = geometry(i);
            for (w, out) in vxl.iter_mut().enumerate() {
                let o = (w * n + i) * 3;
                *out = cross([velocity[o], velocity[o + 1], velocity[o + 2]], l);
            }
            for u in 0..k {
                let g = gamma[u * n + i];
                if g == 0.0 {
                    continue;
                }
                for (w, c) in vxl.iter().enumerate() {
                    let f = scale(g, *c);
                    force[u * k + w] = add(force[u * k + w], f);
                    moment[u * k + w] = add(moment[u * k + w], cross(x, f));
                }
            }
        }
        Self { k, force, moment }
    }

    fn loads(&self, coefficients: &[f64], density: f64) -> Loads {
        let mut out = Loads::default();
        for (u, &cu) in coefficients.iter().enumerate().take(self.k) {
            if cu == 0.0 {
                continue;
            }
            for (w, &cw) in coefficients.iter().enumerate().take(self.k) {
                let c = cu * cw;
                out.force = add(out.force, scale(c, self.force[u * self.k + w]));
                out.moment = add(out.moment, scale(c, self.moment[u * self.k + w]));
            }
        }
        Loads {
            force: scale(density, out.force),
            moment: scale(density, out.moment),
        }
    }
}

/// Joint rates off a straight path's direction by more than this, relative
/// to the largest rate (at least 1 rad/s or m/s), are not along the path.
pub const RATE_TOLERANCE: f64 = 1e-12;

/// The rate `u . qdot` along the unit direction `u`, if the joint rates lie
/// along it (within [`RATE_TOLERANCE`]).
pub(crate) fn rate_along(qd: &[f64], u: &[f64]) -> Option<f64> {
    let rate: f64 = qd.iter().zip(u).map(|(a, b)| a * b).sum();
    let size = qd.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    qd.iter()
        .zip(u)
        .all(|(a, b)| (a - rate * b).abs() <= RATE_TOLERANCE * size)
        .then_some(rate)
}

/// An interpolant with what it cost and what it served.
#[derive(Debug)]
struct Interpolant {
    shapes: ShapeInterpolant,
    /// Exact shapes of its stencil beyond the centre.
    cost: usize,
    served: usize,
}

/// Directions beyond which no interpolant is built (a stencil of
/// `1 + 2d + d(d - 1)` exact shapes: 13 for three).
pub const MAX_DIRECTIONS: usize = 3;

/// Exact shapes met in a row from which the remaining travel of a settling
/// shape is estimated.
const HISTORY: usize = 3;

impl QuasiSteady {
    /// Number of panels (0 without a lattice).
    pub fn n_panels(&self) -> usize {
        self.panels.strips.len()
    }

    /// What the lattice has done so far.
    pub fn stats(&self) -> LatticeStats {
        let mut s = self.stats;
        if self.shape.as_ref().is_some_and(refactored) {
            s.refactored += 1;
        }
        s
    }

    /// The panel forces of the last evaluation (`n x 3`, N, at the force
    /// points of the current shape).
    pub fn panel_forces(&mut self) -> &[f64] {
        self.refresh();
        &self.solution.force
    }

    /// The circulations of the last evaluation, m^2/s.
    pub fn circulation(&mut self) -> &[f64] {
        self.refresh();
        &self.solution.gamma
    }

    /// Superpose the last evaluation's panel forces if its loads came from
    /// the load tensor.
    pub(crate) fn refresh(&mut self) {
        let Some((coef, density)) = self.pending.take() else {
            return;
        };
        let n = self.n_panels();
        if let Some(it) = &self.interpolated {
            superpose(&it.values, n, &coef, density, &mut self.solution);
        } else if let Some(shape) = &self.shape {
            if let Some((basis, _)) = &shape.basis {
                // The coefficients were checked when they were first used.
                let _ = shape
                    .solver
                    .solve_basis(basis, &coef, density, &mut self.solution);
            }
        }
    }

    /// Lattice loads at (q, qdot, V_f, omega), about O; the panel forces are
    /// left in `self.solution` (with `forces`, or else made when asked for
    /// if a held shape's loads come from its load tensor).
    pub(crate) fn lattice_loads(
        &mut self,
        q: &[f64],
        qd: &[f64],
        v: V3,
        w: V3,
        density: f64,
        forces: bool,
    ) -> CoreResult<Loads> {
        self.pending = None;
        check_density(density)?;
        let tol = self.opts.shape_tolerance;
        let current = match &self.interpolated {
            Some(it) => Some(&it.q[..]),
            None => self.shape.as_ref().map(|s| &s.q[..]),
        };
        let same = self.opts.reuse
            && current
                .is_some_and(|c| c == q || (tol > 0.0 && c.iter().zip(q).all(|(a, b)| (a - b).abs() <= tol)));
        if !same && !self.along_line(q, qd)? && !self.interpolate(q) {
            self.interpolated = None;
            self.new_shape(q)?;
            self.generation += 1;
            if self.opts.reuse {
                self.settling(q)?;
            }
        }
        if let Some(it) = &self.interpolated {
            let mut coef = Vec::with_capacity(6 + qd.len());
            coef.extend_from_slice(&v);
            coef.extend_from_slice(&w);
            match &it.morph {
                None => coef.extend_from_slice(qd),
                // Values along a straight path carry the morphing onset of its
                // direction alone: the joint rates must lie along it.
                Some(u) => match rate_along(qd, u) {
                    Some(rate) => coef.push(rate),
                    None => coef.clear(),
                },
            }
            if !coef.is_empty() {
                check_finite("coefficients", &coef)?;
                self.stats.superposed += 1;
                let n = self.n_panels();
                let Some(it) = self.interpolated.as_mut() else {
                    return Ok(Loads::default());
                };
                it.uses += 1;
                if !forces && it.uses > TENSOR_USES {
                    let k = coef.len();
                    let values = &it.values;
                    let tensor = it.tensor.get_or_insert_with(|| {
                        let [gamma, velocity, bound, point] = snapshot_parts(values, n, k);
                        LoadTensor::new(gamma, velocity, n, k, |i| {
                            let (l, x) = (&bound[3 * i..], &point[3 * i..]);
                            ([l[0], l[1], l[2]], [x[0], x[1], x[2]])
                        })
                    });
                    let loads = tensor.loads(&coef, density);
                    self.pending = Some((coef, density));
                    return Ok(loads);
                }
                return Ok(superpose(&it.values, n, &coef, density, &mut self.solution));
            }
            // Rates off the path: this shape is solved exactly.
            self.interpolated = None;
            self.new_shape(q)?;
            self.generation += 1;
        }
        let nj = self.model.n_joints();
        let Some(shape) = self.shape.as_mut() else {
            return Ok(Loads::default());
        };
        shape.uses += 1;
        let n = shape.solver.lattice().len();
        let full = shape.basis.as_ref().is_some_and(|(_, morph)| morph.is_none());
        let same_rate = shape
            .basis
            .as_ref()
            .is_some_and(|(_, morph)| morph.as_deref() == Some(qd));
        if !self.opts.reuse {
            // The baseline: one direct solve of this onset.
            onset(shape, qd, v, w, &mut self.onset_c, &mut self.onset_f);
            shape
                .solver
                .solve_into(&self.onset_c, &self.onset_f, density, &mut self.solution)?;
            self.stats.direct_solves += 1;
        } else {
            if !full && !same_rate {
                // Unit onsets: V_f = e_k -> -e_k; omega = e_k -> -(e_k x x);
                // then either qdot_j = 1 -> -x_j for every joint (a shape
                // held: any joint rates), or the morphing velocity of this
                // qdot alone (a shape met by the two evaluations of a
                // Runge-Kutta half step, which share qdot).
                let morph = if shape.uses > DIRECT_USES {
                    None
                } else {
                    Some(qd.to_vec())
                };
                let k = 6 + morph.as_ref().map_or(nj, |_| 1);
                let (uc, uf) = units(shape, morph.as_deref(), k);
                let basis = shape.solver.basis(&uc, &uf, k)?;
                shape.basis = Some((basis, morph));
                shape.tensor = None;
                self.stats.bases += 1;
            }
            let Some((basis, morph)) = &shape.basis else {
                return Ok(Loads::default());
            };
            let mut coef = Vec::with_capacity(6 + nj);
            coef.extend_from_slice(&v);
            coef.extend_from_slice(&w);
            if morph.is_some() {
                coef.push(1.0);
            } else {
                coef.extend_from_slice(qd);
            }
            self.stats.superposed += 1;
            if !forces && shape.uses > TENSOR_USES {
                check_finite("coefficients", &coef)?;
                let lat = shape.solver.lattice();
                let tensor = shape.tensor.get_or_insert_with(|| {
                    LoadTensor::new(basis.circulations(), basis.velocities(), n, coef.len(), |i| {
                        let l = [0, 1, 2].map(|d| lat.bound_b[d][i] - lat.bound_a[d][i]);
                        (l, [0, 1, 2].map(|d| lat.force_point[d][i]))
                    })
                });
                let loads = tensor.loads(&coef, density);
                self.pending = Some((coef, density));
                return Ok(loads);
            }
            shape
                .solver
                .solve_basis(basis, &coef, density, &mut self.solution)?;
        }
        let lat = shape.solver.lattice();
        let mut loads = Loads::default();
        for i in 0..n {
            let f = [
                self.solution.force[3 * i],
                self.solution.force[3 * i + 1],
                self.solution.force[3 * i + 2],
            ];
            let xf = [
                lat.force_point[0][i],
                lat.force_point[1][i],
                lat.force_point[2][i],
            ];
            loads.force = add(loads.force, f);
            loads.moment = add(loads.moment, cross(xf, f));
        }
        Ok(loads)
    }

    /// Make the interpolant of a straight path at `q` the current shape, if
    /// `q` lies on a path met before; a part of the path not yet covered
    /// gets its segments first (exact shapes at their nodes).
    fn along_line(&mut self, q: &[f64], qd: &[f64]) -> CoreResult<bool> {
        if !(self.opts.reuse && self.opts.interpolate) {
            return Ok(false);
        }
        let Some((li, s)) = self
            .lines
            .iter()
            .enumerate()
            .rev()
            .find_map(|(i, l)| l.line.coordinate(q).map(|s| (i, s)))
        else {
            return Ok(false);
        };
        if rate_along(qd, self.lines[li].line.direction()).is_none() {
            return Ok(false);
        }
        if !self.lines[li].segments.iter().any(|g| g.contains(s)) && !self.cover(li, s) {
            return Ok(false);
        }
        let path = &self.lines[li];
        let Some(seg) = path.segments.iter().find(|g| g.contains(s)) else {
            return Ok(false);
        };
        let mut values = self.interpolated.take().map(|it| it.values).unwrap_or_default();
        seg.evaluate_into(s, &mut values);
        let mut it = Interpolated::new(q, values, Some(path.line.direction().to_vec()));
        if self.derivatives {
            let mut rate = Vec::new();
            seg.derivative_into(s, 7 * self.n_panels(), &mut rate);
            it.rate = Some(rate);
        }
        self.interpolated = Some(it);
        self.stats.interpolated += 1;
        self.generation += 1;
        Ok(true)
    }

    /// Extend the segments of path `li` until they cover `s`; false (and
    /// the path dropped) if a shape of a segment cannot be solved or the
    /// path has all its segments.
    fn cover(&mut self, li: usize, s: f64) -> bool {
        // The blocks of a path's snapshot: seven units' circulations, their
        // velocities, the bound legs, the force points.
        let n = self.n_panels();
        let k = 7;
        let mut blocks = vec![n; k];
        blocks.extend(std::iter::repeat_n(3 * n, k + 2));
        loop {
            let path = &self.lines[li];
            if path.segments.iter().any(|g| g.contains(s)) {
                return true;
            }
            let held: usize = self
                .lines
                .iter()
                .flat_map(|l| &l.segments)
                .map(Segment::len)
                .sum();
            if path.segments.len() >= MAX_SEGMENTS
                || held + (SEGMENT_DEGREE + 1) * 34 * n > MAX_SEGMENT_VALUES
            {
                return false;
            }
            let covered = path.segments.iter().fold(None, |acc: Option<(f64, f64)>, g| {
                let (lo, hi) = g.range();
                Some(acc.map_or((lo, hi), |(a, b)| (a.min(lo), b.max(hi))))
            });
            // Segments grow from the covered part outwards, up or down the
            // path, each way at its own length.
            let up = covered.is_none_or(|(_, b)| s > b);
            let len = path.next_length[usize::from(!up)];
            let (lo, hi) = match covered {
                None => (s, s + len),
                Some((_, b)) if up => (b, b + len),
                Some((a, _)) => (a - len, a),
            };
            let line = path.line.clone();
            let mut values = Vec::with_capacity(SEGMENT_DEGREE + 1);
            for x in Segment::nodes(lo, hi, SEGMENT_DEGREE) {
                let solved = self
                    .new_shape(&line.point(x))
                    .and_then(|_| self.snapshot(Some(line.direction())));
                match solved {
                    Ok(v) => values.push(v),
                    Err(_) => {
                        self.lines.remove(li);
                        return false;
                    }
                }
            }
            let seg = Segment::new(lo, hi, values);
            let est = seg.error_estimate(&blocks);
            let path = &mut self.lines[li];
            // The error of a Chebyshev interpolant of degree p scales as the
            // p-th power of the length, until it meets the round-off of the
            // exact shapes (~1e-14): below a tenth of the tolerance, double.
            let fit = if est < 0.1 * SEGMENT_TOLERANCE {
                2.0
            } else {
                0.9 * (SEGMENT_TOLERANCE / est).powf(1.0 / SEGMENT_DEGREE as f64)
            };
            path.next_length[usize::from(!up)] = len * fit.min(2.0);
            if est <= SEGMENT_TOLERANCE {
                path.segments.push(seg);
                path.rejected = 0;
                self.stats.segments += 1;
            } else {
                self.stats.segments_rejected += 1;
                path.rejected += 1;
                if path.rejected >= MAX_REJECTED {
                    // Shorter segments did not bring the estimate down: the
                    // exact shapes' own noise is above the tolerance here.
                    self.lines.remove(li);
                    return false;
                }
            }
        }
    }

    /// Make the interpolant's value at `q` the current shape, if `q` lies in
    /// its cube; drop an interpolant that `q` has left.
    fn interpolate(&mut self, q: &[f64]) -> bool {
        let Some(it) = self.interpolant.as_mut() else {
            return false;
        };
        match it.shapes.coordinates(q) {
            Some(sigma) => {
                let mut values = self.interpolated.take().map(|it| it.values).unwrap_or_default();
                it.shapes.evaluate_into(&sigma, &mut values);
                self.interpolated = Some(Interpolated::new(q, values, None));
                self.generation += 1;
                it.served += 1;
                self.stats.interpolated += 1;
                true
            }
            None => {
                // An interpolant that served fewer shapes than twice its
                // stencil did not pay: the next one waits for a slower shape.
                self.misses = if it.served < 2 * it.cost {
                    self.misses + 1
                } else {
                    0
                };
                self.interpolant = None;
                false
            }
        }
    }

    /// After the exact shape `q` of an evaluation: build an interpolant
    /// about it if the shape is settling, so slowly that the estimated
    /// remaining travel stays inside half the stencil's step.
    ///
    /// The travel is the geometric series of the last steps between exact
    /// shapes, `b r / (1 - r)` with `r = b / a` for the last two steps
    /// `a`, `b` (the joints' largest moves); each interpolant in a row that
    /// did not pay divides the allowance by four.
    fn settling(&mut self, q: &[f64]) -> CoreResult<()> {
        self.history.push(q.to_vec());
        if self.history.len() > HISTORY {
            self.history.remove(0);
        }
        let h = self.opts.interpolation_step;
        if !self.opts.interpolate || self.interpolant.is_some() || self.history.len() < HISTORY {
            return Ok(());
        }
        let [a, b, c] = [0, 1, 2].map(|i| &self.history[i][..]);
        // A new path, unless this shape is on one already kept (whose
        // segments could not take it).
        let known = self.lines.iter().any(|l| l.line.coordinate(c).is_some());
        if let Some(line) = Line::through(a, b, c, self.opts.shape_tolerance).filter(|_| !known) {
            // Joints moving in proportion: interpolate along their path.
            if self.lines.len() >= MAX_LINES {
                self.lines.remove(0);
            }
            self.lines.push(LinePath {
                line,
                segments: Vec::new(),
                next_length: [FIRST_SEGMENT; 2],
                rejected: 0,
            });
            return Ok(());
        }
        if h <= 0.0 || self.derivatives {
            // (The unsteady term needs the circulations' rate along the
            // motion, which a stencil's quadratic does not carry to the
            // accuracy of the rest: settling shapes off a path are exact.)
            return Ok(());
        }
        let largest = |a: &[f64], b: &[f64]| a.iter().zip(b).fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()));
        let a = largest(&self.history[1], &self.history[0]);
        let b = largest(&self.history[2], &self.history[1]);
        if !(a > 0.0 && b < a) {
            return Ok(());
        }
        let r = b / a;
        let remaining = b * r / (1.0 - r);
        if remaining > 0.5 * h * 0.25_f64.powi(self.misses) {
            return Ok(());
        }
        let views: Vec<&[f64]> = self.history.iter().map(|v| &v[..]).collect();
        let groups = directions(&views, self.opts.shape_tolerance);
        if groups.is_empty() || groups.len() > MAX_DIRECTIONS {
            return Ok(());
        }
        if self.build_interpolant(q, groups).is_err() {
            // A stencil shape that cannot be solved: carry on with exact
            // shapes, from this one posed again.
            self.interpolant = None;
            self.interpolated = None;
            self.misses = i32::MAX / 2;
            self.new_shape(q)?;
        }
        Ok(())
    }

    /// Solve the stencil about the current exact shape `q` and make the
    /// interpolant through it; the centre becomes the current shape.
    fn build_interpolant(&mut self, q: &[f64], groups: Vec<Vec<usize>>) -> CoreResult<()> {
        let h = self.opts.interpolation_step;
        let offsets = stencil(groups.len());
        let mut values = Vec::with_capacity(offsets.len());
        values.push(self.snapshot(None)?);
        for sigma in &offsets[1..] {
            let mut qs = q.to_vec();
            for (members, s) in groups.iter().zip(sigma) {
                for &j in members {
                    qs[j] += h * s;
                }
            }
            self.new_shape(&qs)?;
            values.push(self.snapshot(None)?);
        }
        let shapes = ShapeInterpolant::new(q, groups, h, self.opts.shape_tolerance, &values);
        let center = values.swap_remove(0);
        self.interpolant = Some(Interpolant {
            shapes,
            cost: offsets.len() - 1,
            served: 0,
        });
        self.interpolated = Some(Interpolated::new(q, center, None));
        self.generation += 1;
        self.stats.interpolants += 1;
        Ok(())
    }

    /// The current exact shape's values for interpolation: with `morph`,
    /// the six rigid units and the morphing onset of the joint rates
    /// `morph`; without, a full set of 6 + nj (made if the shape has none).
    fn snapshot(&mut self, morph: Option<&[f64]>) -> CoreResult<Vec<f64>> {
        let nj = self.model.n_joints();
        let Some(shape) = self.shape.as_mut() else {
            return Ok(Vec::new());
        };
        if !shape.basis.as_ref().is_some_and(|(_, m)| m.as_deref() == morph) {
            let k = 6 + morph.map_or(nj, |_| 1);
            let (uc, uf) = units(shape, morph, k);
            let basis = shape.solver.basis(&uc, &uf, k)?;
            shape.basis = Some((basis, morph.map(<[f64]>::to_vec)));
            self.stats.bases += 1;
        }
        let Some((basis, _)) = &shape.basis else {
            return Ok(Vec::new());
        };
        Ok(snapshot(shape.solver.lattice(), basis))
    }

    /// Pose the panels at `q` and make their lattice the current shape.
    fn new_shape(&mut self, q: &[f64]) -> CoreResult<()> {
        self.generation += 1;
        let p = &*self.panels;
        let nj = self.model.n_joints();
        self.model.poses_into(q, &mut self.poses)?;
        let n = p.strips.len();
        let mut corners = vec![0.0; 12 * n];
        for i in 0..n {
            let b = p.body[i];
            let (r, t) = (&self.poses.rot[b], self.poses.trans[b]);
            for k in 0..4 {
                let o = 12 * i + 3 * k;
                let x0 = [p.corners0[o], p.corners0[o + 1], p.corners0[o + 2]];
                let x = add(mat_vec(r, x0), t);
                corners[o..o + 3].copy_from_slice(&x);
            }
        }
        let lattice = p.lattice(&corners)?;
        // A shape that is its own mirror image is solved as two half systems
        // (vlm::mirror); the from-scratch baseline always solves the whole.
        let mirror = match &self.mirror {
            Some(m) if self.opts.reuse && m.holds(&lattice, MIRROR_TOLERANCE) => Some(Arc::clone(m)),
            _ => None,
        };
        if mirror.is_some() {
            self.stats.mirrored += 1;
        }
        let prev = self
            .shape
            .take()
            .filter(|s| s.solver.mirror().is_some() == mirror.is_some());
        let solver = match (prev, mirror) {
            (Some(prev), _) if self.opts.reuse && stale(&prev) => {
                // The borrowed factors have stopped paying: factor this shape.
                self.stats.refactored += 1;
                self.stats.factorizations += 1;
                prev.solver.rebuild(lattice)?
            }
            (Some(prev), _) if self.opts.reuse => {
                if refactored(&prev) {
                    self.stats.refactored += 1;
                }
                self.stats.refits += 1;
                prev.solver.refit(lattice)?
            }
            (Some(prev), _) => {
                self.stats.factorizations += 1;
                prev.solver.rebuild(lattice)?
            }
            (None, Some(m)) => {
                self.stats.factorizations += 1;
                SteadySolver::new_mirrored(lattice, m)?
            }
            (None, None) => {
                self.stats.factorizations += 1;
                SteadySolver::new(lattice)?
            }
        };
        let jacobians = |pts: &[Vec<f64>; 3]| -> Vec<V3> {
            let mut out = vec![[0.0; 3]; n * nj];
            for i in 0..n {
                let x = [pts[0][i], pts[1][i], pts[2][i]];
                for &j in self.model.path(p.body[i]) {
                    out[i * nj + j] = self.model.joint_jacobian(&self.poses, j, x);
                }
            }
            out
        };
        let lat = solver.lattice();
        let jac_c = jacobians(&lat.collocation);
        let jac_f = jacobians(&lat.force_point);
        self.shape = Some(Shape {
            q: q.to_vec(),
            solver,
            jac_c,
            jac_f,
            basis: None,
            uses: 0,
            tensor: None,
        });
        Ok(())
    }
}

/// The values of a shape that the evaluations need, in one vector for
/// interpolation: the unit circulations (`n x k`, column-major), the unit
/// local velocities at the force points (`k` blocks of `n x 3`), the bound
/// legs and the force points (`n x 3` each).
fn snapshot(lat: &Lattice, basis: &OnsetBasis) -> Vec<f64> {
    let n = lat.len();
    let mut out = Vec::with_capacity(4 * n * basis.len() + 6 * n);
    out.extend_from_slice(basis.circulations());
    out.extend_from_slice(basis.velocities());
    for i in 0..n {
        for d in 0..3 {
            out.push(lat.bound_b[d][i] - lat.bound_a[d][i]);
        }
    }
    for i in 0..n {
        for d in 0..3 {
            out.push(lat.force_point[d][i]);
        }
    }
    out
}

/// The four parts of a [`snapshot`] of `n` panels and `k` units: unit
/// circulations, unit velocities, bound legs, force points.
fn snapshot_parts(values: &[f64], n: usize, k: usize) -> [&[f64]; 4] {
    let (gamma, rest) = values.split_at(n * k);
    let (velocity, rest) = rest.split_at(3 * n * k);
    let (bound, force_point) = rest.split_at(3 * n);
    [gamma, velocity, bound, force_point]
}

/// The onset `sum_u coefficients[u] * unit_u` on the `n` panels of a
/// [`snapshot`]: circulations, local velocities and Kutta-Joukowski forces
/// into `out`, and their loads about O.
fn superpose(values: &[f64], n: usize, coefficients: &[f64], density: f64, out: &mut Solution) -> Loads {
    let [gamma, velocity, bound, force_point] = snapshot_parts(values, n, coefficients.len());
    superpose_units(gamma, velocity, n, coefficients, out);
    out.force.clear();
    out.force.resize(3 * n, 0.0);
    let mut loads = Loads::default();
    for i in 0..n {
        let v = [
            out.velocity[3 * i],
            out.velocity[3 * i + 1],
            out.velocity[3 * i + 2],
        ];
        let l = [bound[3 * i], bound[3 * i + 1], bound[3 * i + 2]];
        let f = scale(density * out.gamma[i], cross(v, l));
        out.force[3 * i..3 * i + 3].copy_from_slice(&f);
        let xf = [force_point[3 * i], force_point[3 * i + 1], force_point[3 * i + 2]];
        loads.force = add(loads.force, f);
        loads.moment = add(loads.moment, cross(xf, f));
    }
    loads
}
