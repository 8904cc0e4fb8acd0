//! Mirror symmetry of a lattice about the x-z plane of F (`y -> -y`).
//!
//! Let `M = diag(1, -1, 1)` and let panel `P(i)` be panel `i`'s mirror image:
//! collocation point `M x_i`, normal `M n_i`, bound leg from `M b_i` to
//! `M a_i` (reflection reverses the spanwise order). Biot-Savart is a
//! pseudo-vector law, `v_{M H}(M x) = -M v_H(x)`, and the image horseshoe
//! runs the other way, so `v_{H_P(j)}(M x) = M v_{H_j}(x)` with trailing legs
//! along a direction in the plane of symmetry (`d_y = 0`). Hence
//!
//! ```text
//! A_{P(i) P(j)} = A_ij,    W_{P(i) P(j)} = M W_ij
//! ```
//!
//! for the normal-wash matrix `A` and the velocity influence `W` at the force
//! points: `A` commutes with the permutation `P`, whatever the flow. Every
//! circulation splits into a symmetric part (`Gamma_P(i) = Gamma_i`) and an
//! antisymmetric part (`Gamma_P(i) = -Gamma_i`, zero on panels that are their
//! own image), and `A Gamma = b` into two systems of half the order,
//!
//! ```text
//! sum_c (A_ic + A_i,P(c)) g_c = (b_i + b_P(i)) / 2      (c over pairs, plus A_ic for own images)
//! sum_c (A_ic - A_i,P(c)) h_c = (b_i - b_P(i)) / 2      (c over pairs)
//! ```
//!
//! with `Gamma_c = g_c + h_c`, `Gamma_P(c) = g_c - h_c`, over one panel `i`
//! of each pair (and the own images, for the first). Assembly needs the rows
//! of one half only (half the kernel evaluations), the two factorizations a
//! quarter of the work of one, and the induced velocity at the image of
//! force point `i` is `M sum_j W_ij Gamma_P(j)`: the rows of one half again.
//! The flow need not be symmetric (sideslip, roll); only the geometry must be.

use super::lattice::Lattice;
use super::linear::MixedLu;
use crate::error::CoreResult;
use std::sync::Arc;

#[inline]
fn image(v: [f64; 3]) -> [f64; 3] {
    [v[0], -v[1], v[2]]
}

fn at(soa: &[Vec<f64>; 3], i: usize) -> [f64; 3] {
    [soa[0][i], soa[1][i], soa[2][i]]
}

fn close(a: [f64; 3], b: [f64; 3], tol: f64) -> bool {
    (a[0] - b[0]).abs() <= tol && (a[1] - b[1]).abs() <= tol && (a[2] - b[2]).abs() <= tol
}

/// The pairing of a lattice's panels with their mirror images.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Mirror {
    /// `pair[i]`: the panel that is panel i's image (i itself for a panel
    /// that straddles the plane of symmetry).
    pair: Vec<usize>,
    /// Rows of the symmetric system: the lower panel of each pair, then the
    /// panels that are their own image. The first `n_pairs` are also the
    /// rows of the antisymmetric system.
    rows: Vec<usize>,
    n_pairs: usize,
}

impl Mirror {
    /// The pairing of `lat`'s panels, if the lattice is mirror-symmetric to
    /// `tol` relative to its extent (see [`Self::holds`]); None otherwise.
    pub fn find(lat: &Lattice, tol: f64) -> Option<Self> {
        let n = lat.len();
        let atol = tol * extent(lat);
        let mut pair = vec![usize::MAX; n];
        for i in 0..n {
            if pair[i] != usize::MAX {
                continue;
            }
            let target = image(at(&lat.collocation, i));
            let j =
                (i..n).find(|&j| pair[j] == usize::MAX && close(at(&lat.collocation, j), target, atol))?;
            pair[i] = j;
            pair[j] = i;
        }
        let mut rows: Vec<usize> = (0..n).filter(|&i| pair[i] > i).collect();
        let n_pairs = rows.len();
        rows.extend((0..n).filter(|&i| pair[i] == i));
        let m = Self { pair, rows, n_pairs };
        m.holds(lat, tol).then_some(m)
    }

    /// Whether `lat` is this pairing's mirror image of itself to `tol`
    /// relative to its extent: image collocation points, normals and force
    /// points, bound legs (and chord legs' ends) reversed, equal cores and
    /// components, and trailing legs in the plane of symmetry.
    pub fn holds(&self, lat: &Lattice, tol: f64) -> bool {
        let n = lat.len();
        if self.pair.len() != n || lat.trailing[1].abs() > tol {
            return false;
        }
        let atol = tol * extent(lat);
        (0..n).all(|i| {
            let j = self.pair[i];
            close(at(&lat.collocation, j), image(at(&lat.collocation, i)), atol)
                && close(at(&lat.force_point, j), image(at(&lat.force_point, i)), atol)
                && close(at(&lat.bound_a, j), image(at(&lat.bound_b, i)), atol)
                && close(at(&lat.bound_b, j), image(at(&lat.bound_a, i)), atol)
                && close(at(&lat.normal, j), image(at(&lat.normal, i)), tol)
                && (lat.core[j] - lat.core[i]).abs() <= atol
                && (lat.component.is_empty() || lat.component[i] == lat.component[j])
                && (lat.sum_row.is_empty() || lat.sum_row[i] == lat.sum_row[j])
                && lat.has_chord_legs(i) == lat.has_chord_legs(j)
                && (!lat.has_chord_legs(i)
                    || (close(at(&lat.edge_a, j), image(at(&lat.edge_b, i)), atol)
                        && close(at(&lat.edge_b, j), image(at(&lat.edge_a, i)), atol)))
        })
    }

    /// Number of panels.
    pub fn len(&self) -> usize {
        self.pair.len()
    }

    /// Whether there are no panels.
    pub fn is_empty(&self) -> bool {
        self.pair.is_empty()
    }

    /// Order of the symmetric system (pairs plus own images).
    pub fn n_symmetric(&self) -> usize {
        self.rows.len()
    }

    /// Order of the antisymmetric system (pairs).
    pub fn n_antisymmetric(&self) -> usize {
        self.n_pairs
    }

    /// The image of panel `i`.
    pub fn image_of(&self, i: usize) -> usize {
        self.pair[i]
    }

    /// The representative panels (rows of the half systems).
    pub fn rows(&self) -> &[usize] {
        &self.rows
    }
}

/// Largest coordinate magnitude of the lattice (at least 1 m), the scale of
/// the symmetry tolerance.
fn extent(lat: &Lattice) -> f64 {
    let mut e = 1.0f64;
    for soa in [&lat.collocation, &lat.bound_a, &lat.bound_b] {
        for c in soa {
            for v in c {
                e = e.max(v.abs());
            }
        }
    }
    e
}

/// The two half systems of a mirror-symmetric lattice.
#[derive(Debug)]
pub(crate) struct MirrorSystem {
    pub(crate) mirror: Arc<Mirror>,
    symmetric: MixedLu,
    antisymmetric: MixedLu,
    /// Storage of the half rows of the normal-wash matrix.
    half: Vec<f64>,
}

impl MirrorSystem {
    /// The half matrices, into `s` and `a`, from the rows of one half
    /// (`half`, column-major `m_s x n`: the normal wash at the
    /// representative panels' collocation points of every horseshoe).
    fn halves(mirror: &Mirror, half: &[f64], s: &mut Vec<f64>, a: &mut Vec<f64>) {
        let (ms, ma) = (mirror.n_symmetric(), mirror.n_antisymmetric());
        s.resize(ms * ms, 0.0);
        a.resize(ma * ma, 0.0);
        for (c, &j) in mirror.rows.iter().enumerate() {
            let pj = mirror.pair[j];
            let (col, img) = (&half[j * ms..(j + 1) * ms], &half[pj * ms..(pj + 1) * ms]);
            if pj == j {
                s[c * ms..(c + 1) * ms].copy_from_slice(col);
                continue;
            }
            for r in 0..ms {
                s[c * ms + r] = col[r] + img[r];
            }
            for r in 0..ma {
                a[c * ma + r] = col[r] - img[r];
            }
        }
    }

    /// Factor both halves (`half` as for [`Self::refit`]; kept as storage).
    pub(crate) fn new(mirror: Arc<Mirror>, half: Vec<f64>) -> CoreResult<Self> {
        let (mut s, mut a) = (Vec::new(), Vec::new());
        Self::halves(&mirror, &half, &mut s, &mut a);
        let (ms, ma) = (mirror.n_symmetric(), mirror.n_antisymmetric());
        let (symmetric, antisymmetric) = rayon::join(|| MixedLu::new(s, ms), || MixedLu::new(a, ma));
        Ok(Self {
            mirror,
            symmetric: symmetric?,
            antisymmetric: antisymmetric?,
            half,
        })
    }

    /// The rows of one half of `lattice` into this system's storage.
    pub(crate) fn take_half(&mut self) -> Vec<f64> {
        std::mem::take(&mut self.half)
    }

    /// The halves of a nearby symmetric shape (`half`, the rows of one half
    /// of its normal-wash matrix), with these factors borrowed; the storage
    /// of this system is reused.
    pub(crate) fn refit(self, half: Vec<f64>) -> CoreResult<Self> {
        let (mut s, fs) = self.symmetric.into_parts();
        let (mut a, fa) = self.antisymmetric.into_parts();
        Self::halves(&self.mirror, &half, &mut s, &mut a);
        Ok(Self {
            mirror: self.mirror,
            symmetric: MixedLu::refit(s, fs)?,
            antisymmetric: MixedLu::refit(a, fa)?,
            half,
        })
    }

    /// Both halves of a symmetric shape factored afresh, into this system's
    /// storage.
    pub(crate) fn rebuild(self, half: Vec<f64>) -> CoreResult<Self> {
        let (ms, ma) = (self.mirror.n_symmetric(), self.mirror.n_antisymmetric());
        let (mut s, bs) = self.symmetric.into_buffers();
        let (mut a, ba) = self.antisymmetric.into_buffers();
        Self::halves(&self.mirror, &half, &mut s, &mut a);
        let (symmetric, antisymmetric) =
            rayon::join(|| MixedLu::new_in(s, ms, bs), || MixedLu::new_in(a, ma, ba));
        Ok(Self {
            mirror: self.mirror,
            symmetric: symmetric?,
            antisymmetric: antisymmetric?,
            half,
        })
    }

    /// Overwrite the `n x k` column-major `rhs` with the solution of the
    /// full system `A X = rhs`.
    pub(crate) fn solve_in_place(&self, rhs: &mut [f64], k: usize) {
        let m = &self.mirror;
        let n = m.len();
        let (ms, ma) = (m.n_symmetric(), m.n_antisymmetric());
        let mut bs = vec![0.0; ms * k];
        let mut ba = vec![0.0; ma * k];
        for c in 0..k {
            let b = &rhs[c * n..(c + 1) * n];
            for (r, &i) in m.rows.iter().enumerate() {
                let bi = b[i];
                let bp = b[m.pair[i]];
                bs[c * ms + r] = 0.5 * (bi + bp);
                if r < ma {
                    ba[c * ma + r] = 0.5 * (bi - bp);
                }
            }
        }
        rayon::join(
            || self.symmetric.solve_in_place(&mut bs, k),
            || self.antisymmetric.solve_in_place(&mut ba, k),
        );
        for c in 0..k {
            let x = &mut rhs[c * n..(c + 1) * n];
            for (r, &i) in m.rows.iter().enumerate() {
                let g = bs[c * ms + r];
                if r < ma {
                    let h = ba[c * ma + r];
                    x[i] = g + h;
                    x[m.pair[i]] = g - h;
                } else {
                    x[i] = g;
                }
            }
        }
    }

    pub(crate) fn pivot_ratio(&self) -> f64 {
        self.symmetric.pivot_ratio().min(self.antisymmetric.pivot_ratio())
    }

    pub(crate) fn borrows_factors(&self) -> bool {
        self.symmetric.borrows_factors() && self.antisymmetric.borrows_factors()
    }

    pub(crate) fn is_refit(&self) -> bool {
        self.symmetric.is_refit()
    }

    pub(crate) fn last_refinements(&self) -> usize {
        self.symmetric
            .last_refinements()
            .max(self.antisymmetric.last_refinements())
    }
}
