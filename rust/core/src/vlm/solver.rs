//! Influence matrices, the factor-once steady solver, and panel forces.

use super::kernels::{horseshoe, horseshoe_chord, horseshoe_cored};
use super::lattice::Lattice;
use super::linear::MixedLu;
use super::mirror::{Mirror, MirrorSystem};
use crate::error::{check_finite, check_len, check_points, CoreError, CoreResult};
use faer::{Accum, MatMut, MatRef, Par};
use rayon::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use std::sync::OnceLock;

/// Below this many panels dense kernels run on one thread (measured on the
/// 2-core development machine: a threaded LU is slower than a sequential one
/// at 800 panels; see benches/README.md).
const PARALLEL_MIN_PANELS: usize = 2000;

/// Tasks of a matrix-free sum of induced velocities.
const SUM_TASKS: usize = 16;

fn par_for(n: usize) -> Par {
    if n >= PARALLEL_MIN_PANELS {
        Par::rayon(0)
    } else {
        Par::Seq
    }
}

/// The components of a lattice's own points (None: one component).
fn own_components(lat: &Lattice) -> Option<&[u32]> {
    (!lat.component.is_empty()).then_some(&lat.component[..])
}

/// The components of the lattice's points `rows` (None: one component).
fn row_components(lat: &Lattice, rows: &[usize]) -> Option<Vec<u32>> {
    (!lat.component.is_empty()).then(|| rows.iter().map(|&i| lat.component[i]).collect())
}

/// Write the velocity that unit-circulation horseshoe `j` of `lattice`
/// induces at each point `(px[i], py[i], pz[i])` into `vx, vy, vz`; points
/// whose component `targets[i]` is not the horseshoe's see it through its
/// finite core (None: every point in the horseshoe's component).
#[inline(always)]
fn horseshoe_column(
    lat: &Lattice,
    j: usize,
    p: [&[f64]; 3],
    targets: Option<&[u32]>,
    vx: &mut [f64],
    vy: &mut [f64],
    vz: &mut [f64],
) {
    let (a, b) = kernel_leg(lat, j);
    let d = lat.trailing;
    let core = lat.core[j];
    let s = lat.stretch;
    let (px, py, pz) = (p[0], p[1], p[2]);
    let m = vx
        .len()
        .min(vy.len())
        .min(vz.len())
        .min(px.len())
        .min(py.len())
        .min(pz.len());
    if lat.has_chord_legs(j) {
        let (ea, eb) = kernel_edges(lat, j);
        for i in 0..m {
            let v = horseshoe_chord([s * px[i], py[i], pz[i]], ea, a, b, eb, d, core);
            vx[i] = s * v[0];
            vy[i] = v[1];
            vz[i] = v[2];
        }
    } else if s == 1.0 {
        // incompressible: the kernel as it is (the hot loop)
        for i in 0..m {
            let v = horseshoe([px[i], py[i], pz[i]], a, b, d, core);
            vx[i] = v[0];
            vy[i] = v[1];
            vz[i] = v[2];
        }
    } else {
        for i in 0..m {
            let v = horseshoe([s * px[i], py[i], pz[i]], a, b, d, core);
            vx[i] = s * v[0];
            vy[i] = v[1];
            vz[i] = v[2];
        }
    }
    if let Some(tc) = targets.filter(|_| !lat.component.is_empty()) {
        let (cj, rc) = (lat.component[j], lat.component_core[j]);
        for i in 0..m.min(tc.len()) {
            if tc[i] != cj {
                let v = horseshoe_cored([s * px[i], py[i], pz[i]], a, b, d, rc);
                vx[i] = s * v[0];
                vy[i] = v[1];
                vz[i] = v[2];
            }
        }
    }
}

/// Horseshoe `j`'s bound leg as the kernels see it: x stretched by
/// `1/beta` under the Prandtl-Glauert rule ([`Lattice::with_mach`]).
#[inline(always)]
fn kernel_leg(lat: &Lattice, j: usize) -> ([f64; 3], [f64; 3]) {
    let s = lat.stretch;
    (
        [s * lat.bound_a[0][j], lat.bound_a[1][j], lat.bound_a[2][j]],
        [s * lat.bound_b[0][j], lat.bound_b[1][j], lat.bound_b[2][j]],
    )
}

/// Horseshoe `j`'s chord-leg ends (its strip's trailing-edge corners) as the
/// kernels see them ([`Lattice::with_chord_legs`], x stretched as in
/// [`kernel_leg`]).
#[inline(always)]
fn kernel_edges(lat: &Lattice, j: usize) -> ([f64; 3], [f64; 3]) {
    let s = lat.stretch;
    (
        [s * lat.edge_a[0][j], lat.edge_a[1][j], lat.edge_a[2][j]],
        [s * lat.edge_b[0][j], lat.edge_b[1][j], lat.edge_b[2][j]],
    )
}

/// The lattice's collocation points and normals, structure of arrays.
fn collocation(lat: &Lattice) -> ([&[f64]; 3], [&[f64]; 3]) {
    (
        [
            &lat.collocation[0][..],
            &lat.collocation[1][..],
            &lat.collocation[2][..],
        ],
        [&lat.normal[0][..], &lat.normal[1][..], &lat.normal[2][..]],
    )
}

/// The normal wash of horseshoe `j` at points `p` along normals `nrm`
/// (structure of arrays) into `col`: a column of the normal-wash matrix;
/// points of other components than the horseshoe's (`targets`) see it
/// through its finite core.
#[inline(always)]
fn normalwash_column(
    lat: &Lattice,
    j: usize,
    p: [&[f64]; 3],
    nrm: [&[f64]; 3],
    targets: Option<&[u32]>,
    col: &mut [f64],
) {
    let (a, b) = kernel_leg(lat, j);
    let (d, core, s) = (lat.trailing, lat.core[j], lat.stretch);
    if lat.has_chord_legs(j) {
        let (ea, eb) = kernel_edges(lat, j);
        let m = col.len().min(p[0].len()).min(p[1].len()).min(p[2].len());
        let m = m.min(nrm[0].len()).min(nrm[1].len()).min(nrm[2].len());
        for i in 0..m {
            let v = horseshoe_chord([s * p[0][i], p[1][i], p[2][i]], ea, a, b, eb, d, core);
            col[i] = s * v[0] * nrm[0][i] + v[1] * nrm[1][i] + v[2] * nrm[2][i];
        }
        return; // one component (Lattice::with_chord_legs)
    }
    crate::simd::dispatch(
        #[inline(always)]
        || {
            // the bounds inside the closure, so that the loops vectorize
            let m = col.len().min(p[0].len()).min(p[1].len()).min(p[2].len());
            let m = m.min(nrm[0].len()).min(nrm[1].len()).min(nrm[2].len());
            if s == 1.0 {
                // incompressible: the kernel as it is (the hot loop)
                for i in 0..m {
                    let v = horseshoe([p[0][i], p[1][i], p[2][i]], a, b, d, core);
                    col[i] = v[0] * nrm[0][i] + v[1] * nrm[1][i] + v[2] * nrm[2][i];
                }
            } else {
                for i in 0..m {
                    let v = horseshoe([s * p[0][i], p[1][i], p[2][i]], a, b, d, core);
                    col[i] = s * v[0] * nrm[0][i] + v[1] * nrm[1][i] + v[2] * nrm[2][i];
                }
            }
        },
    );
    let m = col.len().min(p[0].len()).min(p[1].len()).min(p[2].len());
    let m = m.min(nrm[0].len()).min(nrm[1].len()).min(nrm[2].len());
    if let Some(tc) = targets.filter(|_| !lat.component.is_empty()) {
        let (cj, rc) = (lat.component[j], lat.component_core[j]);
        for i in 0..m.min(tc.len()) {
            if tc[i] != cj {
                let v = horseshoe_cored([s * p[0][i], p[1][i], p[2][i]], a, b, d, rc);
                col[i] = s * v[0] * nrm[0][i] + v[1] * nrm[1][i] + v[2] * nrm[2][i];
            }
        }
    }
}

/// Rows of column `j` that are a strip's zero-sum equation (a strip that
/// sheds no wake, [`Lattice::with_no_wake`]): 1 for the panels of that
/// strip, 0 elsewhere. `rows`: the panels of the column's rows (None: all,
/// in order).
fn sum_rows_of_column(lat: &Lattice, j: usize, rows: Option<&[usize]>, col: &mut [f64]) {
    if lat.sum_row.is_empty() {
        return;
    }
    let sj = lat.strip[j];
    let m = col.len();
    let value = |i: usize| if lat.strip[i] == sj { 1.0 } else { 0.0 };
    match rows {
        None => {
            for i in 0..lat.len().min(m) {
                if lat.sum_row[i] {
                    col[i] = value(i);
                }
            }
        }
        Some(rows) => {
            for (r, &i) in rows.iter().enumerate().take(m) {
                if lat.sum_row[i] {
                    col[r] = value(i);
                }
            }
        }
    }
}

/// The normal-wash influence matrix, column-major `n x n`: entry `(i, j)` is
/// the velocity that unit circulation on horseshoe `j` induces at collocation
/// point `i`, along normal `i`.
pub fn assemble_normalwash(lat: &Lattice, out: &mut [f64]) {
    let n = lat.len();
    let (p, nrm) = collocation(lat);
    out[..n * n].par_chunks_mut(n).enumerate().for_each(|(j, col)| {
        normalwash_column(lat, j, p, nrm, own_components(lat), col);
        sum_rows_of_column(lat, j, None, col);
    });
}

/// Columns `cols` of the normal-wash matrix into `out` (column-major, `n`
/// rows) and their f32 roundings into `out32`, for
/// [`MixedLu::assemble`].
fn assemble_normalwash_columns(
    lat: &Lattice,
    cols: std::ops::Range<usize>,
    out: &mut [f64],
    out32: &mut [f32],
) {
    let n = lat.len();
    let (p, nrm) = collocation(lat);
    out.par_chunks_mut(n)
        .zip(out32.par_chunks_mut(n))
        .zip(cols)
        .for_each(|((col, col32), j)| {
            normalwash_column(lat, j, p, nrm, own_components(lat), col);
            sum_rows_of_column(lat, j, None, col);
            for (s, v) in col32.iter_mut().zip(col.iter()) {
                *s = *v as f32;
            }
        });
}

/// Rows `rows` of the normal-wash matrix, column-major `m x n` (m =
/// `rows.len()`): the normal wash at those panels' collocation points of
/// every horseshoe (the half a mirror-symmetric lattice needs).
pub fn assemble_normalwash_rows(lat: &Lattice, rows: &[usize], out: &mut [f64]) {
    let n = lat.len();
    let m = rows.len();
    let pick = |soa: &[Vec<f64>; 3]| -> [Vec<f64>; 3] {
        [0, 1, 2].map(|c| rows.iter().map(|&i| soa[c][i]).collect())
    };
    let (pv, nv) = (pick(&lat.collocation), pick(&lat.normal));
    // slices, not the vectors, in the hot loop: it vectorizes only on those
    let p = [&pv[0][..], &pv[1][..], &pv[2][..]];
    let nrm = [&nv[0][..], &nv[1][..], &nv[2][..]];
    let targets = row_components(lat, rows);
    // Several columns per task: the columns of half a lattice are short.
    const COLUMNS: usize = 8;
    out[..m * n]
        .par_chunks_mut(m * COLUMNS)
        .enumerate()
        .for_each(|(t, cols)| {
            for (c, col) in cols.chunks_mut(m).enumerate() {
                normalwash_column(lat, t * COLUMNS + c, p, nrm, targets.as_deref(), col);
                sum_rows_of_column(lat, t * COLUMNS + c, Some(rows), col);
            }
        });
}

/// The velocity influence matrix at `points` (structure of arrays), column-major
/// `3m x n`: rows `0..m` hold the x components, `m..2m` y, `2m..3m` z, of the
/// velocity that unit circulation on horseshoe `j` induces at point `i`
/// (of component `targets[i]`; None: the horseshoes' own, see
/// [`Lattice::with_components`]).
pub fn assemble_velocity(lat: &Lattice, points: [&[f64]; 3], targets: Option<&[u32]>, out: &mut [f64]) {
    let n = lat.len();
    let m = points[0].len();
    out[..3 * m * n]
        .par_chunks_mut(3 * m)
        .enumerate()
        .for_each(|(j, col)| {
            let (vx, rest) = col.split_at_mut(m);
            let (vy, vz) = rest.split_at_mut(m);
            crate::simd::dispatch(
                #[inline(always)]
                || horseshoe_column(lat, j, points, targets, vx, vy, vz),
            )
        });
}

/// The lattice's force points, structure of arrays.
fn force_points(lat: &Lattice) -> [&[f64]; 3] {
    [
        &lat.force_point[0][..],
        &lat.force_point[1][..],
        &lat.force_point[2][..],
    ]
}

/// Velocity induced at `points` (`m x 3`, row-major) by the lattice carrying
/// circulations `gamma`, summed without forming a matrix.
pub fn induced_velocity(lat: &Lattice, points: &[f64], gamma: &[f64]) -> CoreResult<Vec<f64>> {
    induced_velocity_in(lat, points, None, gamma)
}

/// [`induced_velocity`] at points of components `targets` (one per point;
/// None: the horseshoes' own): the points of a component see the others'
/// horseshoes through their finite cores ([`Lattice::with_components`]),
/// as the lattice's own collocation and force points do.
pub fn induced_velocity_in(
    lat: &Lattice,
    points: &[f64],
    targets: Option<&[u32]>,
    gamma: &[f64],
) -> CoreResult<Vec<f64>> {
    let n = lat.len();
    check_len("gamma", gamma, n, 1)?;
    check_points("points", points)?;
    check_finite("gamma", gamma)?;
    let m = points.len() / 3;
    if let Some(t) = targets {
        if t.len() != m {
            return Err(CoreError::Shape {
                name: "components",
                expected: format!("{m} entries (one per point)"),
                got: format!("{} entries", t.len()),
            });
        }
    }
    let targets = targets.filter(|_| !lat.component.is_empty());
    let soa: [Vec<f64>; 3] = [0, 1, 2].map(|k| points.chunks(3).map(|p| p[k]).collect());
    let mut blocks = vec![0.0; 3 * m];
    induced_velocity_multi(lat, [&soa[0], &soa[1], &soa[2]], targets, gamma, 1, &mut blocks);
    Ok((0..m)
        .flat_map(|i| [blocks[i], blocks[m + i], blocks[2 * m + i]])
        .collect())
}

/// Velocity induced at `points` (structure of arrays, m points) by the
/// lattice carrying `k` circulation distributions `gamma` (`n x k`,
/// column-major), written to `out` (`3m x k`, column-major; each column holds
/// the x, then y, then z components). Summed without forming a matrix: one
/// kernel evaluation per (point, horseshoe) pair serves all `k` columns.
/// `targets`: the points' components (None: the horseshoes' own, see
/// [`Lattice::with_components`]).
pub fn induced_velocity_multi(
    lat: &Lattice,
    points: [&[f64]; 3],
    targets: Option<&[u32]>,
    gamma: &[f64],
    k: usize,
    out: &mut [f64],
) {
    let n = lat.len();
    let m = points[0].len();
    if n == 0 || m == 0 || k == 0 {
        out[..3 * m * k].iter_mut().for_each(|v| *v = 0.0);
        return;
    }
    // Each task owns a range of horseshoes and sweeps all the points for
    // each (long vectorized columns, as the assembly), adding into its own
    // accumulators; the tasks' sums are added in a fixed order. Their number
    // is fixed too, so the sums do not depend on the thread count (a sweep's
    // cases give the same numbers on one worker or several).
    let tasks = SUM_TASKS;
    let per = n.div_ceil(tasks).max(1);
    let partials: Vec<Vec<f64>> = (0..n.div_ceil(per))
        .into_par_iter()
        .map(|b| {
            let (lo, hi) = (b * per, ((b + 1) * per).min(n));
            let mut acc = vec![0.0f64; 3 * m * k];
            let mut v = vec![0.0f64; 3 * m];
            crate::simd::dispatch(
                #[inline(always)]
                || {
                    for j in lo..hi {
                        let (vx, rest) = v.split_at_mut(m);
                        let (vy, vz) = rest.split_at_mut(m);
                        horseshoe_column(lat, j, points, targets, vx, vy, vz);
                        for c in 0..k {
                            let g = gamma[c * n + j];
                            if g == 0.0 {
                                continue;
                            }
                            let a = &mut acc[3 * c * m..3 * (c + 1) * m];
                            for (ai, vi) in a.iter_mut().zip(v.iter()) {
                                *ai += g * vi;
                            }
                        }
                    }
                },
            );
            acc
        })
        .collect();
    let total = &mut out[..3 * m * k];
    total.copy_from_slice(&partials[0]);
    for p in &partials[1..] {
        for (t, x) in total.iter_mut().zip(p) {
            *t += x;
        }
    }
}

/// Circulations and forces of one solve.
#[derive(Debug, Clone, Default)]
pub struct Solution {
    /// Circulation of each horseshoe, m^2/s.
    pub gamma: Vec<f64>,
    /// Force on each panel's bound leg, `n x 3` row-major, N, body axes.
    pub force: Vec<f64>,
    /// Local air velocity at each force point (onset plus induced),
    /// `n x 3`, m/s, body axes.
    pub velocity: Vec<f64>,
}

/// A lattice with its influence matrix factored once: each new onset costs
/// two triangular solves and one matrix-vector product.
#[derive(Debug)]
pub struct SteadySolver {
    lattice: Lattice,
    /// The normal-wash system and its mixed-precision factorization: the
    /// whole matrix, or the two half systems of a mirror-symmetric lattice.
    system: System,
    /// Velocity influence at the force points, column-major `3n x n`:
    /// assembled by [`Self::new`] (beside the factorization, for lattices
    /// solved many times); a refitted or rebuilt lattice has none and sums
    /// its induced velocities without a matrix (one kernel evaluation per
    /// pair for all columns at once, the cost of assembling it).
    wash_force: Option<Vec<f64>>,
    /// Solutions for the six unit rigid-body motions, made on the second
    /// rigid solve (a single analysis is cheaper solved directly).
    rigid: OnceLock<RigidBasis>,
    rigid_calls: AtomicUsize,
}

#[derive(Debug)]
enum System {
    Full(MixedLu),
    Mirror(MirrorSystem),
}

impl System {
    fn solve_in_place(&self, rhs: &mut [f64], k: usize) {
        match self {
            System::Full(lu) => lu.solve_in_place(rhs, k),
            System::Mirror(m) => m.solve_in_place(rhs, k),
        }
    }
}

/// Circulations and induced velocities at the force points for the six unit
/// rigid-body motions (V_f = e_k, then omega = e_k), each column-major with
/// one column per motion: the system is linear in (V_f, omega), so any rigid
/// onset is their superposition.
#[derive(Debug, Clone)]
struct RigidBasis {
    /// `n x 6` circulations.
    gamma: Vec<f64>,
    /// `3n x 6` induced velocities at the force points (x block, y, z).
    induced: Vec<f64>,
}

/// Unit solutions for superposition ([`SteadySolver::basis`]): per unit,
/// the circulations and the local velocity (onset plus induced) at the
/// force points; both are linear in the onset.
#[derive(Debug, Clone)]
pub struct OnsetBasis {
    n: usize,
    k: usize,
    /// `n x k` column-major circulations.
    gamma: Vec<f64>,
    /// `k` blocks of `n x 3` local velocities.
    velocity: Vec<f64>,
}

impl OnsetBasis {
    /// Number of unit onsets.
    pub fn len(&self) -> usize {
        self.k
    }

    /// Whether the basis has no units.
    pub fn is_empty(&self) -> bool {
        self.k == 0
    }

    /// The unit circulations, `n x k` column-major, m^2/s per unit.
    pub fn circulations(&self) -> &[f64] {
        &self.gamma
    }

    /// The unit local velocities at the force points (onset plus induced),
    /// `k` blocks of `n x 3`, m/s per unit.
    pub fn velocities(&self) -> &[f64] {
        &self.velocity
    }
}

impl SteadySolver {
    /// Assemble and factor. Fails if the system is singular.
    ///
    /// The mixed-precision factorization of the normal-wash matrix overlaps
    /// its assembly ([`MixedLu::assemble`]: from 600 panels, the left
    /// columns factored while the right ones are assembled), and the rest
    /// of the factorization overlaps the assembly of the velocity influence
    /// at the force points.
    pub fn new(lattice: Lattice) -> CoreResult<Self> {
        let n = lattice.len();
        let (system, wash_force) = MixedLu::assemble(
            n,
            |cols, a, s| assemble_normalwash_columns(&lattice, cols, a, s),
            || {
                let mut w = vec![0.0; 3 * n * n];
                assemble_velocity(&lattice, force_points(&lattice), own_components(&lattice), &mut w);
                w
            },
        );
        Ok(Self {
            lattice,
            system: System::Full(system?),
            wash_force: Some(wash_force),
            rigid: OnceLock::new(),
            rigid_calls: AtomicUsize::new(0),
        })
    }

    /// The lattice of a nearby shape (the same panels, moved a little), with
    /// this solver's factorization as the preconditioner of its solves
    /// ([`MixedLu::refit`]): both influence matrices are assembled anew into
    /// this solver's storage, the factorization is borrowed, and the new
    /// matrix is factored only if the refinement with the borrowed factors
    /// stops converging fast. Results are the new lattice's to f64 round-off
    /// either way.
    pub fn refit(self, lattice: Lattice) -> CoreResult<Self> {
        self.check_same_size(&lattice)?;
        let system = match self.system {
            System::Full(lu) => {
                let (mut a, factors) = lu.into_parts();
                assemble_normalwash(&lattice, &mut a);
                System::Full(MixedLu::refit(a, factors)?)
            }
            System::Mirror(mut m) => {
                let mut half = m.take_half();
                half_rows(&lattice, &m.mirror, &mut half)?;
                System::Mirror(m.refit(half)?)
            }
        };
        Ok(Self::with_system(lattice, system))
    }

    /// [`Self::new`] for a lattice of the same size, assembled and factored
    /// from scratch into this solver's storage (no page faults on fresh
    /// memory: the from-scratch baseline at the cost of its arithmetic); a
    /// mirrored solver stays mirrored.
    pub fn rebuild(self, lattice: Lattice) -> CoreResult<Self> {
        self.check_same_size(&lattice)?;
        let n = lattice.len();
        let system = match self.system {
            System::Full(lu) => {
                let (a, buf) = lu.into_buffers();
                let fill =
                    |cols, a: &mut [f64], s: &mut [f32]| assemble_normalwash_columns(&lattice, cols, a, s);
                let (lu, ()) = MixedLu::assemble_in(n, a, buf, fill, || ());
                System::Full(lu?)
            }
            System::Mirror(mut m) => {
                let mut half = m.take_half();
                half_rows(&lattice, &m.mirror, &mut half)?;
                System::Mirror(m.rebuild(half)?)
            }
        };
        Ok(Self::with_system(lattice, system))
    }

    /// Assemble and factor a mirror-symmetric lattice as its two half
    /// systems (`vlm::mirror`): half the assembly, a quarter of the
    /// factorization, the same solutions to round-off. Fails if the lattice
    /// is not `mirror`'s image of itself.
    pub fn new_mirrored(lattice: Lattice, mirror: Arc<Mirror>) -> CoreResult<Self> {
        let mut half = Vec::new();
        half_rows(&lattice, &mirror, &mut half)?;
        let system = System::Mirror(MirrorSystem::new(mirror, half)?);
        Ok(Self::with_system(lattice, system))
    }

    fn with_system(lattice: Lattice, system: System) -> Self {
        Self {
            lattice,
            system,
            wash_force: None,
            rigid: OnceLock::new(),
            rigid_calls: AtomicUsize::new(0),
        }
    }

    /// The mirror pairing this solver exploits, if any.
    pub fn mirror(&self) -> Option<&Arc<Mirror>> {
        match &self.system {
            System::Mirror(m) => Some(&m.mirror),
            System::Full(_) => None,
        }
    }

    /// Whether this solver was made by [`Self::refit`] (its factors, or
    /// some of them, borrowed).
    pub fn is_refit(&self) -> bool {
        match &self.system {
            System::Full(lu) => lu.is_refit(),
            System::Mirror(m) => m.is_refit(),
        }
    }

    /// Whether every solve so far was carried by borrowed factors.
    pub fn borrows_factors(&self) -> bool {
        match &self.system {
            System::Full(lu) => lu.borrows_factors(),
            System::Mirror(m) => m.borrows_factors(),
        }
    }

    /// Refinement steps of the last solve (the larger half's, mirrored).
    pub fn last_refinements(&self) -> usize {
        match &self.system {
            System::Full(lu) => lu.last_refinements(),
            System::Mirror(m) => m.last_refinements(),
        }
    }

    fn check_same_size(&self, lattice: &Lattice) -> CoreResult<()> {
        let n = lattice.len();
        if n != self.lattice.len() {
            return Err(CoreError::Shape {
                name: "lattice",
                expected: format!("{} panels (the lattice it replaces)", self.lattice.len()),
                got: format!("{n} panels"),
            });
        }
        Ok(())
    }

    /// Velocity induced at the force points by `k` circulation columns
    /// (`n x k`), as `3n x k` (x, y, z blocks per column): one product with
    /// the velocity influence matrix.
    fn induced_at_force_points(&self, gamma: &[f64], k: usize) -> Vec<f64> {
        let n = self.lattice.len();
        let mut induced = vec![0.0; 3 * n * k];
        if let Some(w) = &self.wash_force {
            faer::linalg::matmul::matmul(
                MatMut::from_column_major_slice_mut(&mut induced, 3 * n, k),
                Accum::Replace,
                MatRef::from_column_major_slice(w, 3 * n, n),
                MatRef::from_column_major_slice(gamma, n, k),
                1.0,
                par_for(n),
            );
        } else if let System::Mirror(m) = &self.system {
            mirrored_induced(&self.lattice, &m.mirror, gamma, k, &mut induced);
        } else {
            let lat = &self.lattice;
            induced_velocity_multi(
                lat,
                force_points(lat),
                own_components(lat),
                gamma,
                k,
                &mut induced,
            );
        }
        induced
    }

    /// Solve the normal-wash system for `k` right-hand sides in place; the
    /// zero-sum rows of strips that shed no wake have no onset.
    fn solve_rows(&self, rhs: &mut [f64], k: usize) {
        let n = self.lattice.len();
        for (i, _) in self.lattice.sum_row.iter().enumerate().filter(|(_, &s)| s) {
            for c in 0..k {
                if let Some(v) = rhs.get_mut(c * n + i) {
                    *v = 0.0;
                }
            }
        }
        self.system.solve_in_place(rhs, k);
    }

    /// The lattice solved.
    pub fn lattice(&self) -> &Lattice {
        &self.lattice
    }

    /// Ratio of the smallest to the largest pivot magnitude of the LU
    /// factorization (a cheap conditioning indicator, 1 for the identity).
    pub fn pivot_ratio(&self) -> f64 {
        match &self.system {
            System::Full(lu) => lu.pivot_ratio(),
            System::Mirror(m) => m.pivot_ratio(),
        }
    }

    /// The normal-wash influence matrix, column-major `n x n` (None for a
    /// mirrored solver, which holds only its two halves).
    pub fn normalwash(&self) -> Option<&[f64]> {
        match &self.system {
            System::Full(lu) => Some(lu.matrix()),
            System::Mirror(_) => None,
        }
    }

    /// Solve for an onset flow and evaluate the panel forces.
    ///
    /// * `onset_collocation`, `onset_force`: `n x 3` air velocity relative to
    ///   each collocation point and each force point, m/s, body axes
    ///   (docs/physics.md section 5: `-(V_f + omega x x_i + xdot_i) + wind`).
    /// * `density`: air density, kg/m^3.
    pub fn solve(
        &self,
        onset_collocation: &[f64],
        onset_force: &[f64],
        density: f64,
    ) -> CoreResult<Solution> {
        let mut out = Solution::default();
        self.solve_into(onset_collocation, onset_force, density, &mut out)?;
        Ok(out)
    }

    /// [`Self::solve`] into a reused [`Solution`].
    pub fn solve_into(
        &self,
        onset_collocation: &[f64],
        onset_force: &[f64],
        density: f64,
        out: &mut Solution,
    ) -> CoreResult<()> {
        let n = self.lattice.len();
        check_len("onset_collocation", onset_collocation, n, 3)?;
        check_len("onset_force", onset_force, n, 3)?;
        check_finite("onset_collocation", onset_collocation)?;
        check_finite("onset_force", onset_force)?;
        check_density(density)?;
        let lat = &self.lattice;
        out.gamma.resize(n, 0.0);
        for i in 0..n {
            let u = &onset_collocation[3 * i..3 * i + 3];
            out.gamma[i] = -(u[0] * lat.normal[0][i] + u[1] * lat.normal[1][i] + u[2] * lat.normal[2][i]);
        }
        self.solve_gamma_in_place(&mut out.gamma);
        let induced = self.induced_at_force_points(&out.gamma, 1);
        self.panel_forces(onset_force, &induced, density, out);
        Ok(())
    }

    /// Kutta-Joukowski forces on the bound legs from the onset and induced
    /// velocities at the force points (`induced` in x, y, z blocks of n).
    fn panel_forces(&self, onset_force: &[f64], induced: &[f64], density: f64, out: &mut Solution) {
        let n = self.lattice.len();
        out.velocity.resize(3 * n, 0.0);
        for i in 0..n {
            out.velocity[3 * i] = onset_force[3 * i] + induced[i];
            out.velocity[3 * i + 1] = onset_force[3 * i + 1] + induced[n + i];
            out.velocity[3 * i + 2] = onset_force[3 * i + 2] + induced[2 * n + i];
        }
        self.kutta_joukowski(density, out);
    }

    /// Forces on the bound legs, `rho Gamma_i (V_local,i x l_i)`, from
    /// `out.gamma` and the local velocities `out.velocity`.
    fn kutta_joukowski(&self, density: f64, out: &mut Solution) {
        let lat = &self.lattice;
        let n = lat.len();
        out.force.resize(3 * n, 0.0);
        for i in 0..n {
            let v = [
                out.velocity[3 * i],
                out.velocity[3 * i + 1],
                out.velocity[3 * i + 2],
            ];
            let l = [
                lat.bound_b[0][i] - lat.bound_a[0][i],
                lat.bound_b[1][i] - lat.bound_a[1][i],
                lat.bound_b[2][i] - lat.bound_a[2][i],
            ];
            let g = density * out.gamma[i];
            out.force[3 * i] = g * (v[1] * l[2] - v[2] * l[1]);
            out.force[3 * i + 1] = g * (v[2] * l[0] - v[0] * l[2]);
            out.force[3 * i + 2] = g * (v[0] * l[1] - v[1] * l[0]);
        }
    }

    fn rigid_basis(&self) -> &RigidBasis {
        self.rigid.get_or_init(|| {
            let lat = &self.lattice;
            let n = lat.len();
            // Right-hand sides -(u . n) for u = -e_k and u = -(e_k x x_c).
            let mut gamma = vec![0.0; 6 * n];
            for i in 0..n {
                let nv = [lat.normal[0][i], lat.normal[1][i], lat.normal[2][i]];
                let x = [
                    lat.collocation[0][i],
                    lat.collocation[1][i],
                    lat.collocation[2][i],
                ];
                // (e_k x x) . n = e_k . (x x n)
                let xn = [
                    x[1] * nv[2] - x[2] * nv[1],
                    x[2] * nv[0] - x[0] * nv[2],
                    x[0] * nv[1] - x[1] * nv[0],
                ];
                for k in 0..3 {
                    gamma[k * n + i] = nv[k];
                    gamma[(3 + k) * n + i] = xn[k];
                }
            }
            self.solve_rows(&mut gamma, 6);
            let induced = self.induced_at_force_points(&gamma, 6);
            RigidBasis { gamma, induced }
        })
    }

    /// Solve for the rigid-body onset `-(V_f + omega x x)` (no wind, no
    /// morphing). The first call solves directly; later calls superpose the
    /// six unit solutions (made once, on the second call) and cost O(n),
    /// without touching the n x n system.
    ///
    /// `velocity_body`: V_f, m/s; `omega_body`: rad/s; body axes.
    pub fn solve_rigid(
        &self,
        velocity_body: [f64; 3],
        omega_body: [f64; 3],
        density: f64,
        out: &mut Solution,
    ) -> CoreResult<()> {
        check_finite("velocity_body", &velocity_body)?;
        check_finite("omega_body", &omega_body)?;
        check_density(density)?;
        let lat = &self.lattice;
        let n = lat.len();
        let (v, w) = (velocity_body, omega_body);
        let rigid_onset = |pts: &[Vec<f64>; 3]| -> Vec<f64> {
            let mut u = vec![0.0; 3 * n];
            for i in 0..n {
                let x = [pts[0][i], pts[1][i], pts[2][i]];
                u[3 * i] = -(v[0] + w[1] * x[2] - w[2] * x[1]);
                u[3 * i + 1] = -(v[1] + w[2] * x[0] - w[0] * x[2]);
                u[3 * i + 2] = -(v[2] + w[0] * x[1] - w[1] * x[0]);
            }
            u
        };
        let onset = rigid_onset(&lat.force_point);
        if self.rigid.get().is_none() && self.rigid_calls.fetch_add(1, Ordering::Relaxed) == 0 {
            return self.solve_into(&rigid_onset(&lat.collocation), &onset, density, out);
        }
        let basis = self.rigid_basis();
        let c = [
            velocity_body[0],
            velocity_body[1],
            velocity_body[2],
            omega_body[0],
            omega_body[1],
            omega_body[2],
        ];
        out.gamma.clear();
        out.gamma.resize(n, 0.0);
        let mut induced = vec![0.0; 3 * n];
        for (k, ck) in c.iter().enumerate() {
            for (g, b) in out.gamma.iter_mut().zip(&basis.gamma[k * n..(k + 1) * n]) {
                *g += ck * b;
            }
            for (v, b) in induced.iter_mut().zip(&basis.induced[k * 3 * n..(k + 1) * 3 * n]) {
                *v += ck * b;
            }
        }
        let mut onset = vec![0.0; 3 * n];
        let (v, w) = (velocity_body, omega_body);
        for i in 0..n {
            let x = [
                lat.force_point[0][i],
                lat.force_point[1][i],
                lat.force_point[2][i],
            ];
            onset[3 * i] = -(v[0] + w[1] * x[2] - w[2] * x[1]);
            onset[3 * i + 1] = -(v[1] + w[2] * x[0] - w[0] * x[2]);
            onset[3 * i + 2] = -(v[2] + w[0] * x[1] - w[1] * x[0]);
        }
        self.panel_forces(&onset, &induced, density, out);
        Ok(())
    }

    /// Solutions for `k` unit onsets, for superposition: `onset_collocation`
    /// and `onset_force` are `k` blocks of `n x 3` (unit after unit). Any
    /// onset that is a linear combination of them is then solved in O(n k)
    /// by [`Self::solve_basis`], without touching the n x n system (the
    /// six rigid-body motions and the morphing velocity of each joint, for a
    /// shape that stays put).
    pub fn basis(&self, onset_collocation: &[f64], onset_force: &[f64], k: usize) -> CoreResult<OnsetBasis> {
        let lat = &self.lattice;
        let n = lat.len();
        check_len("onset_collocation", onset_collocation, k * n, 3)?;
        check_len("onset_force", onset_force, k * n, 3)?;
        check_finite("onset_collocation", onset_collocation)?;
        check_finite("onset_force", onset_force)?;
        let mut gamma = vec![0.0; n * k];
        for u in 0..k {
            for i in 0..n {
                let o = &onset_collocation[(u * n + i) * 3..(u * n + i) * 3 + 3];
                gamma[u * n + i] =
                    -(o[0] * lat.normal[0][i] + o[1] * lat.normal[1][i] + o[2] * lat.normal[2][i]);
            }
        }
        self.solve_rows(&mut gamma, k);
        let induced = self.induced_at_force_points(&gamma, k);
        // local velocity per unit: onset + induced, stored n x 3 per unit
        let mut velocity = vec![0.0; 3 * n * k];
        for u in 0..k {
            for i in 0..n {
                for d in 0..3 {
                    velocity[(u * n + i) * 3 + d] =
                        onset_force[(u * n + i) * 3 + d] + induced[u * 3 * n + d * n + i];
                }
            }
        }
        Ok(OnsetBasis {
            n,
            k,
            gamma,
            velocity,
        })
    }

    /// Solve the onset `sum_u coefficients[u] * unit_u` of a basis made by
    /// [`Self::basis`] on this solver, and evaluate the panel forces.
    pub fn solve_basis(
        &self,
        basis: &OnsetBasis,
        coefficients: &[f64],
        density: f64,
        out: &mut Solution,
    ) -> CoreResult<()> {
        let n = self.lattice.len();
        if basis.n != n {
            return Err(CoreError::Shape {
                name: "basis",
                expected: format!("a basis of this lattice ({n} panels)"),
                got: format!("{} panels", basis.n),
            });
        }
        check_len("coefficients", coefficients, basis.k, 1)?;
        check_finite("coefficients", coefficients)?;
        check_density(density)?;
        superpose_units(&basis.gamma, &basis.velocity, n, coefficients, out);
        self.kutta_joukowski(density, out);
        Ok(())
    }

    /// Overwrite `rhs` (length n) with the solution of `A x = rhs`.
    pub fn solve_gamma_in_place(&self, rhs: &mut [f64]) {
        self.solve_rows(rhs, 1);
    }

    /// Overwrite the column-major `n x k` `rhs` with the solution of
    /// `A X = rhs` (k right-hand sides at once).
    pub fn solve_system_in_place(&self, rhs: &mut [f64], k: usize) -> CoreResult<()> {
        let n = self.lattice.len();
        check_len("rhs", rhs, n, k)?;
        check_finite("rhs", rhs)?;
        self.solve_rows(rhs, k);
        Ok(())
    }
}

/// `out.gamma` and `out.velocity` of the onset `sum_u coefficients[u] *
/// unit_u`, from unit circulations (`n x k` column-major) and unit local
/// velocities (`k` blocks of `n x 3`), as an [`OnsetBasis`] holds them.
pub(crate) fn superpose_units(
    gamma: &[f64],
    velocity: &[f64],
    n: usize,
    coefficients: &[f64],
    out: &mut Solution,
) {
    out.gamma.clear();
    out.gamma.resize(n, 0.0);
    out.velocity.clear();
    out.velocity.resize(3 * n, 0.0);
    for (u, &c) in coefficients.iter().enumerate() {
        if c == 0.0 {
            continue;
        }
        for (g, b) in out.gamma.iter_mut().zip(&gamma[u * n..(u + 1) * n]) {
            *g += c * b;
        }
        for (v, b) in out.velocity.iter_mut().zip(&velocity[u * 3 * n..(u + 1) * 3 * n]) {
            *v += c * b;
        }
    }
}

/// The representative rows of the normal-wash matrix of a lattice that must
/// be `mirror`'s image of itself.
fn half_rows(lattice: &Lattice, mirror: &Mirror, half: &mut Vec<f64>) -> CoreResult<()> {
    if !mirror.holds(lattice, MIRROR_TOLERANCE) {
        return Err(CoreError::InvalidArgument {
            name: "mirror",
            value: lattice.len() as f64,
            rule: "a mirrored solver needs a lattice that is its own mirror image (y -> -y)",
        });
    }
    half.resize(mirror.n_symmetric() * lattice.len(), 0.0);
    assemble_normalwash_rows(lattice, mirror.rows(), half);
    Ok(())
}

/// Relative tolerance of the mirror-symmetry checks: a few ulps of the
/// lattice's extent (a mirrored pose reproduces its image to round-off).
pub const MIRROR_TOLERANCE: f64 = 1e-13;

/// Induced velocities at the force points of a mirror-symmetric lattice
/// from the representative force points only. Each column splits into its
/// symmetric and antisymmetric parts `g = (Gamma + P Gamma) / 2`,
/// `h = (Gamma - P Gamma) / 2`; with `u(.) = sum_j W_ij (.)_j` at a
/// representative `i`, the velocity there is `u(g) + u(h)` and at its image
/// `M (u(g) - u(h))`. A part below 1e-14 of its column (the symmetric
/// motions V_x, V_z, omega_y and a symmetric morphing rate have no
/// antisymmetric part, the others no symmetric one) is not summed, so a set
/// of unit solutions costs one kernel evaluation per pair of half the
/// lattice and one accumulation per unit.
fn mirrored_induced(lat: &Lattice, mirror: &Mirror, gamma: &[f64], k: usize, out: &mut [f64]) {
    let n = lat.len();
    let rows = mirror.rows();
    let m = rows.len();
    let pts: [Vec<f64>; 3] = [0, 1, 2].map(|c| rows.iter().map(|&i| lat.force_point[c][i]).collect());
    // The parts summed: (column, sign of its image term, values).
    let mut parts: Vec<(usize, f64)> = Vec::with_capacity(2 * k);
    let mut g2: Vec<f64> = Vec::with_capacity(2 * k * n);
    for c in 0..k {
        let col = &gamma[c * n..(c + 1) * n];
        let scale = col.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        for sign in [1.0, -1.0] {
            let start = g2.len();
            g2.extend((0..n).map(|j| 0.5 * (col[j] + sign * col[mirror.image_of(j)])));
            let size = g2[start..].iter().fold(0.0f64, |a, x| a.max(x.abs()));
            if size > 1e-14 * scale {
                parts.push((c, sign));
            } else {
                g2.truncate(start);
            }
        }
    }
    let kk = parts.len();
    let mut half = vec![0.0; 3 * m * kk];
    let targets = row_components(lat, rows);
    induced_velocity_multi(
        lat,
        [&pts[0], &pts[1], &pts[2]],
        targets.as_deref(),
        &g2,
        kk,
        &mut half,
    );
    out[..3 * n * k].iter_mut().for_each(|v| *v = 0.0);
    for (u, &(c, sign)) in parts.iter().enumerate() {
        let part = &half[u * 3 * m..(u + 1) * 3 * m];
        let col = &mut out[c * 3 * n..(c + 1) * 3 * n];
        for (r, &i) in rows.iter().enumerate() {
            let p = mirror.image_of(i);
            for comp in 0..3 {
                let v = part[comp * m + r];
                let reflect = if comp == 1 { -1.0 } else { 1.0 };
                col[comp * n + i] += v;
                if p != i {
                    col[comp * n + p] += reflect * sign * v;
                }
            }
        }
    }
}

pub(crate) fn check_density(density: f64) -> CoreResult<()> {
    if density.is_finite() && density >= 0.0 {
        Ok(())
    } else {
        Err(CoreError::InvalidArgument {
            name: "density",
            value: density,
            rule: "air density must be finite and >= 0 kg/m^3",
        })
    }
}

/// Total force and its moment about `point` from per-panel forces applied at
/// the lattice's force points (N and N m, body axes).
pub fn total_force_moment(lat: &Lattice, force: &[f64], point: [f64; 3]) -> CoreResult<([f64; 3], [f64; 3])> {
    let n = lat.len();
    check_len("force", force, n, 3)?;
    let mut f = [0.0; 3];
    let mut m = [0.0; 3];
    for i in 0..n {
        let fi = [force[3 * i], force[3 * i + 1], force[3 * i + 2]];
        let r = [
            lat.force_point[0][i] - point[0],
            lat.force_point[1][i] - point[1],
            lat.force_point[2][i] - point[2],
        ];
        for k in 0..3 {
            f[k] += fi[k];
        }
        m[0] += r[1] * fi[2] - r[2] * fi[1];
        m[1] += r[2] * fi[0] - r[0] * fi[2];
        m[2] += r[0] * fi[1] - r[1] * fi[0];
    }
    Ok((f, m))
}

/// Induced drag from the Trefftz plane, N: the force along the trailing
/// direction `d` that the far wake's trailing vortices imply.
///
/// Each strip carries the summed circulation of its panels; far downstream
/// its two trailing legs are 2D point vortices in the plane normal to `d`,
/// at the strip's bound-leg ends (with chord legs, its trailing-edge
/// corners) projected onto that plane. With `w_s` the
/// velocity they induce at strip `s`'s midpoint, the drag is
/// `sum_s rho Gamma_s ((w_s / 2) x l_s) . d` (the Kutta-Joukowski force with
/// half the far-wake downwash; Katz and Plotkin 2001, Sec. 12.3; Drela,
/// *Flight Vehicle Aerodynamics*, 2014, Sec. 5.5).
pub fn trefftz_drag(lat: &Lattice, gamma: &[f64], density: f64) -> CoreResult<f64> {
    let n = lat.len();
    check_len("gamma", gamma, n, 1)?;
    check_finite("gamma", gamma)?;
    let s_count = lat.n_strips;
    let d = lat.trailing;
    let mut g = vec![0.0; s_count];
    let mut ends = vec![[0.0f64; 6]; s_count];
    let mut count = vec![0.0f64; s_count];
    for i in 0..n {
        let s = lat.strip[i];
        g[s] += gamma[i];
        // the legs leave along d from the bound legs' ends, or from the
        // strip's trailing-edge corners (chord legs)
        let (ea, eb) = if lat.has_chord_legs(i) {
            (&lat.edge_a, &lat.edge_b)
        } else {
            (&lat.bound_a, &lat.bound_b)
        };
        for k in 0..3 {
            ends[s][k] += ea[k][i];
            ends[s][3 + k] += eb[k][i];
        }
        count[s] += 1.0;
    }
    let project = |p: [f64; 3]| -> [f64; 3] {
        let t = p[0] * d[0] + p[1] * d[1] + p[2] * d[2];
        [p[0] - t * d[0], p[1] - t * d[1], p[2] - t * d[2]]
    };
    let mut a = vec![[0.0; 3]; s_count];
    let mut b = vec![[0.0; 3]; s_count];
    for s in 0..s_count {
        let e = ends[s].map(|x| x / count[s]);
        a[s] = project([e[0], e[1], e[2]]);
        b[s] = project([e[3], e[4], e[5]]);
    }
    // 2D vortex of strength `gam` about `axis` through `c`, at `p` (in-plane).
    let vortex2d = |p: [f64; 3], c: [f64; 3], axis: [f64; 3], gam: f64, core2: f64| -> [f64; 3] {
        let r = [p[0] - c[0], p[1] - c[1], p[2] - c[2]];
        let r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
        if r2 <= core2 {
            return [0.0; 3];
        }
        let k = gam / (2.0 * std::f64::consts::PI * r2);
        [
            k * (axis[1] * r[2] - axis[2] * r[1]),
            k * (axis[2] * r[0] - axis[0] * r[2]),
            k * (axis[0] * r[1] - axis[1] * r[0]),
        ]
    };
    let mut drag = 0.0;
    for s in 0..s_count {
        let l = [b[s][0] - a[s][0], b[s][1] - a[s][1], b[s][2] - a[s][2]];
        let width2 = l[0] * l[0] + l[1] * l[1] + l[2] * l[2];
        let mid = [
            (a[s][0] + b[s][0]) / 2.0,
            (a[s][1] + b[s][1]) / 2.0,
            (a[s][2] + b[s][2]) / 2.0,
        ];
        let core2 = 1e-12 * width2;
        let mut w = [0.0; 3];
        for t in 0..s_count {
            // Leg from infinity into a: circulation about -d; leg out of b: about +d.
            let va = vortex2d(mid, a[t], d, -g[t], core2);
            let vb = vortex2d(mid, b[t], d, g[t], core2);
            for k in 0..3 {
                w[k] += va[k] + vb[k];
            }
        }
        let f = [
            0.5 * (w[1] * l[2] - w[2] * l[1]),
            0.5 * (w[2] * l[0] - w[0] * l[2]),
            0.5 * (w[0] * l[1] - w[1] * l[0]),
        ];
        drag += density * g[s] * (f[0] * d[0] + f[1] * d[1] + f[2] * d[2]);
    }
    Ok(drag)
}
