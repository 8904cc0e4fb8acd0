//! Rigid-body mass properties as point masses (docs/physics.md section 2).

use crate::error::{CoreError, CoreResult};
use nalgebra::{Matrix3, SymmetricEigen};

/// Principal second moments `S_k` below `-MIN_PRINCIPAL_MOMENT_FRACTION *
/// trace(I)` make a tensor unrealizable; between that and 0 they are
/// round-off of a flat body and are clamped to 0.
pub const MIN_PRINCIPAL_MOMENT_FRACTION: f64 = 1e-12;

/// Six point masses that reproduce a body's mass, centre of mass and inertia
/// tensor exactly: `m/6` at `cm +- a_k e_k` on the principal axes `e_k`, with
/// `a_k^2 = 3 S_k / m` and `S_k = (I1 + I2 + I3)/2 - I_k` the principal
/// second moments (docs/physics.md section 2).
///
/// `inertia` is the tensor about the CM, kg m^2, with off-diagonal entries
/// minus the products of inertia. Fails if the tensor is not symmetric or not
/// physically realizable (some `S_k < 0`, i.e. a triangle inequality
/// `I_i + I_j >= I_k` broken).
pub fn point_masses_from_inertia(
    mass: f64,
    cm: [f64; 3],
    inertia: [[f64; 3]; 3],
) -> CoreResult<Vec<(f64, [f64; 3])>> {
    if !(mass.is_finite() && mass > 0.0) {
        return Err(CoreError::InvalidArgument {
            name: "mass",
            value: mass,
            rule: "a body's mass must be a finite number > 0 kg",
        });
    }
    let flat: Vec<f64> = inertia.iter().flatten().copied().collect();
    crate::error::check_finite("inertia", &flat)?;
    crate::error::check_finite("cm", &cm)?;
    let i = Matrix3::from_fn(|r, c| inertia[r][c]);
    let scale = i.abs().max().max(f64::MIN_POSITIVE);
    let asym = (i - i.transpose()).abs().max();
    if asym > 1e-12 * scale {
        return Err(CoreError::InvalidArgument {
            name: "inertia asymmetry",
            value: asym,
            rule: "an inertia tensor must be symmetric",
        });
    }
    let eig = SymmetricEigen::new(i);
    let trace: f64 = eig.eigenvalues.iter().sum();
    let mut out = Vec::with_capacity(6);
    for k in 0..3 {
        let mut s = 0.5 * trace - eig.eigenvalues[k];
        if s < -MIN_PRINCIPAL_MOMENT_FRACTION * trace.abs().max(scale) {
            return Err(CoreError::InvalidArgument {
                name: "principal second moment",
                value: s,
                rule: "the inertia tensor is not physically realizable: its principal moments \
                       must satisfy I_i + I_j >= I_k",
            });
        }
        s = s.max(0.0);
        let a = (3.0 * s / mass).sqrt();
        let e = eig.eigenvectors.column(k);
        for sign in [1.0, -1.0] {
            out.push((
                mass / 6.0,
                [
                    cm[0] + sign * a * e[0],
                    cm[1] + sign * a * e[1],
                    cm[2] + sign * a * e[2],
                ],
            ));
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The six masses reproduce mass, CM and the full tensor (docs/physics.md
    /// section 2): I = sum m (|r|^2 1 - r r^T) about the CM.
    #[test]
    fn reproduces_mass_cm_and_tensor() {
        let inertia = [[10.0, 0.3, 1.8], [0.3, 17.0, -0.2], [1.8, -0.2, 11.0]];
        let cm = [0.1, -0.02, 0.05];
        let pts = point_masses_from_inertia(50.0, cm, inertia).unwrap();
        let m: f64 = pts.iter().map(|p| p.0).sum();
        assert!((m - 50.0).abs() < 1e-12);
        let mut c = [0.0; 3];
        let mut j = [[0.0; 3]; 3];
        for (mi, r) in &pts {
            for k in 0..3 {
                c[k] += mi * r[k] / m;
            }
        }
        for (mi, r) in &pts {
            let d = [r[0] - cm[0], r[1] - cm[1], r[2] - cm[2]];
            let d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            for a in 0..3 {
                for b in 0..3 {
                    j[a][b] += mi * ((if a == b { d2 } else { 0.0 }) - d[a] * d[b]);
                }
            }
        }
        for k in 0..3 {
            assert!((c[k] - cm[k]).abs() < 1e-14);
            for l in 0..3 {
                assert!((j[k][l] - inertia[k][l]).abs() < 1e-12, "{j:?}");
            }
        }
    }

    #[test]
    fn rejects_unrealizable_and_accepts_flat() {
        // I_x + I_y < I_z is impossible.
        let bad = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 3.0]];
        assert!(point_masses_from_inertia(1.0, [0.0; 3], bad).is_err());
        // A flat plate in the x-y plane: I_z = I_x + I_y exactly.
        let flat = [[1.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 3.0]];
        assert!(point_masses_from_inertia(1.0, [0.0; 3], flat).is_ok());
        assert!(point_masses_from_inertia(-1.0, [0.0; 3], flat).is_err());
        let asym = [[1.0, 0.5, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 2.5]];
        assert!(point_masses_from_inertia(1.0, [0.0; 3], asym).is_err());
    }
}
