//! The frozen geometry of a vortex lattice: one horseshoe per panel.

use crate::error::{check_finite, check_len, CoreError, CoreResult};

/// Panels closer to degenerate than this (area relative to the square of
/// the panel's longest side) are refused.
const MIN_RELATIVE_AREA: f64 = 1e-10;

/// One horseshoe vortex per quadrilateral panel, in the body frame.
///
/// A panel is given by its four corners, `[le_a, le_b, te_a, te_b]`: the
/// leading-edge corners at the two spanwise ends `a` and `b`, then the
/// trailing-edge corners at the same ends. The bound leg runs from `a` to
/// `b` on the quarter-chord line, the collocation point is at mid-span on the
/// three-quarter-chord line, and the trailing legs leave the bound leg's ends
/// along `trailing` (a unit vector; -x of the body frame by default, as in
/// AVL) to infinity. The normal is the unit vector of
/// `(te_b - le_a) x (le_b - te_a)`: with `a -> b` along +y and the chord
/// along -x it points up (-z). Circulation is positive by the right-hand rule
/// about `a -> b`, so a positive circulation on such a panel lifts.
#[derive(Debug, Clone)]
pub struct Lattice {
    n: usize,
    /// Bound-leg start `a`, quarter chord, structure of arrays `[x.., y.., z..]`.
    pub(crate) bound_a: [Vec<f64>; 3],
    /// Bound-leg end `b`.
    pub(crate) bound_b: [Vec<f64>; 3],
    /// Collocation points (three-quarter chord, mid-span).
    pub(crate) collocation: [Vec<f64>; 3],
    /// Unit normals at the collocation points.
    pub(crate) normal: [Vec<f64>; 3],
    /// Bound-leg midpoints, where the panel force acts.
    pub(crate) force_point: [Vec<f64>; 3],
    /// Unit mean chord direction (leading edge to trailing edge) in the
    /// panel's plane: the axis an incidence turns the normal about.
    pub(crate) chord: [Vec<f64>; 3],
    /// Panel areas, m^2.
    pub(crate) area: Vec<f64>,
    /// Core radius of each horseshoe, m.
    pub(crate) core: Vec<f64>,
    /// Strip (chordwise row) of each panel, and its position from the
    /// leading edge within the strip.
    pub(crate) strip: Vec<usize>,
    pub(crate) chord_index: Vec<usize>,
    pub(crate) n_strips: usize,
    /// Direction of the trailing legs (unit).
    pub(crate) trailing: [f64; 3],
    /// Component of each panel (empty: all in one). A horseshoe is seen
    /// through its finite core from the points of other components.
    pub(crate) component: Vec<u32>,
    /// Each horseshoe's finite core radius, m, seen from other components.
    pub(crate) component_core: Vec<f64>,
    /// Whether each panel's row is its strip's zero-sum equation instead of
    /// its flow tangency (the trailing-edge panel of a strip that sheds no
    /// wake; empty: none).
    pub(crate) sum_row: Vec<bool>,
    /// The kernels' stretch of x, `1/beta` with `beta = sqrt(1 - M^2)`
    /// (1: incompressible; [`Lattice::with_mach`]).
    pub(crate) stretch: f64,
    /// The trailing-edge corners of each panel's strip on its sides `a` and
    /// `b` (where chord legs meet the trailing edge).
    pub(crate) edge_a: [Vec<f64>; 3],
    pub(crate) edge_b: [Vec<f64>; 3],
    /// Whether each panel's trailing legs follow its strip's side edges to
    /// the trailing edge before leaving along `trailing` (empty: none;
    /// [`Lattice::with_chord_legs`]).
    pub(crate) chord_leg: Vec<bool>,
}

/// The finite core radius of a horseshoe seen from another component, as a
/// multiple of its bound leg's width in the y-z plane (AVL's default).
pub const COMPONENT_CORE_WIDTH: f64 = 2.0;

fn soa(n: usize) -> [Vec<f64>; 3] {
    [vec![0.0; n], vec![0.0; n], vec![0.0; n]]
}

fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

impl Lattice {
    /// Build a lattice from panel corners.
    ///
    /// * `corners`: `n x 4 x 3` numbers, row-major, corners ordered
    ///   `[le_a, le_b, te_a, te_b]`, metres, body frame.
    /// * `strip`: the strip (spanwise station) of each panel; panels of one
    ///   strip must be listed from the leading edge to the trailing edge.
    /// * `trailing`: direction of the trailing legs (normalized here).
    pub fn new(corners: &[f64], strip: &[usize], trailing: [f64; 3]) -> CoreResult<Self> {
        Self::new_placed(corners, strip, trailing, None)
    }

    /// [`Lattice::new`] with each horseshoe placed within its panel:
    /// `placement` holds `n x 3` fractions `[f_b, f_c, f_s]`, the bound leg
    /// at the fraction `f_b` of the panel's chord (from the leading edge, on
    /// both side edges), the collocation point at the fraction `f_c` of the
    /// chord and `f_s` of the way from side `a` to side `b`, and the force
    /// point on the bound leg at the same `f_s`. `None` is the
    /// quarter-chord rule, `[0.25, 0.75, 0.5]` for every panel. A lattice
    /// whose vortices and collocation points follow a spacing law's own
    /// points rather than each panel's quarter and three-quarter chord
    /// (AVL's spacings) is given this way. Fails unless
    /// `0 <= f_b < f_c <= 1` and `0 < f_s < 1`.
    pub fn new_placed(
        corners: &[f64],
        strip: &[usize],
        trailing: [f64; 3],
        placement: Option<&[f64]>,
    ) -> CoreResult<Self> {
        let n = strip.len();
        if n == 0 {
            return Err(CoreError::Shape {
                name: "strip",
                expected: "at least one panel".into(),
                got: "0 panels".into(),
            });
        }
        check_len("corners", corners, n, 12)?;
        check_finite("corners", corners)?;
        check_finite("trailing", &trailing)?;
        let tn = norm(trailing);
        if tn < 1e-12 {
            return Err(CoreError::InvalidArgument {
                name: "|trailing|",
                value: tn,
                rule: "the trailing-leg direction must be a non-zero vector",
            });
        }
        let trailing = trailing.map(|x| x / tn);
        if let Some(p) = placement {
            check_placement(p, n)?;
        }

        let mut lat = Lattice {
            n,
            bound_a: soa(n),
            bound_b: soa(n),
            collocation: soa(n),
            normal: soa(n),
            force_point: soa(n),
            chord: soa(n),
            area: vec![0.0; n],
            core: vec![0.0; n],
            strip: strip.to_vec(),
            chord_index: vec![0; n],
            n_strips: 0,
            trailing,
            component: Vec::new(),
            component_core: Vec::new(),
            sum_row: Vec::new(),
            stretch: 1.0,
            edge_a: soa(n),
            edge_b: soa(n),
            chord_leg: Vec::new(),
        };
        let corner = |i: usize, k: usize| -> [f64; 3] {
            let o = 12 * i + 3 * k;
            [corners[o], corners[o + 1], corners[o + 2]]
        };
        for i in 0..n {
            let (la, lb, ta, tb) = (corner(i, 0), corner(i, 1), corner(i, 2), corner(i, 3));
            let mut d1 = [0.0; 3];
            let mut d2 = [0.0; 3];
            for k in 0..3 {
                d1[k] = tb[k] - la[k];
                d2[k] = lb[k] - ta[k];
            }
            let nv = [
                d1[1] * d2[2] - d1[2] * d2[1],
                d1[2] * d2[0] - d1[0] * d2[2],
                d1[0] * d2[1] - d1[1] * d2[0],
            ];
            let twice_area = norm(nv);
            let sides = [
                norm([lb[0] - la[0], lb[1] - la[1], lb[2] - la[2]]),
                norm([tb[0] - lb[0], tb[1] - lb[1], tb[2] - lb[2]]),
                norm([ta[0] - tb[0], ta[1] - tb[1], ta[2] - tb[2]]),
                norm([la[0] - ta[0], la[1] - ta[1], la[2] - ta[2]]),
            ];
            let longest = sides.iter().cloned().fold(0.0, f64::max);
            if longest == 0.0 {
                return Err(CoreError::DegeneratePanel {
                    panel: i,
                    reason: "all four corners coincide".into(),
                });
            }
            for (k, name) in [(0usize, "leading edge"), (2, "trailing edge")] {
                if sides[k] <= MIN_RELATIVE_AREA.sqrt() * longest {
                    return Err(CoreError::DegeneratePanel {
                        panel: i,
                        reason: format!(
                            "its {name} has zero length (corners coincide), so it \
                             cannot carry a bound vortex"
                        ),
                    });
                }
            }
            if 0.5 * twice_area <= MIN_RELATIVE_AREA * longest * longest {
                return Err(CoreError::DegeneratePanel {
                    panel: i,
                    reason: format!(
                        "zero area ({:.3e} m^2 for a longest side of {:.3e} m)",
                        0.5 * twice_area,
                        longest
                    ),
                });
            }
            let (fb, fc, fs) = match placement {
                Some(p) => (p[3 * i], p[3 * i + 1], p[3 * i + 2]),
                None => (0.25, 0.75, 0.5),
            };
            let mut bound_len2 = 0.0;
            let mut chord = [0.0; 3];
            for k in 0..3 {
                let a = la[k] + fb * (ta[k] - la[k]);
                let b = lb[k] + fb * (tb[k] - lb[k]);
                let ca = la[k] + fc * (ta[k] - la[k]);
                let cb = lb[k] + fc * (tb[k] - lb[k]);
                lat.bound_a[k][i] = a;
                lat.bound_b[k][i] = b;
                lat.force_point[k][i] = (1.0 - fs) * a + fs * b;
                lat.collocation[k][i] = (1.0 - fs) * ca + fs * cb;
                lat.normal[k][i] = nv[k] / twice_area;
                chord[k] = 0.5 * ((ta[k] - la[k]) + (tb[k] - lb[k]));
                bound_len2 += (b - a) * (b - a);
            }
            let along: f64 = (0..3).map(|k| chord[k] * nv[k] / twice_area).sum();
            for k in 0..3 {
                chord[k] -= along * nv[k] / twice_area;
            }
            let cn = norm(chord);
            for k in 0..3 {
                lat.chord[k][i] = chord[k] / cn;
            }
            lat.area[i] = 0.5 * twice_area;
            lat.core[i] = super::kernels::CORE_FRACTION * bound_len2.sqrt();
        }
        // Strips: count panels per strip in order of appearance (ids with no
        // gaps are fewer than the panels: refused before allocating).
        if let Some(&big) = strip.iter().find(|&&s| s >= n) {
            return Err(CoreError::InvalidArgument {
                name: "strip id",
                value: big as f64,
                rule: "strip ids must be 0..n_strips with no gaps (each below the number of panels)",
            });
        }
        let n_strips = strip.iter().max().map_or(0, |m| m + 1);
        let mut seen = vec![0usize; n_strips];
        for i in 0..n {
            lat.chord_index[i] = seen[strip[i]];
            seen[strip[i]] += 1;
        }
        if let Some(s) = seen.iter().position(|&c| c == 0) {
            return Err(CoreError::InvalidArgument {
                name: "strip id",
                value: s as f64,
                rule: "strip ids must be 0..n_strips with no gaps",
            });
        }
        lat.n_strips = n_strips;
        // Each strip's trailing-edge corners: those of its last panel.
        let mut last = vec![0usize; n_strips];
        for i in 0..n {
            if lat.chord_index[i] + 1 == seen[strip[i]] {
                last[strip[i]] = i;
            }
        }
        for i in 0..n {
            let (ta, tb) = (corner(last[strip[i]], 2), corner(last[strip[i]], 3));
            for k in 0..3 {
                lat.edge_a[k][i] = ta[k];
                lat.edge_b[k][i] = tb[k];
            }
        }
        Ok(lat)
    }

    /// The same lattice with the horseshoes of the panels flagged in
    /// `chord_legs` leaving their bound leg's ends along the strip's side
    /// edges, straight to the strip's trailing-edge corners, and only there
    /// along `trailing` to infinity: the legs of a panel whose chord is not
    /// along `trailing` (a panel turned about an axis normal to it, as a
    /// variable-sweep wing's) then stay on its own strip instead of
    /// crossing the rear panels of its neighbours. Where the chords lie
    /// along `trailing` the legs are the same lines. Fails unless there is
    /// one flag per panel, the strips' panels agree, and the lattice has one
    /// component.
    pub fn with_chord_legs(mut self, chord_legs: &[bool]) -> CoreResult<Self> {
        self.strip_flags(
            chord_legs,
            ("chord_legs", "chord_legs strip"),
            "the panels of a strip must all have chord legs or all not",
        )?;
        if !chord_legs.iter().any(|&f| f) {
            self.chord_leg.clear();
            return Ok(self);
        }
        if !self.component.is_empty() {
            return Err(CoreError::InvalidArgument {
                name: "chord_legs with components",
                value: self.component.iter().max().copied().unwrap_or(0) as f64,
                rule: "chord legs are for a lattice of one component (its surfaces seeing each other bare)",
            });
        }
        self.chord_leg = chord_legs.to_vec();
        Ok(self)
    }

    /// One flag per strip from `flags`, one per panel (`names`: the
    /// argument's and its strips' names in the errors); fails unless there
    /// is one per panel and the panels of every strip agree (`rule`).
    fn strip_flags(
        &self,
        flags: &[bool],
        names: (&'static str, &'static str),
        rule: &'static str,
    ) -> CoreResult<Vec<bool>> {
        if flags.len() != self.n {
            return Err(CoreError::Shape {
                name: names.0,
                expected: format!("{} entries (one per panel)", self.n),
                got: format!("{} entries", flags.len()),
            });
        }
        let mut strip_flag: Vec<Option<bool>> = vec![None; self.n_strips];
        for i in 0..self.n {
            let s = self.strip[i];
            match strip_flag[s] {
                Some(f) if f != flags[i] => {
                    return Err(CoreError::InvalidArgument {
                        name: names.1,
                        value: s as f64,
                        rule,
                    })
                }
                _ => strip_flag[s] = Some(flags[i]),
            }
        }
        Ok(strip_flag.into_iter().map(|f| f.unwrap_or(false)).collect())
    }

    /// Whether panel `j`'s legs follow its strip's side edges
    /// ([`Lattice::with_chord_legs`]).
    #[inline(always)]
    pub fn has_chord_legs(&self, j: usize) -> bool {
        !self.chord_leg.is_empty() && self.chord_leg[j]
    }

    /// The same lattice with each panel's normal turned by its incidence
    /// `incidence[i]` (rad, positive nose up): the panel's mean chord `c`
    /// turned about the panel's spanwise axis, `e_c = c cos(theta) - n
    /// sin(theta)` (its trailing edge away from the normal `n`), and the
    /// normal made perpendicular to it and to the bound leg `e_b`: `n' = e_c
    /// x e_b / |e_c x e_b|`, as AVL sets its normals. On a panel whose bound
    /// leg is square to its chord, `n' = n cos(theta) + c sin(theta)`. The
    /// panels themselves stay where they are: an incidence in the boundary
    /// condition only, linearized as a vortex lattice linearizes the camber
    /// (docs/physics.md section 5). Fails unless there is one finite
    /// incidence per panel with |theta| < 90 deg.
    pub fn with_incidence(mut self, incidence: &[f64]) -> CoreResult<Self> {
        check_len("incidence", incidence, self.n, 1)?;
        check_finite("incidence", incidence)?;
        check_incidence(incidence)?;
        for (i, &theta) in incidence.iter().enumerate() {
            if theta == 0.0 {
                continue;
            }
            let nv = [self.normal[0][i], self.normal[1][i], self.normal[2][i]];
            let (sn, cs) = theta.sin_cos();
            let ec: [f64; 3] = std::array::from_fn(|k| self.chord[k][i] * cs - nv[k] * sn);
            let eb: [f64; 3] = std::array::from_fn(|k| self.bound_b[k][i] - self.bound_a[k][i]);
            let big = [
                ec[1] * eb[2] - ec[2] * eb[1],
                ec[2] * eb[0] - ec[0] * eb[2],
                ec[0] * eb[1] - ec[1] * eb[0],
            ];
            let size = norm(big);
            if !(size > 0.0 && size.is_finite()) {
                return Err(CoreError::DegeneratePanel {
                    panel: i,
                    reason: "its bound leg lies along its turned chord: the incidence leaves no normal"
                        .into(),
                });
            }
            for k in 0..3 {
                self.normal[k][i] = big[k] / size;
            }
        }
        Ok(self)
    }

    /// The same lattice with its panels in components `component[i]`:
    /// the points of one component see the horseshoes of another through a
    /// finite core ([`super::kernels::horseshoe_cored`]) of radius
    /// `core_width` times each bound leg's width in the y-z plane (AVL's
    /// surfaces in different components: [`COMPONENT_CORE_WIDTH`]); within a
    /// component, the bare horseshoes. One component in all is the lattice
    /// as built. Fails unless there is one component per panel and
    /// `core_width > 0` is finite.
    pub fn with_components(mut self, component: &[u32], core_width: f64) -> CoreResult<Self> {
        if !self.chord_leg.is_empty() && component.iter().any(|&c| c != component[0]) {
            return Err(CoreError::InvalidArgument {
                name: "components with chord_legs",
                value: component.iter().max().copied().unwrap_or(0) as f64,
                rule: "chord legs are for a lattice of one component (its surfaces seeing each other bare)",
            });
        }
        if component.len() != self.n {
            return Err(CoreError::Shape {
                name: "component",
                expected: format!("{} entries (one per panel)", self.n),
                got: format!("{} entries", component.len()),
            });
        }
        if !(core_width.is_finite() && core_width > 0.0) {
            return Err(CoreError::InvalidArgument {
                name: "core_width",
                value: core_width,
                rule: "the components' core width must be a finite number > 0",
            });
        }
        if component.iter().all(|&c| c == component[0]) {
            self.component.clear();
            self.component_core.clear();
            return Ok(self);
        }
        self.component = component.to_vec();
        self.component_core = (0..self.n)
            .map(|j| {
                let dy = self.bound_b[1][j] - self.bound_a[1][j];
                let dz = self.bound_b[2][j] - self.bound_a[2][j];
                core_width * (dy * dy + dz * dz).sqrt()
            })
            .collect();
        Ok(self)
    }

    /// The same lattice with the strips of the panels flagged in `no_wake`
    /// shedding no wake (AVL's `NOWAKE`): each such strip's circulations sum
    /// to zero, the equation taking the place of its trailing-edge panel's
    /// flow tangency, so that its trailing legs cancel (a surface such as a
    /// fuselage's that carries moments but no lift of its own). Fails unless
    /// there is one flag per panel and every strip's panels agree.
    pub fn with_no_wake(mut self, no_wake: &[bool]) -> CoreResult<Self> {
        let strip_flag = self.strip_flags(
            no_wake,
            ("no_wake", "no_wake strip"),
            "the panels of a strip must all shed a wake or all not",
        )?;
        let mut last: Vec<Option<usize>> = vec![None; self.n_strips];
        for i in 0..self.n {
            let s = self.strip[i];
            // the strip's trailing-edge panel: the last from its leading edge
            if last[s].is_none_or(|k| self.chord_index[i] > self.chord_index[k]) {
                last[s] = Some(i);
            }
        }
        if !no_wake.iter().any(|&f| f) {
            self.sum_row.clear();
            return Ok(self);
        }
        self.sum_row = vec![false; self.n];
        for (s, i) in last.iter().enumerate() {
            if let (true, Some(i)) = (strip_flag[s], *i) {
                self.sum_row[i] = true;
            }
        }
        Ok(self)
    }

    /// The same lattice in a compressible stream of Mach number `mach`, by
    /// the Prandtl-Glauert rule as AVL applies it: every horseshoe's
    /// velocity is the Biot-Savart velocity of the lattice stretched along
    /// the body's x axis by `1/beta`, `beta = sqrt(1 - M^2)`, its x component
    /// divided by `beta` (the perturbation potential of the stretched,
    /// incompressible problem); the normals, the onset and the forces stay
    /// physical. Fails unless `0 <= mach < 1`.
    pub fn with_mach(mut self, mach: f64) -> CoreResult<Self> {
        if !(mach.is_finite() && (0.0..1.0).contains(&mach)) {
            return Err(CoreError::InvalidArgument {
                name: "mach",
                value: mach,
                rule: "the Prandtl-Glauert lattice needs a subsonic Mach number, 0 <= M < 1",
            });
        }
        if mach > 0.0 && (self.trailing[1].abs() > 1e-12 || self.trailing[2].abs() > 1e-12) {
            return Err(CoreError::InvalidArgument {
                name: "mach with trailing legs off the x axis",
                value: mach,
                rule: "the Prandtl-Glauert lattice stretches x: its trailing legs must run along the body's x axis",
            });
        }
        self.stretch = 1.0 / (1.0 - mach * mach).sqrt();
        Ok(self)
    }

    /// Whether each panel's row is its strip's zero-sum equation (empty:
    /// every strip sheds a wake; [`Lattice::with_no_wake`]).
    pub fn sum_rows(&self) -> &[bool] {
        &self.sum_row
    }

    /// Component of each panel (empty: one component).
    pub fn components(&self) -> &[u32] {
        &self.component
    }

    /// Number of panels.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Whether the lattice has no panels (never true for a built lattice).
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// Number of strips.
    pub fn n_strips(&self) -> usize {
        self.n_strips
    }

    /// Unit direction of the trailing legs.
    pub fn trailing(&self) -> [f64; 3] {
        self.trailing
    }

    fn aos(v: &[Vec<f64>; 3]) -> Vec<f64> {
        (0..v[0].len())
            .flat_map(|i| [v[0][i], v[1][i], v[2][i]])
            .collect()
    }

    /// Collocation points, `n x 3` row-major, m.
    pub fn collocation_points(&self) -> Vec<f64> {
        Self::aos(&self.collocation)
    }

    /// Unit normals, `n x 3`.
    pub fn normals(&self) -> Vec<f64> {
        Self::aos(&self.normal)
    }

    /// Force points (bound-leg midpoints), `n x 3`, m.
    pub fn force_points(&self) -> Vec<f64> {
        Self::aos(&self.force_point)
    }

    /// Bound-leg vectors `b - a`, `n x 3`, m.
    pub fn bound_vectors(&self) -> Vec<f64> {
        (0..self.n)
            .flat_map(|i| (0..3).map(move |k| self.bound_b[k][i] - self.bound_a[k][i]))
            .collect()
    }

    /// Bound-leg endpoints `a` and `b`, each `n x 3`, m.
    pub fn bound_legs(&self) -> (Vec<f64>, Vec<f64>) {
        (Self::aos(&self.bound_a), Self::aos(&self.bound_b))
    }

    /// Panel areas, m^2.
    pub fn areas(&self) -> &[f64] {
        &self.area
    }

    /// Strip of each panel.
    pub fn strips(&self) -> &[usize] {
        &self.strip
    }

    /// Position of each panel in its strip, from the leading edge (0).
    pub fn chord_indices(&self) -> &[usize] {
        &self.chord_index
    }
}

/// Refuse incidences that are not finite or reach 90 deg (values in rad).
/// `0 <= f_b < f_c <= 1` and `0 < f_s < 1` for every panel's placement
/// `[f_b, f_c, f_s]` ([`Lattice::new_placed`]).
pub(crate) fn check_placement(p: &[f64], n: usize) -> CoreResult<()> {
    check_len("placement", p, n, 3)?;
    check_finite("placement", p)?;
    for i in 0..n {
        let (fb, fc, fs) = (p[3 * i], p[3 * i + 1], p[3 * i + 2]);
        if !(0.0..1.0).contains(&fb) {
            return Err(CoreError::InvalidArgument {
                name: "placement bound-leg fraction f_b",
                value: fb,
                rule: "the bound leg must lie on the panel: 0 <= f_b < 1",
            });
        }
        if !(fc > fb && fc <= 1.0) {
            return Err(CoreError::InvalidArgument {
                name: "placement collocation fraction f_c",
                value: fc,
                rule: "the collocation point must lie behind the bound leg on the panel: f_b < f_c <= 1",
            });
        }
        if !(fs > 0.0 && fs < 1.0) {
            return Err(CoreError::InvalidArgument {
                name: "placement spanwise fraction f_s",
                value: fs,
                rule: "the collocation point must lie between the panel's sides: 0 < f_s < 1",
            });
        }
    }
    Ok(())
}

pub(crate) fn check_incidence(incidence: &[f64]) -> CoreResult<()> {
    check_finite("incidence", incidence)?;
    if let Some(&bad) = incidence.iter().find(|t| t.abs() >= 0.5 * std::f64::consts::PI) {
        return Err(CoreError::InvalidArgument {
            name: "incidence (rad)",
            value: bad,
            rule: "a panel's incidence must lie within (-pi/2, pi/2) rad, (-90, 90) deg",
        });
    }
    Ok(())
}
