//! Biot-Savart kernels of straight vortex filaments, for unit circulation.
//!
//! The velocity induced at `p` by a straight filament from `a` to `b` with
//! circulation `gamma` (positive by the right-hand rule about a -> b) is
//!
//! ```text
//! v = gamma / (4 pi) * (r1 x r2) / |r1 x r2|^2 * r0 . (r1/|r1| - r2/|r2|)
//! r0 = b - a,  r1 = p - a,  r2 = p - b
//! ```
//!
//! (Katz and Plotkin, *Low-Speed Aerodynamics*, 2nd ed., Eq. 10.115). A
//! semi-infinite filament from `a` along the unit vector `d` is its limit
//! `b = a + L d`, `L -> infinity`:
//!
//! ```text
//! v = gamma / (4 pi) * (d x r1) / |d x r1|^2 * (1 + d . r1 / |r1|)
//! ```
//!
//! Both are evaluated in the equivalent forms
//!
//! ```text
//! v = gamma / (4 pi) * (r1 x r2) (|r1| + |r2|) / (|r1| |r2| (|r1| |r2| + r1 . r2))
//! v = gamma / (4 pi) * (d x r1) / (|r1| (|r1| - d . r1))
//! ```
//!
//! (using `|r1 x r2|^2 = (|r1||r2| - r1.r2)(|r1||r2| + r1.r2)` and
//! `|d x r|^2 = (|r| - d.r)(|r| + d.r)`) where `r1 . r2 >= 0` and
//! `d . r1 <= 0`: beside the extension of a filament beyond its ends (where
//! the panels of one row see their neighbours' bound legs) the first forms
//! take the difference of nearly equal cosines and lose digits as the point
//! nears the line; the second do not. Elsewhere (beside the filament itself)
//! the first forms are the accurate ones and are kept.
//!
//! A horseshoe vortex is the sum of the leg from infinity (far along `d`) to
//! `a`, the bound leg `a -> b`, and the leg from `b` to infinity along `d`.
//!
//! **Singular core.** Beside a filament (a point whose foot on the
//! filament's line falls on the filament itself; for the bound leg, within
//! the sphere on its ends, a difference only within h^2 / L of an end) the
//! velocity is singular.
//! Such points closer to the line than the core radius `core` get no velocity
//! from that filament (a cut-off, not a smoothing): this removes the
//! self-induction of a bound leg at its own midpoint and the legs of a
//! horseshoe at points that lie on them. Points on a filament's line beyond
//! its ends are not cut off: there the cancellation-free forms above are
//! finite and the velocity goes to zero with the distance to the line, so a
//! point of a neighbouring panel that crosses the extension of a bound leg
//! (collinear quarter-chord lines of a wing that folds through flat) sees a
//! smooth field, not a jump of the core's size. Callers pass `core` as a
//! fraction [`CORE_FRACTION`] of the bound leg's length, so the cut-off
//! scales with the mesh.

/// Core radius of a horseshoe, as a fraction of its bound-leg length.
pub const CORE_FRACTION: f64 = 1e-6;

const INV_4PI: f64 = 0.25 * std::f64::consts::FRAC_1_PI;

#[inline(always)]
fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

#[inline(always)]
fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline(always)]
fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Velocity at `p` induced by the finite filament `a -> b`, unit circulation.
#[inline(always)]
pub fn segment(p: [f64; 3], a: [f64; 3], b: [f64; 3], core: f64) -> [f64; 3] {
    let r1 = sub(p, a);
    let r2 = sub(p, b);
    segment_from(r1, r2, (dot(r1, r1)).sqrt(), (dot(r2, r2)).sqrt(), core)
}

/// Velocity at `p` induced by the semi-infinite filament from `a` along the
/// unit vector `d`, unit circulation (positive about `d`).
#[inline(always)]
pub fn semi_infinite(p: [f64; 3], a: [f64; 3], d: [f64; 3], core: f64) -> [f64; 3] {
    let r = sub(p, a);
    semi_from(r, (dot(r, r)).sqrt(), d, core)
}

/// Velocity at `p` induced by the horseshoe `infinity -> ea -> a -> b -> eb
/// -> infinity`, unit circulation: a bound leg `a -> b` whose legs run
/// straight to `ea` and `eb` (its strip's trailing-edge corners, along the
/// strip's side edges) and from there along the unit vector `d` (the chord
/// legs of [`crate::vlm::Lattice::with_chord_legs`]). With `ea - a` and
/// `eb - b` along `d` it is [`horseshoe`].
#[inline(always)]
pub fn horseshoe_chord(
    p: [f64; 3],
    ea: [f64; 3],
    a: [f64; 3],
    b: [f64; 3],
    eb: [f64; 3],
    d: [f64; 3],
    core: f64,
) -> [f64; 3] {
    let inflow = semi_infinite(p, ea, d, core); // circulation about -d
    let legs = [
        segment(p, ea, a, core),
        segment(p, a, b, core),
        segment(p, b, eb, core),
    ];
    let outflow = semi_infinite(p, eb, d, core);
    [0, 1, 2].map(|k| legs[0][k] + legs[1][k] + legs[2][k] + outflow[k] - inflow[k])
}

/// Velocity at `p` induced by the horseshoe `infinity -> a -> b -> infinity`
/// with trailing legs along the unit vector `d`, unit circulation.
///
/// The same sum as [`segment`] `(a, b)` plus the two [`semi_infinite`] legs,
/// arranged for speed: the three legs share `r1 = p - a`, `r2 = p - b` and
/// their norms, and the three reciprocals the legs need come from a single
/// division (the hot loop is bound by division and square-root throughput).
#[inline(always)]
pub fn horseshoe(p: [f64; 3], a: [f64; 3], b: [f64; 3], d: [f64; 3], core: f64) -> [f64; 3] {
    let r1 = sub(p, a);
    let r2 = sub(p, b);
    let r0 = sub(r1, r2); // = b - a
    let s1 = dot(r1, r1);
    let s2 = dot(r2, r2);
    let n1 = s1.sqrt();
    let n2 = s2.sqrt();
    // Bound leg a -> b.
    let cb = cross(r1, r2);
    let cb2 = dot(cb, cb);
    // Trailing legs: from a (circulation about -d) and from b (about +d).
    let ca = cross(d, r1);
    let ca2 = dot(ca, ca);
    let cc = cross(d, r2);
    let cc2 = dot(cc, cc);
    let core2 = core * core;
    let n12 = n1 * n2;
    let c12 = dot(r1, r2);
    let e1 = dot(d, r1);
    let e2 = dot(d, r2);
    // Cut off only beside a leg (module docs): between the bound leg's ends
    // (c12 < 0), downstream of a trailing leg's start (e > 0).
    let in_b = (c12 < 0.0 && cb2 <= core2 * dot(r0, r0)) || s1 == 0.0 || s2 == 0.0;
    let in_a = (e1 > 0.0 && ca2 <= core2) || s1 == 0.0;
    let in_c = (e2 > 0.0 && cc2 <= core2) || s2 == 0.0;
    // Numerators and denominators, in the form free of cancellation on each
    // side (module docs), guarded (1 where a leg is cut off).
    let (num_b, den_b) = if c12 >= 0.0 {
        (n1 + n2, n12 * (n12 + c12))
    } else {
        ((n1 + n2) * (n12 - c12), n12 * cb2)
    };
    let (num_a, den_a) = if e1 <= 0.0 {
        (1.0, n1 * (n1 - e1))
    } else {
        (n1 + e1, n1 * ca2)
    };
    let (num_c, den_c) = if e2 <= 0.0 {
        (1.0, n2 * (n2 - e2))
    } else {
        (n2 + e2, n2 * cc2)
    };
    let gb = if in_b { 1.0 } else { den_b };
    let ga = if in_a { 1.0 } else { den_a };
    let gc = if in_c { 1.0 } else { den_c };
    let q = 1.0 / (gb * ga * gc);
    let kb = if in_b { 0.0 } else { INV_4PI * num_b * q * ga * gc };
    // Leg a comes in from infinity (circulation about -d), leg b goes out.
    let ka = if in_a { 0.0 } else { -INV_4PI * num_a * q * gb * gc };
    let kc = if in_c { 0.0 } else { INV_4PI * num_c * q * gb * ga };
    [
        kb * cb[0] + ka * ca[0] + kc * cc[0],
        kb * cb[1] + ka * ca[1] + kc * cc[1],
        kb * cb[2] + ka * ca[2] + kc * cc[2],
    ]
}

/// Velocity at `p` induced by the horseshoe `infinity -> a -> b ->
/// infinity` (trailing legs along the unit `d`), unit circulation, through
/// a finite core of radius `rc` (the horseshoes of another component seen
/// from a surface, docs/physics.md section 5, as AVL sees them): each leg's
/// Biot-Savart velocity with `1/h^2` replaced by `1/sqrt(h^4 + rc^4)`, `h`
/// the distance from the leg's line (the `r/sqrt(r^4 + rc^4)` profile of a
/// line vortex with a smooth core), and on the bound leg the distances to
/// its ends in the cosines replaced by `(|r|^4 + rc^4)^(1/4)`:
///
/// ```text
/// v_bound = (t x h) (t.r1 / rho1 - t.r2 / rho2) / (4 pi sqrt(h^4 + rc^4))
/// v_leg   = (d x h) (1 + d.r / |r|) / (4 pi sqrt(h^4 + rc^4))
/// ```
///
/// with `t` the bound leg's unit direction and `h` each point's offset
/// from the leg's line. Finite everywhere for `rc > 0`; `rc = 0` (a bound
/// leg with no width in the y-z plane) is the bare [`horseshoe`].
#[inline(always)]
pub fn horseshoe_cored(p: [f64; 3], a: [f64; 3], b: [f64; 3], d: [f64; 3], rc: f64) -> [f64; 3] {
    if rc.is_nan() || rc <= 0.0 {
        return horseshoe(p, a, b, d, 0.0);
    }
    let rc4 = rc * rc * rc * rc;
    let r1 = sub(p, a);
    let r2 = sub(p, b);
    let l = sub(b, a);
    let ll = dot(l, l).sqrt();
    let t = [l[0] / ll, l[1] / ll, l[2] / ll];
    let s1 = dot(r1, t);
    let s2 = dot(r2, t);
    let h = [r1[0] - s1 * t[0], r1[1] - s1 * t[1], r1[2] - s1 * t[2]];
    let h2 = dot(h, h);
    let q1 = dot(r1, r1);
    let q2 = dot(r2, r2);
    let rho1 = (q1 * q1 + rc4).sqrt().sqrt();
    let rho2 = (q2 * q2 + rc4).sqrt().sqrt();
    let kb = INV_4PI * (s1 / rho1 - s2 / rho2) / (h2 * h2 + rc4).sqrt();
    let tb = cross(t, h);
    // trailing legs: from b along d (about +d), into a from infinity (about -d)
    let leg = |r: [f64; 3], q: f64| -> ([f64; 3], f64) {
        let e = dot(r, d);
        let hp = [r[0] - e * d[0], r[1] - e * d[1], r[2] - e * d[2]];
        let hp2 = dot(hp, hp);
        let n = q.sqrt();
        let k = if n > 0.0 {
            INV_4PI * (1.0 + e / n) / (hp2 * hp2 + rc4).sqrt()
        } else {
            0.0
        };
        (cross(d, hp), k)
    };
    let (ta, ka) = leg(r1, q1);
    let (tc, kc) = leg(r2, q2);
    [
        kb * tb[0] - ka * ta[0] + kc * tc[0],
        kb * tb[1] - ka * ta[1] + kc * tc[1],
        kb * tb[2] - ka * ta[2] + kc * tc[2],
    ]
}

/// `|r1 x r2|^2 / (|r1| |r2|)^2` (the squared sine of the angle a filament
/// subtends) below which a point lies on the filament's line to round-off:
/// its velocity is zero there (a bound leg at its own force point), not the
/// round-off of the cross product times a small core's `1 / delta^2`
/// (about 1e-4 m/s per unit circulation at a core of 1e-6 of the leg). A
/// point this close to a line, beside it, is within 2.5e-13 of the
/// filament's length of it.
pub const ON_LINE: f64 = 1e-24;

/// Velocity at `p` induced by the finite filament `a -> b`, unit
/// circulation, with a smoothed core: the Biot-Savart velocity times
/// `h^2 / (h^2 + delta^2)`, `h` the distance from the filament's line (a
/// velocity that falls to zero on the line instead of growing without
/// bound; the wake's filaments, docs/physics.md section 5, the unsteady
/// lattice). `delta = 0` gives the bare filament, cut off only on the
/// filament itself.
#[inline(always)]
pub fn segment_smoothed(p: [f64; 3], a: [f64; 3], b: [f64; 3], delta: f64) -> [f64; 3] {
    let r1 = sub(p, a);
    let r2 = sub(p, b);
    let n1 = dot(r1, r1).sqrt();
    let n2 = dot(r2, r2).sqrt();
    let c = cross(r1, r2);
    let c2 = dot(c, c);
    let r0 = sub(r1, r2);
    let l2 = dot(r0, r0);
    let n12 = n1 * n2;
    let c12 = dot(r1, r2);
    let d2l2 = delta * delta * l2;
    // on the filament's line the velocity is zero (c = 0 to round-off),
    // inside the core by the smoothing, beyond the ends by the bare kernel
    let scale = if n1 == 0.0 || n2 == 0.0 || c2 <= ON_LINE * n12 * n12 {
        0.0
    } else if c12 >= 0.0 {
        // beyond the ends: the cancellation-free form, times the smoothing
        INV_4PI * (n1 + n2) / (n12 * (n12 + c12)) * (c2 / (c2 + d2l2))
    } else {
        INV_4PI * (n1 + n2) * (n12 - c12) / (n12 * (c2 + d2l2))
    };
    [c[0] * scale, c[1] * scale, c[2] * scale]
}

/// Velocity at `p` induced by the semi-infinite filament from `a` along the
/// unit vector `d`, unit circulation, with the smoothed core of
/// [`segment_smoothed`].
#[inline(always)]
pub fn semi_infinite_smoothed(p: [f64; 3], a: [f64; 3], d: [f64; 3], delta: f64) -> [f64; 3] {
    let r = sub(p, a);
    let n = dot(r, r).sqrt();
    let c = cross(d, r);
    let c2 = dot(c, c);
    let e = dot(d, r);
    let scale = if n == 0.0 || c2 <= ON_LINE * n * n {
        0.0
    } else if e <= 0.0 {
        INV_4PI / (n * (n - e)) * (c2 / (c2 + delta * delta))
    } else {
        INV_4PI * (n + e) / (n * (c2 + delta * delta))
    };
    [c[0] * scale, c[1] * scale, c[2] * scale]
}

/// Finite filament from precomputed `r1 = p - a`, `r2 = p - b` and norms.
#[inline(always)]
fn segment_from(r1: [f64; 3], r2: [f64; 3], n1: f64, n2: f64, core: f64) -> [f64; 3] {
    let c = cross(r1, r2);
    let c2 = dot(c, c);
    let r0 = sub(r1, r2); // = b - a
    let l2 = dot(r0, r0);
    let n12 = n1 * n2;
    let c12 = dot(r1, r2);
    // Distance to the line is |c| / |r0|: inside the core beside the segment
    // (c12 < 0), no velocity; beyond its ends the field is finite.
    let inside = (c12 < 0.0 && c2 <= core * core * l2) || n1 == 0.0 || n2 == 0.0;
    let scale = if inside {
        0.0
    } else if c12 >= 0.0 {
        INV_4PI * (n1 + n2) / (n12 * (n12 + c12))
    } else {
        INV_4PI * (n1 + n2) * (n12 - c12) / (n12 * c2)
    };
    [c[0] * scale, c[1] * scale, c[2] * scale]
}

/// Semi-infinite filament from precomputed `r = p - a` and its norm.
#[inline(always)]
fn semi_from(r: [f64; 3], n: f64, d: [f64; 3], core: f64) -> [f64; 3] {
    let c = cross(d, r);
    let c2 = dot(c, c);
    let e = dot(d, r);
    // Inside the core downstream of the start (e > 0), no velocity; upstream
    // on the line's extension the field is finite.
    let inside = (e > 0.0 && c2 <= core * core) || n == 0.0;
    let scale = if inside {
        0.0
    } else if e <= 0.0 {
        INV_4PI / (n * (n - e))
    } else {
        INV_4PI * (n + e) / (n * c2)
    };
    [c[0] * scale, c[1] * scale, c[2] * scale]
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// `n` points spread over [-2, 2]^2 x [-0.6, 0.6] (a fixed linear
    /// congruential sequence): near and far, on and off a horseshoe's legs.
    fn scattered_points(n: usize) -> Vec<[f64; 3]> {
        let mut k = 0u64;
        let mut next = || {
            k = k
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (k >> 11) as f64 / (1u64 << 53) as f64 * 4.0 - 2.0
        };
        (0..n).map(|_| [next(), next(), next() * 0.3]).collect()
    }

    /// The smoothed filament: far from the core (h >> delta) the bare
    /// Biot-Savart velocity to within (delta/h)^2; on the line, zero; the
    /// semi-infinite one the limit of long finite ones (Katz and Plotkin
    /// 2001, Eq. 2.69).
    #[test]
    fn smoothed_filaments_approach_the_bare_ones_away_from_the_core() {
        let a = [0.3, -0.7, 0.2];
        let b = [-0.4, 0.9, -0.1];
        let p = [0.5, 0.2, 0.8];
        let bare = segment(p, a, b, 0.0);
        let delta = 1e-3;
        let s = segment_smoothed(p, a, b, delta);
        let r0 = sub(b, a);
        let h2 = dot(cross(sub(p, a), r0), cross(sub(p, a), r0)) / dot(r0, r0);
        for k in 0..3 {
            let expect = bare[k] * h2 / (h2 + delta * delta);
            assert!((s[k] - expect).abs() <= 1e-14 * norm(bare), "{s:?} {bare:?}");
        }
        assert_eq!(segment_smoothed(p, a, b, 0.0), bare);
        // on the filament itself: zero
        let mid = [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2])];
        assert_eq!(segment_smoothed(mid, a, b, 0.01), [0.0; 3]);
        // semi-infinite = a very long finite filament
        let d = [0.6, 0.0, 0.8];
        let far = [a[0] + 1e7 * d[0], a[1] + 1e7 * d[1], a[2] + 1e7 * d[2]];
        let si = semi_infinite_smoothed(p, a, d, 0.02);
        let fi = segment_smoothed(p, a, far, 0.02);
        for k in 0..3 {
            assert!((si[k] - fi[k]).abs() < 1e-9 * norm(si), "{si:?} {fi:?}");
        }
    }

    fn norm(v: [f64; 3]) -> f64 {
        dot(v, v).sqrt()
    }

    /// Closed form on the perpendicular bisector of a segment of length L at
    /// distance h: |v| = (1 / 4 pi h) * 2 (L/2) / sqrt(h^2 + (L/2)^2)
    /// (Katz and Plotkin 2001, Eq. 2.69 with cos b1 = -cos b2), direction by
    /// the right-hand rule.
    #[test]
    fn finite_segment_matches_closed_form_on_bisector() {
        for &(l, h) in &[(1.0, 0.3), (2.0, 5.0), (0.01, 1.0), (3.0, 1e-3)] {
            let a = [0.0, -l / 2.0, 0.0];
            let b = [0.0, l / 2.0, 0.0];
            // Filament along +y, point at -x (aft): right-hand rule gives +z.
            let v = segment([-h, 0.0, 0.0], a, b, 1e-9);
            let expected = 1.0 / (4.0 * PI * h) * l / (h * h + l * l / 4.0).sqrt();
            assert!(
                (v[2] - expected).abs() <= 1e-14 * expected.max(1.0),
                "{v:?} {expected}"
            );
            assert!(v[0].abs() < 1e-16 && v[1].abs() < 1e-16);
        }
    }

    /// General position: Biot-Savart integrated by the midpoint rule over
    /// 200000 sub-segments (an independent computation) agrees with the
    /// closed form.
    #[test]
    fn finite_segment_matches_quadrature_off_axis() {
        let a = [0.3, -0.7, 0.2];
        let b = [-0.4, 0.9, -0.1];
        let p = [0.5, 0.2, 0.8];
        let v = segment(p, a, b, 1e-9);
        let n = 200_000;
        let mut q = [0.0; 3];
        let dl = sub(b, a).map(|x| x / n as f64);
        for k in 0..n {
            let t = (k as f64 + 0.5) / n as f64;
            let x = [
                a[0] + t * (b[0] - a[0]),
                a[1] + t * (b[1] - a[1]),
                a[2] + t * (b[2] - a[2]),
            ];
            let r = sub(p, x);
            let r3 = norm(r).powi(3);
            let c = cross(dl, r);
            for i in 0..3 {
                q[i] += c[i] / (4.0 * PI * r3);
            }
        }
        for i in 0..3 {
            assert!((v[i] - q[i]).abs() < 1e-9, "{v:?} vs {q:?}");
        }
    }

    /// Beside the extension of a segment, at distance h from its line and
    /// s1 < s2 from its ends, |v| = (cos t1 - cos t2) / (4 pi h) =
    /// h (1/s1^2 - 1/s2^2) / (8 pi) (1 + O(h^2/s^2)) (Katz and Plotkin 2001,
    /// Eq. 2.68 expanded): the stable forms keep full precision where the
    /// difference of cosines would lose (s/h)^2 eps, here 1e-5 relative.
    #[test]
    fn segment_is_accurate_beside_its_extension() {
        let (s1, s2, h) = (0.05, 0.1, 1e-7);
        let a = [0.3, -s1, 0.2];
        let b = [0.3, -s2, 0.2];
        let p = [0.3, 0.0, 0.2 + h];
        let expected = h * (1.0 / (s1 * s1) - 1.0 / (s2 * s2)) / (8.0 * PI);
        let v = segment(p, a, b, 1e-9);
        assert!((norm(v) - expected).abs() < 1e-10 * expected, "{v:?} {expected}");
        let d = [0.0, 1.0, 0.0];
        let v = semi_infinite([0.3, -0.05, 0.2 + h], [0.3, 0.0, 0.2], d, 1e-9);
        // beside the ray's backward extension: |v| = (1 - cos t) / (4 pi h) = h / (8 pi s^2)
        let e = h / (8.0 * PI * 0.05 * 0.05);
        assert!((norm(v) - e).abs() < 1e-10 * e, "{v:?} {e}");
    }

    /// Reversing a filament reverses its velocity (antisymmetry of
    /// Biot-Savart in the direction of circulation).
    #[test]
    fn reversed_segment_reverses_velocity() {
        let a = [0.1, 0.2, 0.3];
        let b = [1.0, -0.5, 0.7];
        let p = [-0.3, 0.4, 1.1];
        let v = segment(p, a, b, 1e-9);
        let w = segment(p, b, a, 1e-9);
        for i in 0..3 {
            assert!((v[i] + w[i]).abs() < 1e-15);
        }
    }

    /// Semi-infinite filament: the limit of a long finite filament, and at
    /// the foot of the perpendicular through its start exactly half the
    /// infinite line's 1 / (2 pi h).
    #[test]
    fn semi_infinite_is_limit_of_long_segment() {
        let a = [0.2, 0.1, -0.3];
        let d = [-1.0, 0.0, 0.0];
        let p = [0.0, 0.9, 0.4];
        let v = semi_infinite(p, a, d, 1e-9);
        let far = [a[0] - 1e7, a[1], a[2]];
        let w = segment(p, a, far, 1e-9);
        for i in 0..3 {
            assert!((v[i] - w[i]).abs() < 1e-12, "{v:?} {w:?}");
        }
        let h = 0.7;
        let v = semi_infinite([0.0, h, 0.0], [0.0, 0.0, 0.0], [1.0, 0.0, 0.0], 1e-9);
        assert!((norm(v) - 1.0 / (4.0 * PI * h)).abs() < 1e-15);
    }

    /// Far field: the velocity of a bound vortex (finite segment) decays as
    /// 1/r^2, of a horseshoe ahead of the wing also as 1/r^2 and behind it
    /// tends to the 2D vortex pair, 1/r^0 along the wake: check the ratios.
    #[test]
    fn far_field_decay() {
        let a = [0.0, -0.5, 0.0];
        let b = [0.0, 0.5, 0.0];
        let d = [-1.0, 0.0, 0.0];
        let v1 = norm(segment([0.0, 0.0, 100.0], a, b, 1e-9));
        let v2 = norm(segment([0.0, 0.0, 200.0], a, b, 1e-9));
        assert!((v1 / v2 - 4.0).abs() < 1e-3, "{}", v1 / v2);
        let h1 = norm(horseshoe([100.0, 0.0, 0.0], a, b, d, 1e-9));
        let h2 = norm(horseshoe([200.0, 0.0, 0.0], a, b, d, 1e-9));
        assert!((h1 / h2 - 4.0).abs() < 1e-2, "{}", h1 / h2);
        // Far behind, on the centreline: the vortex pair of span 1 induces
        // 2 * 1 / (2 pi * 0.5) = 2 / pi downwash.
        let w = horseshoe([-1e6, 0.0, 0.0], a, b, d, 1e-9);
        assert!((w[2] - 2.0 / PI).abs() < 1e-6, "{w:?}");
    }

    /// The fused horseshoe kernel equals the sum of its three legs computed
    /// one by one, at points near and far, on and off the legs.
    #[test]
    fn horseshoe_equals_sum_of_legs() {
        let a = [0.1, -0.6, 0.05];
        let b = [-0.2, 0.7, -0.1];
        let d = [-0.995, 0.0, 0.0998749217771909];
        let core = 1e-6;
        for p in scattered_points(2000) {
            let h = horseshoe(p, a, b, d, core);
            let s1 = semi_infinite(p, a, d, core);
            let s2 = segment(p, a, b, core);
            let s3 = semi_infinite(p, b, d, core);
            for i in 0..3 {
                let e = s2[i] + s3[i] - s1[i];
                assert!((h[i] - e).abs() <= 1e-12 * (1.0 + e.abs()), "{p:?}: {h:?}");
            }
        }
    }

    /// Chord legs along the trailing direction are the horseshoe's own legs
    /// (the segments `ea -> a` and `b -> eb` continue the semi-infinite
    /// legs from `ea` and `eb`): the same velocity wherever the point is
    /// off the legs.
    #[test]
    fn chord_legs_along_d_are_the_horseshoe() {
        let a = [0.1, -0.6, 0.05];
        let b = [-0.2, 0.7, -0.1];
        let d = [-0.995, 0.0, 0.0998749217771909];
        let (ea, eb) = (
            [0, 1, 2].map(|k| a[k] + 0.4 * d[k]),
            [0, 1, 2].map(|k| b[k] + 0.7 * d[k]),
        );
        for p in scattered_points(2000) {
            let h = horseshoe(p, a, b, d, 1e-6);
            let c = horseshoe_chord(p, ea, a, b, eb, d, 1e-6);
            for i in 0..3 {
                assert!(
                    (h[i] - c[i]).abs() <= 1e-10 * (1.0 + h[i].abs()),
                    "{p:?}: {h:?} {c:?}"
                );
            }
        }
    }

    /// The singular core: a point on a filament's line, or at its endpoint,
    /// gets zero (finite) velocity, not NaN.
    #[test]
    fn singular_core_handled() {
        let a = [0.0, -0.5, 0.0];
        let b = [0.0, 0.5, 0.0];
        let d = [-1.0, 0.0, 0.0];
        for p in [
            [0.0, 0.0, 0.0],
            a,
            b,
            [0.0, 2.0, 0.0],
            [-3.0, 0.5, 0.0],
            [-3.0, -0.5, 0.0],
        ] {
            let v = segment(p, a, b, 1e-6);
            assert!(v.iter().all(|x| *x == 0.0 || x.is_finite()));
            let h = horseshoe(p, a, b, d, 1e-6);
            assert!(h.iter().all(|x| x.is_finite()), "{p:?} {h:?}");
        }
        // At the bound leg's midpoint the bound leg contributes nothing; the
        // two trailing legs induce 2 * 1/(4 pi * 0.5) downwash (+z).
        let h = horseshoe([0.0, 0.0, 0.0], a, b, d, 1e-6);
        assert!((h[2] - 1.0 / PI).abs() < 1e-14, "{h:?}");
    }

    /// A point on a filament's line beyond its ends sees a finite field that
    /// vanishes with the distance h to the line (no cut-off there): for a unit
    /// segment along x and a point at x = 2, the closed form (cos t1 - cos t2)
    /// / (4 pi h) tends to 3 h / (32 pi); for a semi-infinite leg starting at
    /// the origin along +x and a point at x = -1, (1 + cos t) / (4 pi h)
    /// tends to h / (8 pi). Checked at h = 0.5 and 2 core radii (the old
    /// cut-off returned 0 below one), so the field is continuous across the
    /// core's radius.
    #[test]
    fn no_cut_off_on_a_filament_extension() {
        let core = 1e-6;
        for h in [0.5 * core, 2.0 * core] {
            let v = segment([2.0, h, 0.0], [0.0, 0.0, 0.0], [1.0, 0.0, 0.0], core);
            let expected = 3.0 * h / (32.0 * PI);
            assert!(
                (norm(v) - expected).abs() <= 1e-9 * expected,
                "{h} {v:?} {expected}"
            );
            let w = semi_infinite([-1.0, h, 0.0], [0.0, 0.0, 0.0], [1.0, 0.0, 0.0], core);
            let expected = h / (8.0 * PI);
            assert!(
                (norm(w) - expected).abs() <= 1e-9 * expected,
                "{h} {w:?} {expected}"
            );
            // The horseshoe cuts off like its legs: at points near the
            // extensions of its bound leg (beyond b) and of a trailing leg
            // (upstream of a) it equals the sum of its legs.
            let (a, b, d) = ([0.0, 0.0, 0.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]);
            for p in [[0.0, 2.0, h], [1.0, 0.0, h]] {
                let hs = horseshoe(p, a, b, d, core);
                let (s1, s2, s3) = (
                    semi_infinite(p, a, d, core),
                    segment(p, a, b, core),
                    semi_infinite(p, b, d, core),
                );
                for i in 0..3 {
                    let e = s2[i] + s3[i] - s1[i];
                    assert!((hs[i] - e).abs() <= 1e-12 * e.abs().max(1e-300), "{p:?}: {hs:?}");
                }
                assert!(norm(s2) > 0.0, "{p:?}"); // the bound leg's own share, zeroed before
            }
        }
    }
}
