//! The unsteady vortex lattice (docs/physics.md, section 5, the unsteady
//! lattice): a ring vortex
//! on every panel and a wake of ring vortices shed from the trailing edges
//! once per time step.
//!
//! **Rings.** The ring of a panel has its leading segment on the panel's
//! bound leg (quarter chord, as the horseshoe lattice's) and its trailing
//! segment on the next panel's bound leg in the strip; the last panel's
//! trailing segment, the *shedding line*, lies behind the trailing edge by
//! a quarter of the distance the air travels past it in one step
//! ([`SHED_FRACTION`]; the wake's first ring then starts where the vorticity
//! shed over the step is centred, and the scheme converges as the step
//! shrinks). Ring circulations `G_k` are positive by
//! the right-hand rule about the bound leg `a -> b` (a positive `G` on a
//! panel whose normal points up lifts); the spanwise segment on panel `k`'s
//! bound leg carries `G_k - G_(k-1)` (the horseshoe lattice's circulation),
//! so that `G_k` itself is the jump of the velocity potential across the
//! panel.
//!
//! **Wake.** Each strip sheds one wake ring per step. The wake's nodes live
//! in the earth frame, where the air is at rest: a prescribed wake stays
//! where it was shed, a free wake moves with the velocity that the rings and
//! the wake induce at its nodes (explicit Euler, once per step). Node row 0
//! is the shedding line of the current instant; wake ring `r` of a strip
//! joins node rows `r` and `r + 1`. After the solve at `t_n`, [`shed`]
//! convects the nodes, prepends a row and gives the new wake ring the
//! circulation of its strip's trailing-edge ring at `t_n` (the Kutta
//! condition: no vortex is left on the trailing edge once shed); at `t_(n+1)`
//! the shedding line carries `G_TE(t_n) - G_TE(t_(n+1))`, the vorticity shed
//! over the step.
//!
//! **Far wake.** Beyond `max_rows` rings the oldest row is dropped and the
//! last kept ring of each strip continues to infinity (two semi-infinite
//! filaments along its own direction): the far wake of a steady flight,
//! without the starting vortex.
//!
//! **Loads.** On each panel, the Kutta-Joukowski force of its bound
//! segment, `rho (G_k - G_(k-1)) (V_local x l_k)` at the bound leg's
//! midpoint with the local velocity of the air (onset plus every ring and
//! the wake), and the unsteady term `rho A_k n_k dG_k/dt` at its centroid,
//! `dG/dt` by the second-order backward difference of the circulations of
//! the last solves committed by [`shed`] (first order after one, zero at the
//! first solve: an impulsive start's added-mass impulse is not resolved).
//!
//! [`shed`]: UnsteadyLattice::shed

use super::kernels::{segment_smoothed, semi_infinite_smoothed, CORE_FRACTION, ON_LINE};

const INV_4PI: f64 = 0.25 * std::f64::consts::FRAC_1_PI;
use super::linear::MixedLu;
use super::Lattice;
use crate::error::{check_finite, check_len, check_points, CoreError, CoreResult};
use rayon::prelude::*;

type V3 = [f64; 3];

/// Options of the shed wake.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WakeOptions {
    /// Convect the wake with the induced velocity (free wake); otherwise
    /// it stays where it was shed in the air at rest (prescribed wake).
    pub free: bool,
    /// Core radius of the wake's filaments, m: the velocity at the wake's
    /// own nodes (from the wake and the rings) is smoothed by `h^2 / (h^2 +
    /// core^2)` at a distance `h` from each filament; on the lattice the
    /// wake's velocity is the bare one.
    pub core_radius: f64,
    /// Wake rings kept per strip; older ones collapse into the far wake.
    pub max_rows: usize,
    /// Coarsening of the wake with distance: two adjacent wake rings merge
    /// into one (their circulation weighted by area, which keeps their
    /// impulse) when the merged ring would be no longer than `coarsen`
    /// times its distance from the shedding line (0: never).
    pub coarsen: f64,
}

impl Default for WakeOptions {
    fn default() -> Self {
        Self {
            free: false,
            core_radius: 0.0,
            max_rows: 200,
            coarsen: 0.0,
        }
    }
}

/// Straight vortex filaments: finite ones `a -> b` and semi-infinite ones
/// from `a` along the unit vector `d`, with their circulations.
#[derive(Debug, Default, Clone)]
struct Filaments {
    a: Vec<V3>,
    b: Vec<V3>,
    g: Vec<f64>,
    semi_a: Vec<V3>,
    semi_d: Vec<V3>,
    semi_g: Vec<f64>,
}

impl Filaments {
    fn clear(&mut self) {
        self.a.clear();
        self.b.clear();
        self.g.clear();
        self.semi_a.clear();
        self.semi_d.clear();
        self.semi_g.clear();
    }

    fn push(&mut self, a: V3, b: V3, g: f64) {
        if g != 0.0 {
            self.a.push(a);
            self.b.push(b);
            self.g.push(g);
        }
    }

    fn len(&self) -> usize {
        self.g.len() + self.semi_g.len()
    }

    /// Add the velocity induced at every point of `points` to `out`: in
    /// parallel over blocks of points, each block's loop over the points
    /// vectorized (structure of arrays, [`crate::simd::dispatch`]).
    fn add_velocity(&self, points: &[V3], delta: f64, out: &mut [V3]) {
        if self.len() == 0 || points.is_empty() {
            return;
        }
        const BLOCK: usize = 64;
        out.par_chunks_mut(BLOCK)
            .zip(points.par_chunks(BLOCK))
            .for_each(|(o, p)| {
                let m = p.len();
                let mut px = [0.0; BLOCK];
                let mut py = [0.0; BLOCK];
                let mut pz = [0.0; BLOCK];
                for (i, q) in p.iter().enumerate() {
                    px[i] = q[0];
                    py[i] = q[1];
                    pz[i] = q[2];
                }
                let mut v = [[0.0; BLOCK]; 3];
                crate::simd::dispatch(
                    #[inline(always)]
                    || self.block_velocity(&px[..m], &py[..m], &pz[..m], delta, &mut v),
                );
                for (i, oi) in o.iter_mut().enumerate() {
                    oi[0] += v[0][i];
                    oi[1] += v[1][i];
                    oi[2] += v[2][i];
                }
            });
    }

    /// The velocity at one block of points (structure of arrays) into `v`.
    #[inline(always)]
    fn block_velocity(&self, px: &[f64], py: &[f64], pz: &[f64], delta: f64, v: &mut [[f64; 64]; 3]) {
        let m = px.len().min(py.len()).min(pz.len()).min(64);
        let [vx, vy, vz] = v;
        let (vx, vy, vz) = (&mut vx[..m], &mut vy[..m], &mut vz[..m]);
        let d2 = delta * delta;
        for ((a, b), &g) in self.a.iter().zip(&self.b).zip(&self.g) {
            let r0 = sub(*b, *a);
            let l2 = dot(r0, r0);
            let d2l2 = d2 * l2;
            for i in 0..m {
                let r1 = [px[i] - a[0], py[i] - a[1], pz[i] - a[2]];
                let r2 = [px[i] - b[0], py[i] - b[1], pz[i] - b[2]];
                let n1 = dot(r1, r1).sqrt();
                let n2 = dot(r2, r2).sqrt();
                let c = cross(r1, r2);
                let c2 = dot(c, c);
                let n12 = n1 * n2;
                let c12 = dot(r1, r2);
                // the two cancellation-free forms of segment_smoothed, selected
                let beyond = c12 >= 0.0;
                let smooth = c2 + d2l2;
                let num = if beyond {
                    (n1 + n2) * c2
                } else {
                    (n1 + n2) * (n12 - c12)
                };
                let den = if beyond {
                    n12 * (n12 + c12) * smooth
                } else {
                    n12 * smooth
                };
                // on the filament's line to round-off (a bound leg at its own
                // force point): zero, not round-off times the core's 1/delta^2
                let zero = n12 == 0.0 || c2 <= ON_LINE * n12 * n12;
                let k = if zero { 0.0 } else { g * INV_4PI * num / den };
                vx[i] += k * c[0];
                vy[i] += k * c[1];
                vz[i] += k * c[2];
            }
        }
        for ((a, d), &g) in self.semi_a.iter().zip(&self.semi_d).zip(&self.semi_g) {
            for i in 0..m {
                let u = semi_infinite_smoothed([px[i], py[i], pz[i]], *a, *d, delta);
                vx[i] += g * u[0];
                vy[i] += g * u[1];
                vz[i] += g * u[2];
            }
        }
    }

    /// The same filaments moved by `p -> R p + o`.
    fn transformed(&self, r: &[[f64; 3]; 3], o: V3, out: &mut Filaments) {
        out.clear();
        let map = |p: &V3| add(mat_vec(r, *p), o);
        out.a.extend(self.a.iter().map(map));
        out.b.extend(self.b.iter().map(map));
        out.g.extend_from_slice(&self.g);
        out.semi_a.extend(self.semi_a.iter().map(map));
        out.semi_d.extend(self.semi_d.iter().map(|d| mat_vec(r, *d)));
        out.semi_g.extend_from_slice(&self.semi_g);
    }
}

#[inline(always)]
fn add(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

#[inline(always)]
fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

#[inline(always)]
fn scale(a: V3, s: f64) -> V3 {
    [a[0] * s, a[1] * s, a[2] * s]
}

#[inline(always)]
fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline(always)]
fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[inline(always)]
fn mat_vec(m: &[[f64; 3]; 3], v: V3) -> V3 {
    [dot(m[0], v), dot(m[1], v), dot(m[2], v)]
}

#[inline(always)]
fn mat_t_vec(m: &[[f64; 3]; 3], v: V3) -> V3 {
    [
        m[0][0] * v[0] + m[1][0] * v[1] + m[2][0] * v[2],
        m[0][1] * v[0] + m[1][1] * v[1] + m[2][1] * v[2],
        m[0][2] * v[0] + m[1][2] * v[1] + m[2][2] * v[2],
    ]
}

/// The node rows of a steady wake of `rows` rings after coarsening by
/// `coarsen` ([`UnsteadyLattice::coarsen`] applied until nothing merges),
/// as the steps' travel of each node row behind the shedding line: row 0 and
/// row 1 at 0 (the newest ring of zero length), row `r` of the uncoarsened
/// wake at `r - 1`.
fn coarsened_rows(rows: usize, coarsen: f64) -> Vec<f64> {
    let mut at: Vec<f64> = (0..=rows).map(|r| r.saturating_sub(1) as f64).collect();
    if coarsen > 0.0 {
        loop {
            let before = at.len();
            let mut r = 1;
            while r + 2 < at.len() {
                if at[r + 2] - at[r] <= coarsen * at[r] {
                    at.remove(r + 1);
                }
                r += 1;
            }
            if at.len() == before {
                break;
            }
        }
    }
    at
}

/// Bytes of memory available to this process (Linux's `MemAvailable`), if
/// known.
fn available_memory() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024.0)
}

/// The state of the body and the lattice at one instant, for
/// [`UnsteadyLattice::solve`].
#[derive(Debug, Clone, Copy)]
pub struct Instant<'a> {
    /// Time, s.
    pub time: f64,
    /// Panel corners `n x 4 x 3` (`[le_a, le_b, te_a, te_b]`), m, body axes.
    pub corners: &'a [f64],
    /// Their velocities relative to the body axes (the joints' motion),
    /// `n x 4 x 3`, m/s.
    pub corner_rates: &'a [f64],
    /// Velocity of O, m/s, and angular velocity, rad/s, body axes.
    pub velocity: V3,
    pub omega: V3,
    /// Rotation from body to earth axes (`x_earth = R x_body + position`)
    /// and the position of O in the earth frame, m.
    pub rotation: [[f64; 3]; 3],
    pub position: V3,
    /// Air density, kg/m^3.
    pub density: f64,
    /// The flight's time step, s (it places the shedding line).
    pub dt: f64,
}

/// The body and the lattice at one instant of a flight whose caller owns
/// the clock ([`UnsteadyLattice::solve_flight`]): as [`Instant`] without
/// the time and the step.
#[derive(Debug, Clone, Copy)]
pub struct Pose<'a> {
    /// Panel corners `n x 4 x 3`, m, body axes, and their velocities
    /// relative to the body axes, m/s.
    pub corners: &'a [f64],
    pub corner_rates: &'a [f64],
    /// Velocity of O, m/s, and angular velocity, rad/s, body axes.
    pub velocity: V3,
    pub omega: V3,
    /// Rotation from body to earth axes and the position of O, m.
    pub rotation: [[f64; 3]; 3],
    pub position: V3,
}

impl Pose<'_> {
    fn check(&self, n: usize) -> CoreResult<()> {
        check_len("corners", self.corners, n, 12)?;
        check_len("corner_rates", self.corner_rates, n, 12)?;
        check_finite("corners", self.corners)?;
        check_finite("corner_rates", self.corner_rates)?;
        check_finite("velocity", &self.velocity)?;
        check_finite("omega", &self.omega)?;
        check_finite("position", &self.position)?;
        let rot: Vec<f64> = self.rotation.iter().flatten().copied().collect();
        check_finite("rotation", &rot)?;
        orthonormal(&self.rotation)
    }

    /// Earth-axes image of a body-axes point.
    fn earth(&self, p: V3) -> V3 {
        add(mat_vec(&self.rotation, p), self.position)
    }

    /// Velocity of panel `i`'s point with corner weights `w`, relative to
    /// the body axes.
    fn rate(&self, i: usize, w: [f64; 4]) -> V3 {
        let mut v = [0.0; 3];
        for (c, wc) in w.iter().enumerate() {
            for k in 0..3 {
                v[k] += wc * self.corner_rates[12 * i + 3 * c + k];
            }
        }
        v
    }

    /// The air's velocity relative to the body-axes point `p` moving at
    /// `rdot` relative to the body: `-(V + omega x p + rdot)`.
    fn onset(&self, p: V3, rdot: V3) -> V3 {
        scale(add(add(self.velocity, cross(self.omega, p)), rdot), -1.0)
    }
}

/// How [`UnsteadyLattice::solve_flight`] takes the circulations' rate at
/// zero body accelerations, `d/dt (b - A G)` at fixed `G`, in two parts.
///
/// * The body's motion through the wake: `sum_k w_k b(P_k) - (sum_k w_k)
///   b(P)` over the instant advanced along its rigid motion (`advanced`:
///   poses `P_k` with the instant's shape, weights `w_k`, 1/s). A
///   difference over the flight's step rather than an instantaneous
///   derivative: the wake is resolved only to its rows, and the vorticity
///   shed at the last step recedes over the next as a line a fraction of a
///   panel chord from the trailing edge's collocation points, a wash far
///   from linear within the step; its mean rate over the step is the
///   lattice's, as the shedding scheme is.
/// * The shape's motion (`shape`: the instant with the joints moved by `h`
///   seconds along their motion, the body held, and `h`): a forward
///   difference over a displacement of the lattice's points far below its
///   panels (the joints are slow against the air), both residuals `b - A G`
///   summed the same way.
#[derive(Debug, Clone)]
pub struct Rates<'a> {
    pub advanced: Vec<(Pose<'a>, f64)>,
    pub shape: Option<(Pose<'a>, f64)>,
}

/// Corner weights of the collocation point (three-quarter chord, mid-span)
/// and of the force point (the bound leg's midpoint, quarter chord).
const W_COLLOCATION: [f64; 4] = [0.125, 0.125, 0.375, 0.375];
const W_FORCE: [f64; 4] = [0.375, 0.375, 0.125, 0.125];

/// The shedding line lies this fraction of the air's travel over one step
/// behind the trailing edge (docs/physics.md, section 5, the unsteady
/// lattice).
pub const SHED_FRACTION: f64 = 0.25;

/// The unsteady vortex lattice of a fixed panel topology (the shape and the
/// motion may change every step), with its shed wake.
#[derive(Debug)]
pub struct UnsteadyLattice {
    n: usize,
    strip: Vec<usize>,
    /// Incidence of each panel's normal, rad (empty: none).
    incidence: Vec<f64>,
    /// Panels of each strip from the leading edge, and the last of each.
    strip_panels: Vec<Vec<usize>>,
    last_panel: Vec<usize>,
    options: WakeOptions,
    /// The last solve's geometry, body axes.
    lattice: Option<Lattice>,
    corners: Vec<f64>,
    /// Shedding-line ends `[a, b]` of each strip, body axes.
    shed_line: Vec<[V3; 2]>,
    /// Ring corners of each panel (front a, front b, back b, back a), body axes.
    rings: Vec<[V3; 4]>,
    system: Option<MixedLu>,
    /// Wake: node rows `(rows + 1) x n_strips x 2` (ends a, b), earth
    /// axes; ring circulations `rows x n_strips`.
    nodes: Vec<V3>,
    wake_gamma: Vec<f64>,
    rows: usize,
    /// Whether rows have been dropped into the far wake.
    far: bool,
    /// Last solve.
    time: f64,
    solved: bool,
    gamma: Vec<f64>,
    dgamma: Vec<f64>,
    force: Vec<f64>,
    force_unsteady: Vec<f64>,
    centroid: Vec<f64>,
    /// Committed circulations `(time, G)`: newest first, at most two.
    history: Vec<(f64, Vec<f64>)>,
    /// Factorizations made (one per new shape), and systems refitted (the
    /// trailing-edge rings moved by a change of speed).
    factorizations: usize,
    refits: usize,
    /// Scratch: the wake's filaments in earth axes and the rings' in body axes.
    wake_fil: Filaments,
    bound_fil: Filaments,
    /// The flight's wake without its newest ring (rows 1 on, fixed in the
    /// air over a step), earth axes, and whether it is up to date.
    committed: Filaments,
    committed_fresh: bool,
    /// Systems made so far (factored or refitted), and the one whose unit
    /// rates `units` (`n x 6`, column-major: dG/dt per unit Vdot_f and
    /// omegadot) hold.
    system_generation: u64,
    units_generation: u64,
    units: Vec<f64>,
}

impl UnsteadyLattice {
    /// A lattice of panels with `strips` (as [`Lattice::new`]) whose wake
    /// follows `options`, for a flight of `steps` time steps (used only to
    /// refuse, before allocating, a run whose wake and system would not fit
    /// in the memory available).
    pub fn new(strips: &[usize], options: WakeOptions, steps: usize) -> CoreResult<Self> {
        let n = strips.len();
        if n == 0 {
            return Err(CoreError::Shape {
                name: "strips",
                expected: "at least one panel".into(),
                got: "0 panels".into(),
            });
        }
        if !(options.coarsen.is_finite() && (0.0..=1.0).contains(&options.coarsen)) {
            return Err(CoreError::InvalidArgument {
                name: "coarsen",
                value: options.coarsen,
                rule: "the wake's coarsening must be within [0, 1] (0: never)",
            });
        }
        if !(options.core_radius.is_finite() && options.core_radius >= 0.0) {
            return Err(CoreError::InvalidArgument {
                name: "core_radius",
                value: options.core_radius,
                rule: "the wake's core radius must be finite and >= 0 m",
            });
        }
        if let Some(&big) = strips.iter().find(|&&s| s >= n) {
            return Err(CoreError::InvalidArgument {
                name: "strip id",
                value: big as f64,
                rule: "strip ids must be 0..n_strips with no gaps (each below the number of panels)",
            });
        }
        let n_strips = strips.iter().max().map_or(0, |m| m + 1);
        let mut strip_panels = vec![Vec::new(); n_strips];
        for (k, &s) in strips.iter().enumerate() {
            strip_panels[s].push(k);
        }
        if let Some(s) = strip_panels.iter().position(|p| p.is_empty()) {
            return Err(CoreError::InvalidArgument {
                name: "strip id",
                value: s as f64,
                rule: "strip ids must be 0..n_strips with no gaps",
            });
        }
        let last_panel: Vec<usize> = strip_panels
            .iter()
            .map(|p| p.last().copied().unwrap_or(0))
            .collect();
        let rows = if options.max_rows > 0 {
            options.max_rows.min(steps)
        } else {
            steps
        };
        let nf = n as f64;
        let wake_rings = rows as f64 * n_strips as f64;
        // matrix (f64) + f32 factors; wake nodes and circulations; the
        // filaments of the wake in earth axes (3 per ring, 7 numbers each)
        // and the free wake's node velocities
        let bytes = 12.0 * nf * nf
            + wake_rings * (2.0 * 24.0 + 8.0)
            + wake_rings * 3.0 * 56.0
            + if options.free { wake_rings * 48.0 } else { 0.0 };
        if let Some(avail) = available_memory() {
            if bytes > 0.8 * avail {
                return Err(CoreError::TooLarge {
                    what: format!(
                        "an unsteady lattice of {n} panels and {n_strips} strips with a wake of \
                         {rows} rows"
                    ),
                    bytes,
                    available: avail,
                });
            }
        }
        Ok(Self {
            n,
            strip: strips.to_vec(),
            incidence: Vec::new(),
            strip_panels,
            last_panel,
            options,
            lattice: None,
            corners: Vec::new(),
            shed_line: vec![[[0.0; 3]; 2]; n_strips],
            rings: vec![[[0.0; 3]; 4]; n],
            system: None,
            nodes: Vec::new(),
            wake_gamma: Vec::new(),
            rows: 0,
            far: false,
            time: f64::NEG_INFINITY,
            solved: false,
            gamma: vec![0.0; n],
            dgamma: vec![0.0; n],
            force: vec![0.0; 3 * n],
            force_unsteady: vec![0.0; 3 * n],
            centroid: vec![0.0; 3 * n],
            history: Vec::new(),
            factorizations: 0,
            refits: 0,
            wake_fil: Filaments::default(),
            bound_fil: Filaments::default(),
            committed: Filaments::default(),
            committed_fresh: false,
            system_generation: 0,
            units_generation: u64::MAX,
            units: Vec::new(),
        })
    }

    /// The same lattice with each panel's normal turned by `incidence`
    /// (rad, see [`Lattice::with_incidence`]).
    pub fn with_incidence(mut self, incidence: &[f64]) -> CoreResult<Self> {
        check_len("incidence", incidence, self.n, 1)?;
        super::lattice::check_incidence(incidence)?;
        self.incidence = incidence.to_vec();
        self.lattice = None;
        Ok(self)
    }

    /// Number of panels.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Whether the lattice has no panels (never: refused at construction).
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// Number of strips (each sheds one wake ring per step).
    pub fn n_strips(&self) -> usize {
        self.strip_panels.len()
    }

    /// Wake rings per strip.
    pub fn wake_rows(&self) -> usize {
        self.rows
    }

    /// Whether the oldest rows have collapsed into the far wake.
    pub fn has_far_wake(&self) -> bool {
        self.far
    }

    /// Shapes factored so far.
    pub fn factorizations(&self) -> usize {
        self.factorizations
    }

    /// Systems refitted with borrowed factors (the shape held, the
    /// shedding lines moved).
    pub fn refits(&self) -> usize {
        self.refits
    }

    /// The options the wake follows.
    pub fn options(&self) -> WakeOptions {
        self.options
    }

    /// Ring circulations of the last solve, m^2/s.
    pub fn gamma(&self) -> &[f64] {
        &self.gamma
    }

    /// Their time derivative, m^2/s^2.
    pub fn gamma_rate(&self) -> &[f64] {
        &self.dgamma
    }

    /// Kutta-Joukowski forces on the bound segments (`n x 3`, N, body axes),
    /// at the bound legs' midpoints.
    pub fn forces(&self) -> &[f64] {
        &self.force
    }

    /// The unsteady forces `rho A n dG/dt` (`n x 3`, N, body axes), at the
    /// panel centroids.
    pub fn unsteady_forces(&self) -> &[f64] {
        &self.force_unsteady
    }

    /// Panel centroids (mean of the corners), `n x 3`, body axes.
    pub fn centroids(&self) -> &[f64] {
        &self.centroid
    }

    /// The lattice of the last solve (its bound legs, force points, normals).
    pub fn lattice(&self) -> Option<&Lattice> {
        self.lattice.as_ref()
    }

    /// Wake nodes `(rows + 1) x n_strips x 2 x 3`, earth axes, m (row 0 the
    /// shedding line of the last solve).
    pub fn wake_nodes(&self) -> Vec<f64> {
        self.nodes.iter().flat_map(|p| p.iter().copied()).collect()
    }

    /// Wake ring circulations, `rows x n_strips`, m^2/s.
    pub fn wake_gamma(&self) -> &[f64] {
        &self.wake_gamma
    }

    fn node(&self, row: usize, strip: usize, side: usize) -> V3 {
        self.nodes[(row * self.n_strips() + strip) * 2 + side]
    }

    /// Pose the lattice at `corners` (the panels' geometry; whether it
    /// changed).
    fn pose(&mut self, corners: &[f64]) -> CoreResult<bool> {
        if self.lattice.is_some() && self.corners == corners {
            return Ok(false);
        }
        let lat = Lattice::new(corners, &self.strip, [-1.0, 0.0, 0.0])?;
        let lat = if self.incidence.is_empty() {
            lat
        } else {
            lat.with_incidence(&self.incidence)?
        };
        for i in 0..self.n {
            for k in 0..3 {
                self.centroid[3 * i + k] = 0.25 * (0..4).map(|c| corners[12 * i + 3 * c + k]).sum::<f64>();
            }
        }
        self.lattice = Some(lat);
        self.corners.clear();
        self.corners.extend_from_slice(corners);
        Ok(true)
    }

    /// Where each strip's shedding line lies behind its trailing edge's
    /// ends at `pose`, over a step of `dt` (body axes): a quarter of the
    /// air's travel past them ([`SHED_FRACTION`]).
    pub fn shed_offsets(&self, pose: &Pose<'_>, dt: f64) -> CoreResult<Vec<[V3; 2]>> {
        pose.check(self.n)?;
        Ok(self
            .last_panel
            .iter()
            .map(|&last| {
                [0, 1].map(|side| {
                    let o = 12 * last + 3 * (2 + side);
                    let at = |v: &[f64]| [v[o], v[o + 1], v[o + 2]];
                    let air = pose.onset(at(pose.corners), at(pose.corner_rates));
                    scale(air, SHED_FRACTION * dt)
                })
            })
            .collect())
    }

    /// Pose the lattice at `corners` with each strip's shedding line at its
    /// trailing edge's ends plus `offsets`; factor the ring system of a new
    /// shape, refit that of moved shedding lines.
    fn place(&mut self, corners: &[f64], offsets: &[[V3; 2]]) -> CoreResult<()> {
        if offsets.len() != self.n_strips() {
            return Err(CoreError::Shape {
                name: "shedding offsets",
                expected: format!("{} strips", self.n_strips()),
                got: format!("{}", offsets.len()),
            });
        }
        check_finite(
            "shedding offsets",
            &offsets.iter().flatten().flatten().copied().collect::<Vec<_>>(),
        )?;
        let moved = self.pose(corners)?;
        let posed = self.lattice.take().ok_or_else(not_posed)?;
        let mut line_moved = moved;
        for (s, &last) in self.last_panel.iter().enumerate() {
            for side in 0..2 {
                let o = 12 * last + 3 * (2 + side);
                let te = [corners[o], corners[o + 1], corners[o + 2]];
                let p = add(te, offsets[s][side]);
                if p != self.shed_line[s][side] {
                    self.shed_line[s][side] = p;
                    line_moved = true;
                }
            }
        }
        let made = if moved || self.system.is_none() {
            self.update_rings(&posed);
            let a = self.ring_matrix(&posed);
            MixedLu::new(a, self.n).map(|sys| {
                self.system = Some(sys);
                self.factorizations += 1;
                self.system_generation += 1;
            })
        } else if line_moved {
            // only the trailing-edge rings changed: their columns anew, the
            // factors of the last shape borrowed (refined, factored afresh
            // only when they no longer carry the solve)
            self.update_rings(&posed);
            let (mut a, factors) = self.system.take().ok_or_else(not_posed)?.into_parts();
            let delta = CORE_FRACTION * mean_bound_length(&posed);
            for &j in &self.last_panel {
                self.ring_column(&posed, delta, j, &mut a[j * self.n..(j + 1) * self.n]);
            }
            MixedLu::refit(a, factors).map(|sys| {
                self.system = Some(sys);
                self.refits += 1;
                self.system_generation += 1;
            })
        } else {
            Ok(())
        };
        if made.is_err() {
            self.system = None;
            self.corners.clear(); // pose afresh next time
        }
        self.lattice = Some(posed);
        made
    }

    /// The rings' corners (front a, front b, back b, back a) from the
    /// lattice's bound legs and the shedding lines.
    fn update_rings(&mut self, lat: &Lattice) {
        self.rings = self.rings_of(lat, &self.shed_line);
    }

    /// The rings of `lat` with the shedding lines `shed_line`.
    fn rings_of(&self, lat: &Lattice, shed_line: &[[V3; 2]]) -> Vec<[V3; 4]> {
        let at = |soa: &[Vec<f64>; 3], k: usize| [soa[0][k], soa[1][k], soa[2][k]];
        (0..self.n)
            .map(|i| {
                let s = self.strip[i];
                let c = lat.chord_index[i];
                let panels = &self.strip_panels[s];
                let (ba, bb) = if c + 1 < panels.len() {
                    let j = panels[c + 1];
                    (at(&lat.bound_a, j), at(&lat.bound_b, j))
                } else {
                    (shed_line[s][0], shed_line[s][1])
                };
                [at(&lat.bound_a, i), at(&lat.bound_b, i), bb, ba]
            })
            .collect()
    }

    /// Column-major normal-wash matrix of the rings at the collocation points.
    fn ring_matrix(&self, lat: &Lattice) -> Vec<f64> {
        let n = self.n;
        let mut a = vec![0.0; n * n];
        let delta = CORE_FRACTION * mean_bound_length(lat);
        a.par_chunks_mut(n)
            .enumerate()
            .for_each(|(j, col)| self.ring_column(lat, delta, j, col));
        a
    }

    /// Column `j` of the normal-wash matrix: ring `j` at every collocation
    /// point (`delta`: the rings' cut-off core, m).
    fn ring_column(&self, lat: &Lattice, delta: f64, j: usize, col: &mut [f64]) {
        let r = &self.rings[j];
        for (i, out) in col.iter_mut().enumerate() {
            let p = [
                lat.collocation[0][i],
                lat.collocation[1][i],
                lat.collocation[2][i],
            ];
            let nv = [lat.normal[0][i], lat.normal[1][i], lat.normal[2][i]];
            let mut v = [0.0; 3];
            for k in 0..4 {
                v = add(v, segment_smoothed(p, r[k], r[(k + 1) % 4], delta));
            }
            *out = dot(v, nv);
        }
    }

    /// The rings' net filaments with circulations `gamma`, body axes.
    fn bound_filaments(&self, gamma: &[f64], out: &mut Filaments) {
        self.bound_filaments_of(&self.rings, gamma, out);
    }

    /// The net filaments of `rings` with circulations `gamma`.
    fn bound_filaments_of(&self, rings: &[[V3; 4]], gamma: &[f64], out: &mut Filaments) {
        out.clear();
        for (panels, &last) in self.strip_panels.iter().zip(&self.last_panel) {
            let mut ahead = 0.0;
            for &i in panels {
                let r = rings[i];
                out.push(r[0], r[1], gamma[i] - ahead); // bound leg
                out.push(r[1], r[2], gamma[i]); // side b, downstream
                out.push(r[3], r[0], gamma[i]); // side a, upstream
                ahead = gamma[i];
            }
            let r = rings[last];
            out.push(r[2], r[3], gamma[last]); // the shedding line, b -> a
        }
    }

    /// The wake's net filaments, earth axes, into `self.wake_fil`.
    fn wake_filaments(&mut self) {
        let mut fil = std::mem::take(&mut self.wake_fil);
        self.wake_filaments_into(&mut fil);
        self.wake_fil = fil;
    }

    /// The wake's net filaments, earth axes, into `fil`.
    fn wake_filaments_into(&self, fil: &mut Filaments) {
        self.wake_filaments_part(None, true, true, fil);
    }

    /// Part of the wake's net filaments, earth axes, into `fil`: with
    /// `newest` the newest ring's front and sides (those that follow node
    /// row 0, here `row0` if given, `2 n_strips` nodes), with `rest`
    /// everything else (fixed in the air between two sheddings).
    fn wake_filaments_part(&self, row0: Option<&[V3]>, newest: bool, rest: bool, fil: &mut Filaments) {
        fil.clear();
        let ns = self.n_strips();
        let g = |r: usize, s: usize| self.wake_gamma[r * ns + s];
        let node = |r: usize, s: usize, side: usize| match row0 {
            Some(p) if r == 0 => p[2 * s + side],
            _ => self.node(r, s, side),
        };
        for s in 0..ns {
            for r in 0..self.rows {
                if (r == 0 && !newest) || (r > 0 && !rest) {
                    continue;
                }
                let (a0, b0) = (node(r, s, 0), node(r, s, 1));
                let (a1, b1) = (node(r + 1, s, 0), node(r + 1, s, 1));
                let before = if r == 0 { 0.0 } else { g(r - 1, s) };
                fil.push(a0, b0, g(r, s) - before); // front, a -> b
                fil.push(b0, b1, g(r, s)); // side b, downstream
                fil.push(a1, a0, g(r, s)); // side a, upstream
            }
            if self.rows > 0 && rest {
                let r = self.rows;
                let (a, b) = (self.node(r, s, 0), self.node(r, s, 1));
                let last = g(r - 1, s);
                if self.far {
                    // the last ring continues to infinity along its own sides
                    let da = sub(a, self.node(r - 1, s, 0));
                    let db = sub(b, self.node(r - 1, s, 1));
                    let d = add(da, db);
                    let dn = dot(d, d).sqrt();
                    if dn > 0.0 && last != 0.0 {
                        let d = scale(d, 1.0 / dn);
                        fil.semi_a.push(b);
                        fil.semi_d.push(d);
                        fil.semi_g.push(last);
                        fil.semi_a.push(a);
                        fil.semi_d.push(d);
                        fil.semi_g.push(-last);
                    }
                } else {
                    fil.push(b, a, last); // back of the last ring, b -> a
                }
            }
        }
    }

    /// Solve the lattice at `inst`, with the wake shed so far: the ring
    /// circulations, their rate and the panel forces.
    pub fn solve(&mut self, inst: &Instant<'_>) -> CoreResult<()> {
        let n = self.n;
        let pose = Pose {
            corners: inst.corners,
            corner_rates: inst.corner_rates,
            velocity: inst.velocity,
            omega: inst.omega,
            rotation: inst.rotation,
            position: inst.position,
        };
        pose.check(n)?;
        check_air(inst.density)?;
        if !inst.time.is_finite() {
            return Err(CoreError::InvalidArgument {
                name: "time",
                value: inst.time,
                rule: "the time must be finite",
            });
        }
        if let Some((t_last, _)) = self.history.first() {
            if inst.time <= *t_last {
                return Err(CoreError::InvalidArgument {
                    name: "time",
                    value: inst.time,
                    rule: "each solve must come after the last step shed (times increasing)",
                });
            }
        }
        if !(inst.dt.is_finite() && inst.dt > 0.0) {
            return Err(CoreError::InvalidArgument {
                name: "dt",
                value: inst.dt,
                rule: "the time step must be finite and > 0 s",
            });
        }
        let offsets = self.shed_offsets(&pose, inst.dt)?;
        self.place(inst.corners, &offsets)?;
        let ns = self.n_strips();
        let posed = self.lattice.take().ok_or_else(not_posed)?;
        // node row 0: the shedding line now, earth axes
        if self.nodes.is_empty() {
            self.nodes = vec![[0.0; 3]; 2 * ns];
        }
        for s in 0..ns {
            for side in 0..2 {
                self.nodes[s * 2 + side] =
                    add(mat_vec(&inst.rotation, self.shed_line[s][side]), inst.position);
            }
        }
        self.wake_filaments();
        let lat = &posed;
        let pts =
            |soa: &[Vec<f64>; 3]| -> Vec<V3> { (0..n).map(|i| [soa[0][i], soa[1][i], soa[2][i]]).collect() };
        let colloc = pts(&lat.collocation);
        let fpts = pts(&lat.force_point);
        let normal = pts(&lat.normal);
        let bound_l: Vec<V3> = (0..n)
            .map(|i| {
                [
                    lat.bound_b[0][i] - lat.bound_a[0][i],
                    lat.bound_b[1][i] - lat.bound_a[1][i],
                    lat.bound_b[2][i] - lat.bound_a[2][i],
                ]
            })
            .collect();
        let area = lat.area.clone();
        let delta_bound = CORE_FRACTION * mean_bound_length(lat);
        // air velocity relative to the points, body axes: -(V + omega x r + rdot)
        let rate = |i: usize, w: [f64; 4]| pose.rate(i, w);
        let onset = |p: V3, rdot: V3| pose.onset(p, rdot);
        let (w_col, w_force) = (W_COLLOCATION, W_FORCE);
        let wake_at = |points: &[V3], fil: &Filaments, delta: f64| -> Vec<V3> {
            let earth: Vec<V3> = points
                .iter()
                .map(|p| add(mat_vec(&inst.rotation, *p), inst.position))
                .collect();
            let mut v = vec![[0.0; 3]; points.len()];
            fil.add_velocity(&earth, delta, &mut v);
            v.iter().map(|u| mat_t_vec(&inst.rotation, *u)).collect()
        };
        // the wake's core smooths its own roll-up; on the lattice its
        // velocity is the bare one, cut off like the rings' (a core there
        // would weaken the vorticity just shed, next to the trailing edge)
        let wake_c = wake_at(&colloc, &self.wake_fil, delta_bound);
        let mut rhs: Vec<f64> = (0..n)
            .map(|i| -dot(add(onset(colloc[i], rate(i, w_col)), wake_c[i]), normal[i]))
            .collect();
        self.system
            .as_ref()
            .ok_or_else(not_posed)?
            .solve_in_place(&mut rhs, 1);
        let gamma = rhs;
        check_finite("circulation", &gamma)?;
        // dG/dt from the committed history
        let t = inst.time;
        match self.history.as_slice() {
            [] => self.dgamma.iter_mut().for_each(|d| *d = 0.0),
            [(t1, g1)] => {
                let h = t - t1;
                for i in 0..n {
                    self.dgamma[i] = (gamma[i] - g1[i]) / h;
                }
            }
            [(t1, g1), (t2, g2), ..] => {
                let h1 = t - t1;
                let h2 = t1 - t2;
                let c0 = (2.0 * h1 + h2) / (h1 * (h1 + h2));
                let c1 = (h1 + h2) / (h1 * h2);
                let c2 = h1 / (h2 * (h1 + h2));
                for i in 0..n {
                    self.dgamma[i] = c0 * gamma[i] - c1 * g1[i] + c2 * g2[i];
                }
            }
        }
        // local velocity at the force points: onset, rings, wake
        let mut bf = std::mem::take(&mut self.bound_fil);
        self.bound_filaments(&gamma, &mut bf);
        let mut v_local = vec![[0.0; 3]; n];
        bf.add_velocity(&fpts, delta_bound, &mut v_local);
        self.bound_fil = bf;
        let wake_f = wake_at(&fpts, &self.wake_fil, delta_bound);
        let mut ahead = vec![0.0; n];
        let mut ahead_rate = vec![0.0; n];
        for panels in &self.strip_panels {
            for w in panels.windows(2) {
                ahead[w[1]] = gamma[w[0]];
                ahead_rate[w[1]] = self.dgamma[w[0]];
            }
        }
        for i in 0..n {
            let v = add(add(v_local[i], wake_f[i]), onset(fpts[i], rate(i, w_force)));
            let f = scale(cross(v, bound_l[i]), inst.density * (gamma[i] - ahead[i]));
            // the potential jump over the panel: the ring ahead's over its
            // first quarter (up to the bound leg), its own ring's behind
            let jump_rate = 0.25 * ahead_rate[i] + 0.75 * self.dgamma[i];
            let fu = scale(normal[i], inst.density * area[i] * jump_rate);
            self.force[3 * i..3 * i + 3].copy_from_slice(&f);
            self.force_unsteady[3 * i..3 * i + 3].copy_from_slice(&fu);
        }
        self.gamma = gamma;
        self.time = t;
        self.solved = true;
        self.lattice = Some(posed);
        Ok(())
    }

    /// Commit the last solve and shed its wake over a step of `dt` seconds:
    /// a free wake's nodes move with the induced velocity of that solve,
    /// a row of wake rings carrying the trailing-edge circulations is
    /// added, and rows beyond `max_rows` collapse into the far wake.
    pub fn shed(&mut self, dt: f64, rotation: &[[f64; 3]; 3], position: V3) -> CoreResult<()> {
        if !self.solved {
            return Err(CoreError::InvalidArgument {
                name: "solve",
                value: self.time,
                rule: "shed follows a solve: solve the lattice at this instant first (value: the last solve's time)",
            });
        }
        if !(dt.is_finite() && dt > 0.0) {
            return Err(CoreError::InvalidArgument {
                name: "dt",
                value: dt,
                rule: "the time step must be finite and > 0 s",
            });
        }
        let ns = self.n_strips();
        if self.options.free {
            // the rings in earth axes, then the velocity at every node (the
            // wake's filaments made afresh: a flight's solves keep them apart)
            self.wake_filaments();
            let mut bf = Filaments::default();
            let mut bound = std::mem::take(&mut self.bound_fil);
            self.bound_filaments(&self.gamma.clone(), &mut bound);
            bound.transformed(rotation, position, &mut bf);
            self.bound_fil = bound;
            let delta = self.options.core_radius;
            let mut v = vec![[0.0; 3]; self.nodes.len()];
            bf.add_velocity(&self.nodes, delta, &mut v);
            self.wake_fil.add_velocity(&self.nodes, delta, &mut v);
            check_finite("wake velocity", &v.iter().flatten().copied().collect::<Vec<_>>())?;
            for (p, u) in self.nodes.iter_mut().zip(&v) {
                *p = add(*p, scale(*u, dt));
            }
        }
        // prepend a node row (set to the shedding line at the next solve)
        let row0: Vec<V3> = self.nodes[..2 * ns].to_vec();
        self.nodes.splice(0..0, row0);
        let te: Vec<f64> = self.last_panel.iter().map(|&last| self.gamma[last]).collect();
        self.wake_gamma.splice(0..0, te);
        self.rows += 1;
        if self.options.coarsen > 0.0 {
            self.coarsen();
        }
        let max = self.options.max_rows;
        if max > 0 && self.rows > max {
            self.rows = max;
            self.nodes.truncate((max + 1) * 2 * ns);
            self.wake_gamma.truncate(max * ns);
            self.far = true;
        }
        self.history.insert(0, (self.time, self.gamma.clone()));
        self.history.truncate(2);
        self.solved = false;
        self.committed_fresh = false;
        Ok(())
    }

    // ----- The wake as the state of a flight (crate::aero::unsteady) -----

    /// Start a flight's wake as that of a steady flight at `pose` flown
    /// forever: `rows` rings per strip (at most `max_rows`, coarsened as the
    /// options say, then the far wake) along the paths of the shedding
    /// lines' ends over steps of `dt`, each carrying its strip's
    /// trailing-edge circulation, solved together with the rings; the
    /// newest ring of zero length, as just after a [`Self::shed`].
    /// Replaces any wake.
    pub fn start_steady(
        &mut self,
        pose: &Pose<'_>,
        offsets: &[[V3; 2]],
        dt: f64,
        rows: usize,
    ) -> CoreResult<()> {
        pose.check(self.n)?;
        if !(dt.is_finite() && dt > 0.0) {
            return Err(CoreError::InvalidArgument {
                name: "dt",
                value: dt,
                rule: "the time step must be finite and > 0 s",
            });
        }
        if self.options.max_rows == 1 {
            return Err(CoreError::InvalidArgument {
                name: "max_rows",
                value: 1.0,
                rule: "a flight's wake keeps 0 (all) or at least 2 rings per strip",
            });
        }
        // the shedding lines first (the wake's nodes start on them)
        self.place(pose.corners, offsets)?;
        let n = self.n;
        let ns = self.n_strips();
        let max = self.options.max_rows;
        let rows = if max > 0 { rows.min(max) } else { rows }.max(2);
        // node rows along the straight paths of the shedding lines' ends,
        // `steps[r]` steps' travel behind them, coarsened as a flight would
        // have (the merges decided on the steps, whole numbers, so that the
        // wake is a smooth function of the state)
        let steps = coarsened_rows(rows, self.options.coarsen);
        let rows = steps.len() - 1;
        let mut nodes = vec![[0.0; 3]; (rows + 1) * 2 * ns];
        for s in 0..ns {
            for side in 0..2 {
                let o = 12 * self.last_panel[s] + 3 * (2 + side);
                let rdot = [
                    pose.corner_rates[o],
                    pose.corner_rates[o + 1],
                    pose.corner_rates[o + 2],
                ];
                let p = self.shed_line[s][side];
                let u = mat_vec(&pose.rotation, scale(pose.onset(p, rdot), -1.0));
                let e = pose.earth(p);
                for (r, &k) in steps.iter().enumerate() {
                    nodes[(r * ns + s) * 2 + side] = sub(e, scale(u, k * dt));
                }
            }
        }
        self.nodes = nodes;
        self.rows = rows;
        self.wake_gamma = vec![0.0; rows * ns];
        self.far = true;
        let lat = self.lattice.take().ok_or_else(not_posed)?;
        // the rings and their wake in one system: each strip's wake rings at
        // unit circulation added to its trailing-edge ring's column
        let mut a = self.ring_matrix(&lat);
        let delta = CORE_FRACTION * mean_bound_length(&lat);
        let colloc: Vec<V3> = (0..n).map(|i| [0, 1, 2].map(|d| lat.collocation[d][i])).collect();
        let normal: Vec<V3> = (0..n).map(|i| [0, 1, 2].map(|d| lat.normal[d][i])).collect();
        self.lattice = Some(lat);
        let colloc_earth: Vec<V3> = colloc.iter().map(|p| pose.earth(*p)).collect();
        let mut fil = Filaments::default();
        for s in 0..ns {
            self.wake_gamma.iter_mut().for_each(|g| *g = 0.0);
            for r in 0..self.rows {
                self.wake_gamma[r * ns + s] = 1.0;
            }
            self.wake_filaments_into(&mut fil);
            let mut v = vec![[0.0; 3]; n];
            fil.add_velocity(&colloc_earth, delta, &mut v);
            let j = self.last_panel[s];
            for i in 0..n {
                a[j * n + i] += dot(mat_t_vec(&pose.rotation, v[i]), normal[i]);
            }
        }
        let system = MixedLu::new(a, n)?;
        let mut g: Vec<f64> = (0..n)
            .map(|i| -dot(pose.onset(colloc[i], pose.rate(i, W_COLLOCATION)), normal[i]))
            .collect();
        system.solve_in_place(&mut g, 1);
        check_finite("circulation", &g)?;
        for r in 0..self.rows {
            for s in 0..ns {
                self.wake_gamma[r * ns + s] = g[self.last_panel[s]];
            }
        }
        self.gamma = g;
        self.history.clear();
        self.committed_fresh = false;
        self.solved = false;
        Ok(())
    }

    /// Solve the lattice at `pose` in a flight whose caller advances the
    /// wake ([`Self::start_steady`], then [`Self::shed`] once per accepted
    /// step). The wake's rows 1 on stay where the last shedding left them,
    /// fixed in the air; its newest ring joins them to this instant's
    /// shedding lines (each strip's trailing edge plus `offsets`, body axes,
    /// held over a step; see [`Self::shed_offsets`]) with the trailing-edge
    /// circulations of the last step, so that the vorticity shed since lies
    /// on the shedding lines. Gives the ring circulations ([`Self::gamma`]).
    ///
    /// With `rates`, also the Kutta-Joukowski forces ([`Self::forces`]), the
    /// circulations' rate at zero body accelerations ([`Self::gamma_rate`];
    /// [`Self::unsteady_forces`] its unsteady term) and per unit body
    /// acceleration ([`Self::unit_rates`]), from `A dG/dt = d/dt (b - A G)`
    /// at fixed `G` solved with this instant's system ([`Rates`] says how
    /// each part of the derivative is taken). Without, the circulations
    /// alone (what a shedding needs): the rates and the forces keep their
    /// last values.
    pub fn solve_flight(
        &mut self,
        pose: &Pose<'_>,
        offsets: &[[V3; 2]],
        density: f64,
        rates: Option<&Rates<'_>>,
    ) -> CoreResult<()> {
        pose.check(self.n)?;
        check_air(density)?;
        if let Some(r) = rates {
            for (p, w) in &r.advanced {
                p.check(self.n)?;
                check_finite("advanced pose weight", &[*w])?;
                if p.corners != pose.corners {
                    return Err(CoreError::InvalidArgument {
                        name: "advanced pose",
                        value: 0.0,
                        rule: "an advanced pose moves the body only: its corners must be the instant's",
                    });
                }
            }
            if let Some((p, h)) = &r.shape {
                p.check(self.n)?;
                if !(h.is_finite() && *h > 0.0) {
                    return Err(CoreError::InvalidArgument {
                        name: "h",
                        value: *h,
                        rule: "the step of the shape's difference must be finite and > 0 s",
                    });
                }
            }
        }
        if self.rows < 2 {
            return Err(CoreError::InvalidArgument {
                name: "wake rows",
                value: self.rows as f64,
                rule: "a flight's wake must be started (start_steady) before it is solved",
            });
        }
        self.solved = false;
        self.place(pose.corners, offsets)?;
        let lat = self.lattice.take().ok_or_else(not_posed)?;
        let result = self.solve_flight_posed(&lat, pose, offsets, density, rates);
        self.lattice = Some(lat);
        result
    }

    /// The geometry of an instant whose shape may differ from the posed
    /// one: its collocation points and normals, its rings if its shape
    /// differs, and its shedding lines (body axes).
    #[allow(clippy::type_complexity)]
    fn geometry_of(
        &self,
        lat: &Lattice,
        ps: &Pose<'_>,
        offsets: &[[V3; 2]],
    ) -> CoreResult<(Vec<V3>, Vec<V3>, Option<Vec<[V3; 4]>>, Vec<[V3; 2]>)> {
        let n = self.n;
        let soa = |l: &Lattice, a: fn(&Lattice) -> &[Vec<f64>; 3]| -> Vec<V3> {
            let v = a(l);
            (0..n).map(|i| [v[0][i], v[1][i], v[2][i]]).collect()
        };
        if ps.corners == self.corners.as_slice() {
            return Ok((
                soa(lat, |l| &l.collocation),
                soa(lat, |l| &l.normal),
                None,
                self.shed_line.clone(),
            ));
        }
        let mut ls = Lattice::new(ps.corners, &self.strip, [-1.0, 0.0, 0.0])?;
        if !self.incidence.is_empty() {
            ls = ls.with_incidence(&self.incidence)?;
        }
        let line: Vec<[V3; 2]> = self
            .last_panel
            .iter()
            .zip(offsets)
            .map(|(&last, off)| {
                [0, 1].map(|side| {
                    let o = 12 * last + 3 * (2 + side);
                    add([ps.corners[o], ps.corners[o + 1], ps.corners[o + 2]], off[side])
                })
            })
            .collect();
        let rings = self.rings_of(&ls, &line);
        Ok((
            soa(&ls, |l| &l.collocation),
            soa(&ls, |l| &l.normal),
            Some(rings),
            line,
        ))
    }

    fn solve_flight_posed(
        &mut self,
        lat: &Lattice,
        pose: &Pose<'_>,
        offsets: &[[V3; 2]],
        density: f64,
        rates: Option<&Rates<'_>>,
    ) -> CoreResult<()> {
        let n = self.n;
        if !self.committed_fresh {
            let mut fil = std::mem::take(&mut self.committed);
            self.wake_filaments_part(None, false, true, &mut fil);
            self.committed = fil;
            self.committed_fresh = true;
        }
        let delta = CORE_FRACTION * mean_bound_length(lat);
        let soa = |v: &[Vec<f64>; 3]| -> Vec<V3> { (0..n).map(|i| [v[0][i], v[1][i], v[2][i]]).collect() };
        let colloc = soa(&lat.collocation);
        let normal = soa(&lat.normal);
        let fpts = soa(&lat.force_point);
        // node row 0 is this instant's shedding line (what a shed keeps)
        for (s, line) in self.shed_line.clone().iter().enumerate() {
            for side in 0..2 {
                self.nodes[2 * s + side] = pose.earth(line[side]);
            }
        }
        // the instants whose wake velocities are needed, each with its
        // points (body axes) and shedding lines: this one (collocation and
        // force points), the advanced ones, the shape's shifted ones
        struct Group<'g> {
            pose: &'g Pose<'g>,
            points: Vec<V3>,
            line: Vec<[V3; 2]>,
        }
        let mut groups: Vec<Group<'_>> = vec![Group {
            pose,
            points: if rates.is_some() {
                colloc.iter().chain(&fpts).copied().collect()
            } else {
                colloc.clone()
            },
            line: self.shed_line.clone(),
        }];
        let mut shaped = Vec::new();
        if let Some(r) = rates {
            for (p, _) in &r.advanced {
                groups.push(Group {
                    pose: p,
                    points: colloc.clone(),
                    line: self.shed_line.clone(),
                });
            }
            if let Some((ps, _)) = &r.shape {
                let (c, nr, rings, line) = self.geometry_of(lat, ps, offsets)?;
                groups.push(Group {
                    pose: ps,
                    points: c.clone(),
                    line,
                });
                shaped.push((ps, c, nr, rings));
            }
        }
        // the wake's velocity at every point, body axes of its instant: the
        // rows fixed over the step in one sum, each instant's newest ring
        let earth: Vec<V3> = groups
            .iter()
            .flat_map(|g| g.points.iter().map(|p| g.pose.earth(*p)))
            .collect();
        let mut w = vec![[0.0; 3]; earth.len()];
        self.committed.add_velocity(&earth, delta, &mut w);
        let mut fil = Filaments::default();
        let mut start = 0;
        let mut spans = Vec::with_capacity(groups.len());
        for g in &groups {
            let end = start + g.points.len();
            let row0: Vec<V3> = g.line.iter().flat_map(|l| l.map(|p| g.pose.earth(p))).collect();
            self.wake_filaments_part(Some(&row0), true, false, &mut fil);
            fil.add_velocity(&earth[start..end], delta, &mut w[start..end]);
            for u in &mut w[start..end] {
                *u = mat_t_vec(&g.pose.rotation, *u);
            }
            spans.push(start..end);
            start = end;
        }
        let system = self.system.as_ref().ok_or_else(not_posed)?;
        // the circulations
        let onset_wash = |ps: &Pose<'_>, c: &[V3], nr: &[V3], wk: &[[f64; 3]]| -> Vec<f64> {
            (0..n)
                .map(|i| -dot(add(ps.onset(c[i], ps.rate(i, W_COLLOCATION)), wk[i]), nr[i]))
                .collect()
        };
        let b_main = onset_wash(pose, &colloc, &normal, &w[..n]);
        let mut gamma = b_main.clone();
        system.solve_in_place(&mut gamma, 1);
        check_finite("circulation", &gamma)?;
        let Some(r) = rates else {
            self.gamma = gamma;
            self.solved = true;
            return Ok(());
        };
        // their rates per unit body acceleration: b = n . (V + omega x x_c + ...)
        if self.units_generation != self.system_generation {
            let mut units = vec![0.0; 6 * n];
            for i in 0..n {
                let xn = cross(colloc[i], normal[i]);
                for d in 0..3 {
                    units[d * n + i] = normal[i][d];
                    units[(3 + d) * n + i] = xn[d];
                }
            }
            system.solve_in_place(&mut units, 6);
            check_finite("unit circulation rates", &units)?;
            self.units = units;
            self.units_generation = self.system_generation;
        }
        // their rate at zero body accelerations: d/dt (b - A G) at fixed G
        let mut rate = vec![0.0; n];
        {
            // the body's motion through the wake: the weighted advanced
            // instants (the shape and the system as now)
            let mut main_weight = 0.0;
            for (k, (p, weight)) in r.advanced.iter().enumerate() {
                let b = onset_wash(p, &colloc, &normal, &w[spans[1 + k].clone()]);
                for i in 0..n {
                    rate[i] += weight * b[i];
                }
                main_weight -= weight;
            }
            for i in 0..n {
                rate[i] += main_weight * b_main[i];
            }
            // the shape's motion: a forward difference, the body held
            if let Some((_, h)) = &r.shape {
                let (ps, c, nr, rings) = &shaped[0];
                let b = onset_wash(ps, c, nr, &w[spans[1 + r.advanced.len()].clone()]);
                let (ag_moved, ag_here) = if let Some(rg) = rings {
                    // both A G by the same sum, so that their round-off cancels
                    let mut moved = vec![[0.0; 3]; n];
                    self.bound_filaments_of(rg, &gamma, &mut fil);
                    fil.add_velocity(c, delta, &mut moved);
                    let mut here = vec![[0.0; 3]; n];
                    self.bound_filaments(&gamma, &mut fil);
                    fil.add_velocity(&colloc, delta, &mut here);
                    (
                        (0..n).map(|i| dot(moved[i], nr[i])).collect::<Vec<_>>(),
                        (0..n).map(|i| dot(here[i], normal[i])).collect::<Vec<_>>(),
                    )
                } else {
                    // the same shape: the same A G (its b)
                    (b_main.clone(), b_main.clone())
                };
                for i in 0..n {
                    rate[i] += ((b[i] - ag_moved[i]) - (b_main[i] - ag_here[i])) / h;
                }
            }
            check_finite("circulation rate", &rate)?;
            system.solve_in_place(&mut rate, 1);
        }
        // Kutta-Joukowski forces with the local velocity at the force points
        self.bound_filaments(&gamma, &mut fil);
        let mut v_local = vec![[0.0; 3]; n];
        fil.add_velocity(&fpts, delta, &mut v_local);
        let mut ahead = vec![0.0; n];
        for panels in &self.strip_panels {
            for pair in panels.windows(2) {
                ahead[pair[1]] = gamma[pair[0]];
            }
        }
        let jump = self.potential_jump(&rate, 1)?;
        for i in 0..n {
            let v = add(
                add(v_local[i], w[n + i]),
                pose.onset(fpts[i], pose.rate(i, W_FORCE)),
            );
            let l = sub(
                [lat.bound_b[0][i], lat.bound_b[1][i], lat.bound_b[2][i]],
                [lat.bound_a[0][i], lat.bound_a[1][i], lat.bound_a[2][i]],
            );
            let f = scale(cross(v, l), density * (gamma[i] - ahead[i]));
            let fu = scale(normal[i], density * lat.area[i] * jump[i]);
            self.force[3 * i..3 * i + 3].copy_from_slice(&f);
            self.force_unsteady[3 * i..3 * i + 3].copy_from_slice(&fu);
        }
        self.gamma = gamma;
        self.dgamma = rate;
        self.solved = true;
        Ok(())
    }

    /// The rates of the circulations per unit body acceleration of the last
    /// [`Self::solve_flight`]: `n x 6`, column-major, columns Vdot_f then
    /// omegadot (body axes), m^2/s^2 per m/s^2 or rad/s^2.
    pub fn unit_rates(&self) -> &[f64] {
        &self.units
    }

    /// The rate of the potential jump over each panel from `k` columns of
    /// ring-circulation rates (`n x k`, column-major): a quarter of the ring
    /// ahead's (up to the bound leg) and three quarters of its own.
    pub fn potential_jump(&self, rates: &[f64], k: usize) -> CoreResult<Vec<f64>> {
        let n = self.n;
        check_len("rates", rates, n * k, 1)?;
        let mut out = vec![0.0; n * k];
        for c in 0..k {
            let (r, o) = (&rates[c * n..(c + 1) * n], &mut out[c * n..(c + 1) * n]);
            for panels in &self.strip_panels {
                let mut ahead = 0.0;
                for &i in panels {
                    o[i] = 0.25 * ahead + 0.75 * r[i];
                    ahead = r[i];
                }
            }
        }
        Ok(out)
    }

    /// The circulation of each panel's bound segment, `G_k - G_(k-1)` (the
    /// horseshoe lattice's), of the last solve.
    pub fn bound_circulation(&self) -> Vec<f64> {
        let mut out = self.gamma.clone();
        for panels in &self.strip_panels {
            for pair in panels.windows(2) {
                out[pair[1]] = self.gamma[pair[1]] - self.gamma[pair[0]];
            }
        }
        out
    }

    /// Merge adjacent wake rings where the merged ring is short against its
    /// distance from the shedding line ([`WakeOptions::coarsen`]).
    fn coarsen(&mut self) {
        let ns = self.n_strips();
        let norm = |v: V3| dot(v, v).sqrt();
        let mut r = 1;
        while r + 1 < self.rows {
            let mut dist = f64::INFINITY;
            let mut len: f64 = 0.0;
            for s in 0..ns {
                for side in 0..2 {
                    let at = self.node(r, s, side);
                    dist = dist.min(norm(sub(at, self.node(0, s, side))));
                    len = len.max(norm(sub(self.node(r + 2, s, side), at)));
                }
            }
            if len <= self.options.coarsen * dist {
                for s in 0..ns {
                    let area = |row: usize| {
                        let d1 = sub(self.node(row + 1, s, 1), self.node(row, s, 0));
                        let d2 = sub(self.node(row, s, 1), self.node(row + 1, s, 0));
                        0.5 * norm(cross(d1, d2))
                    };
                    let (a1, a2) = (area(r), area(r + 1));
                    let (g1, g2) = (self.wake_gamma[r * ns + s], self.wake_gamma[(r + 1) * ns + s]);
                    self.wake_gamma[r * ns + s] = if a1 + a2 > 0.0 {
                        (g1 * a1 + g2 * a2) / (a1 + a2)
                    } else {
                        0.5 * (g1 + g2)
                    };
                }
                self.wake_gamma.drain((r + 1) * ns..(r + 2) * ns);
                self.nodes.drain((r + 1) * 2 * ns..(r + 2) * 2 * ns);
                self.rows -= 1;
            }
            r += 1;
        }
    }

    /// Velocity induced by the rings (last solve) and the wake at `points`
    /// (`m x 3`, earth axes), m/s, earth axes: the wake's own field, for
    /// figures and checks. Uses the wake's core radius.
    pub fn induced_velocity(
        &self,
        points: &[f64],
        rotation: &[[f64; 3]; 3],
        position: V3,
    ) -> CoreResult<Vec<f64>> {
        check_points("points", points)?;
        let p: Vec<V3> = points.chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
        let mut v = vec![[0.0; 3]; p.len()];
        if self.lattice.is_some() {
            let mut body = Filaments::default();
            self.bound_filaments(&self.gamma, &mut body);
            let mut earth = Filaments::default();
            body.transformed(rotation, position, &mut earth);
            earth.add_velocity(&p, self.options.core_radius, &mut v);
        }
        let mut wake = Filaments::default();
        self.wake_filaments_into(&mut wake);
        wake.add_velocity(&p, self.options.core_radius, &mut v);
        Ok(v.iter().flatten().copied().collect())
    }
}

/// The lattice is posed by every solve before it is used: never reached.
fn not_posed() -> CoreError {
    CoreError::InvalidArgument {
        name: "lattice",
        value: 0.0,
        rule: "the lattice must be posed (solved) first",
    }
}

fn mean_bound_length(lat: &Lattice) -> f64 {
    let n = lat.len();
    (0..n)
        .map(|i| {
            let l = [
                lat.bound_b[0][i] - lat.bound_a[0][i],
                lat.bound_b[1][i] - lat.bound_a[1][i],
                lat.bound_b[2][i] - lat.bound_a[2][i],
            ];
            dot(l, l).sqrt()
        })
        .sum::<f64>()
        / n as f64
}

/// Refuse an air density that is not finite and > 0 kg/m^3.
fn check_air(density: f64) -> CoreResult<()> {
    if density.is_finite() && density > 0.0 {
        return Ok(());
    }
    Err(CoreError::InvalidArgument {
        name: "density",
        value: density,
        rule: "the air density must be finite and > 0 kg/m^3",
    })
}

/// Refuse a rotation matrix that is not orthonormal to 1e-9.
fn orthonormal(r: &[[f64; 3]; 3]) -> CoreResult<()> {
    let mut worst: f64 = 0.0;
    for i in 0..3 {
        for j in 0..3 {
            let e = dot(r[i], r[j]) - if i == j { 1.0 } else { 0.0 };
            worst = worst.max(e.abs());
        }
    }
    if worst > 1e-9 {
        return Err(CoreError::InvalidArgument {
            name: "max |R R^T - I|",
            value: worst,
            rule: "the body-to-earth rotation must be orthonormal",
        });
    }
    let det = dot(r[0], cross(r[1], r[2]));
    if det < 0.0 {
        return Err(CoreError::InvalidArgument {
            name: "det R",
            value: det,
            rule: "the body-to-earth rotation must be a rotation (det +1), not a reflection",
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vlm::SteadySolver;

    const I3: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

    /// A flat rectangular wing in the x-y plane, `ns x nc` panels, chord 1.
    fn wing(span: f64, ns: usize, nc: usize) -> (Vec<f64>, Vec<usize>) {
        let mut corners = Vec::new();
        let mut strips = Vec::new();
        for s in 0..ns {
            let ya = -span / 2.0 + span * s as f64 / ns as f64;
            let yb = -span / 2.0 + span * (s + 1) as f64 / ns as f64;
            for c in 0..nc {
                let x0 = -(c as f64) / nc as f64;
                let x1 = -((c + 1) as f64) / nc as f64;
                corners.extend_from_slice(&[x0, ya, 0.0, x0, yb, 0.0, x1, ya, 0.0, x1, yb, 0.0]);
                strips.push(s);
            }
        }
        (corners, strips)
    }

    fn lift_z(ul: &UnsteadyLattice) -> f64 {
        let f = ul.forces();
        let fu = ul.unsteady_forces();
        (0..ul.len()).map(|i| f[3 * i + 2] + fu[3 * i + 2]).sum()
    }

    /// Fly a rigid lattice `steps` steps of `dt` at the body velocity `vel`
    /// (earth axes = body axes at t = 0; O flies along `vel`), solving and
    /// shedding; the z force of every step.
    fn fly(ul: &mut UnsteadyLattice, corners: &[f64], vel: V3, dt: f64, steps: usize) -> Vec<f64> {
        let rates = vec![0.0; corners.len()];
        let mut pos = [0.0; 3];
        let mut lift = Vec::with_capacity(steps);
        for k in 0..steps {
            let inst = Instant {
                time: k as f64 * dt,
                corners,
                corner_rates: &rates,
                velocity: vel,
                omega: [0.0; 3],
                rotation: I3,
                position: pos,
                density: 1.2,
                dt,
            };
            ul.solve(&inst).unwrap();
            lift.push(lift_z(ul));
            if k + 1 < steps {
                ul.shed(dt, &I3, pos).unwrap();
                pos = add(pos, scale(vel, dt));
            }
        }
        lift
    }

    /// Long after an impulsive start at constant speed, with the far wake
    /// collapsed, the circulations of the rings equal the horseshoe
    /// lattice's upstream sums and the lift its lift (docs/physics.md
    /// section 5, the unsteady lattice: a steady wake of rings along the
    /// flight path is the horseshoes' trailing legs), except that the rings' sides lie in the
    /// wing's plane and the horseshoes' legs along the flight path: a
    /// difference of order alpha^2, measured here as such (4x alpha, 16x
    /// the difference).
    #[test]
    fn steady_limit_is_the_horseshoe_lattice() {
        let (corners, strips) = wing(6.0, 12, 4);
        let n = strips.len();
        let run = |alpha: f64| -> (f64, f64) {
            let u = 10.0;
            let vel = [u * alpha.cos(), 0.0, u * alpha.sin()];
            let dt = 0.25 / u; // one panel chord per step
            let steps = 120;
            let opts = WakeOptions {
                max_rows: 40,
                ..Default::default()
            };
            let mut ul = UnsteadyLattice::new(&strips, opts, steps).unwrap();
            fly(&mut ul, &corners, vel, dt, steps);
            // horseshoes with trailing legs along the flight path, same onset
            let d = scale(vel, -1.0 / u);
            let solver = SteadySolver::new(Lattice::new(&corners, &strips, d).unwrap()).unwrap();
            let onset: Vec<f64> = (0..n).flat_map(|_| scale(vel, -1.0)).collect();
            let sol = solver.solve(&onset, &onset, 1.2).unwrap();
            let lift_h: f64 = (0..n).map(|i| sol.force[3 * i + 2]).sum();
            let ring = ul.gamma();
            let mut worst: f64 = 0.0;
            for s in 0..12 {
                let mut sum = 0.0;
                for c in 0..4 {
                    let i = s * 4 + c;
                    sum += sol.gamma[i];
                    worst = worst.max((ring[i] - sum).abs() / sum.abs());
                }
            }
            (((lift_z(&ul) - lift_h) / lift_h).abs(), worst)
        };
        let (lift_big, gamma_big) = run(0.02);
        let (lift_small, gamma_small) = run(0.005);
        assert!(lift_big < 5e-4 && gamma_big < 2e-3, "{lift_big} {gamma_big}");
        assert!(
            (10.0..22.0).contains(&(lift_big / lift_small)),
            "{lift_big} {lift_small}"
        );
        assert!(
            (10.0..22.0).contains(&(gamma_big / gamma_small)),
            "{gamma_big} {gamma_small}"
        );
    }

    /// The far wake collapsed after a few rows changes the settled lift by
    /// less than the starting vortex's influence (1e-3 after 20 chords).
    #[test]
    fn far_wake_keeps_the_steady_lift() {
        let (corners, strips) = wing(4.0, 8, 2);
        let vel = [10.0, 0.0, 0.5];
        let dt = 0.05;
        let run = |max_rows: usize| {
            let mut ul = UnsteadyLattice::new(
                &strips,
                WakeOptions {
                    max_rows,
                    ..Default::default()
                },
                60,
            )
            .unwrap();
            let lift = fly(&mut ul, &corners, vel, dt, 60);
            (lift[59], ul.wake_rows(), ul.has_far_wake())
        };
        let (full, rows_full, far_full) = run(0);
        let (short, rows_short, far_short) = run(20);
        assert_eq!((rows_full, far_full), (59, false));
        assert_eq!((rows_short, far_short), (20, true));
        assert!(((short - full) / full).abs() < 1e-3, "{short} vs {full}");
    }

    /// The vectorized block loop is the pointwise kernel (segment_smoothed,
    /// semi_infinite_smoothed) summed, to round-off, at points beside,
    /// beyond and on the filaments.
    #[test]
    fn block_velocity_is_the_pointwise_sum() {
        let mut fil = Filaments::default();
        fil.push([0.0, -1.0, 0.0], [0.0, 1.0, 0.0], 2.0);
        fil.push([0.3, 0.2, -0.1], [-0.5, 0.4, 0.6], -0.7);
        fil.push([1.0, 0.0, 0.0], [2.0, 0.0, 0.0], 1.3);
        fil.semi_a.push([0.0, 1.0, 0.0]);
        fil.semi_d.push([-1.0, 0.0, 0.0]);
        fil.semi_g.push(0.4);
        let mut points: Vec<V3> = (0..150)
            .map(|k| {
                let t = k as f64 * 0.37;
                [t.sin() * 2.0, (1.3 * t).cos() * 1.5, (0.7 * t).sin()]
            })
            .collect();
        points.extend([
            [0.0, 0.0, 0.0],
            [0.0, 3.0, 0.0],
            [1.5, 0.0, 0.0],
            [3.0, 0.0, 0.0],
            [0.0, -1.0, 0.0],
        ]);
        for delta in [0.0, 0.05] {
            let mut got = vec![[0.0; 3]; points.len()];
            fil.add_velocity(&points, delta, &mut got);
            for (p, v) in points.iter().zip(&got) {
                let mut want = [0.0; 3];
                for ((a, b), g) in fil.a.iter().zip(&fil.b).zip(&fil.g) {
                    want = add(want, scale(segment_smoothed(*p, *a, *b, delta), *g));
                }
                for ((a, d), g) in fil.semi_a.iter().zip(&fil.semi_d).zip(&fil.semi_g) {
                    want = add(want, scale(semi_infinite_smoothed(*p, *a, *d, delta), *g));
                }
                for k in 0..3 {
                    assert!(
                        (v[k] - want[k]).abs() <= 1e-13 * (1.0 + want[k].abs()),
                        "{p:?} {v:?} {want:?}"
                    );
                }
            }
        }
    }

    /// Coarsening merges old wake rings (fewer rows than steps) and keeps
    /// the lift of a flat wing at every step to 2e-4 (8e-5 measured; the merged rings keep their
    /// impulse, the leading term of their far field).
    #[test]
    fn coarsened_wake_keeps_the_lift() {
        let (corners, strips) = wing(4.0, 8, 2);
        let vel = [10.0, 0.0, 0.5];
        let dt = 0.05;
        let run = |coarsen: f64| {
            let opts = WakeOptions {
                max_rows: 0,
                coarsen,
                ..Default::default()
            };
            let mut ul = UnsteadyLattice::new(&strips, opts, 80).unwrap();
            let lift = fly(&mut ul, &corners, vel, dt, 80);
            (lift, ul.wake_rows())
        };
        let (full, rows_full) = run(0.0);
        let (coarse, rows_coarse) = run(0.25);
        assert_eq!(rows_full, 79);
        assert!(rows_coarse < 30, "{rows_coarse}");
        let worst = full
            .iter()
            .zip(&coarse)
            .map(|(a, b)| ((a - b) / full[79]).abs())
            .fold(0.0, f64::max);
        assert!(worst < 2e-4, "{worst}");
    }

    #[test]
    fn refuses_bad_input() {
        let (corners, strips) = wing(4.0, 2, 1);
        let n = strips.len();
        assert!(matches!(
            UnsteadyLattice::new(
                &strips,
                WakeOptions {
                    core_radius: -1.0,
                    ..Default::default()
                },
                10
            ),
            Err(CoreError::InvalidArgument {
                name: "core_radius",
                ..
            })
        ));
        if available_memory().is_some() {
            let e = UnsteadyLattice::new(&vec![0; 4_000_000], WakeOptions::default(), 10).unwrap_err();
            assert!(matches!(e, CoreError::TooLarge { .. }), "{e}");
        }
        // a strip id beyond the panels is refused before anything is allocated
        assert!(matches!(
            UnsteadyLattice::new(&[0, 1_000_000_000_000], WakeOptions::default(), 10),
            Err(CoreError::InvalidArgument { name: "strip id", .. })
        ));
        let mut ul = UnsteadyLattice::new(&strips, WakeOptions::default(), 10).unwrap();
        assert!(ul.shed(0.1, &I3, [0.0; 3]).is_err());
        let rates = vec![0.0; 12 * n];
        let mut inst = Instant {
            time: 0.0,
            corners: &corners,
            corner_rates: &rates,
            velocity: [10.0, 0.0, 1.0],
            omega: [0.0; 3],
            rotation: I3,
            position: [0.0; 3],
            density: 1.2,
            dt: 0.1,
        };
        ul.solve(&inst).unwrap();
        ul.shed(0.1, &I3, [0.0; 3]).unwrap();
        assert!(ul.solve(&inst).is_err(), "time must advance");
        inst.time = 0.1;
        inst.rotation = [[2.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        assert!(ul.solve(&inst).is_err());
        inst.rotation = I3;
        inst.density = 0.0;
        assert!(ul.solve(&inst).is_err());
    }

    /// docs/physics.md section 5, the unsteady lattice in flight: the wake
    /// of a steady flight flown forever is a fixed point of the flight. Solved
    /// again with that wake, the circulations are the start's; advanced one
    /// step along the flight path, the wing sees the same wake (its rings all
    /// carry the trailing-edge circulations: two straight side lines per
    /// strip), so the rate of the circulations vanishes to round-off.
    #[test]
    fn steady_start_is_a_fixed_point() {
        let (corners, strips) = wing(8.0, 8, 4);
        let rates = vec![0.0; corners.len()];
        let vel = [10.0, 0.0, 0.5];
        let dt = 0.025;
        let opts = WakeOptions {
            coarsen: 0.25,
            ..Default::default()
        };
        let mut ul = UnsteadyLattice::new(&strips, opts, 10).unwrap();
        let pose = Pose {
            corners: &corners,
            corner_rates: &rates,
            velocity: vel,
            omega: [0.0; 3],
            rotation: I3,
            position: [0.0; 3],
        };
        let off = ul.shed_offsets(&pose, dt).unwrap();
        ul.start_steady(&pose, &off, dt, 200).unwrap();
        assert!(ul.wake_rows() < 200 && ul.has_far_wake());
        let g0 = ul.gamma().to_vec();
        let big = g0.iter().fold(0.0f64, |a, g| a.max(g.abs()));
        ul.solve_flight(&pose, &off, 1.2, None).unwrap();
        let moved = ul
            .gamma()
            .iter()
            .zip(&g0)
            .fold(0.0f64, |a, (g, h)| a.max((g - h).abs()));
        assert!(moved < 1e-12 * big, "{moved}");
        let advanced = Pose {
            position: scale(vel, dt),
            ..pose
        };
        let r = Rates {
            advanced: vec![(advanced, 1.0 / dt)],
            shape: None,
        };
        ul.solve_flight(&pose, &off, 1.2, Some(&r)).unwrap();
        let rate = ul.gamma_rate().iter().fold(0.0f64, |a, g| a.max(g.abs()));
        assert!(rate < 1e-9 * big / dt, "{rate}");
        assert_eq!(ul.unit_rates().len(), 6 * ul.len());
    }

    /// The steady start's rows are those the flight's coarsening would have
    /// left of a wake of equal rows (coarsen applied until nothing merges),
    /// decided on whole numbers of steps.
    #[test]
    fn steady_rows_are_the_flights_coarsening() {
        let (_, strips) = wing(8.0, 2, 1);
        let opts = WakeOptions {
            coarsen: 0.25,
            max_rows: 0,
            ..Default::default()
        };
        let mut ul = UnsteadyLattice::new(&strips, opts, 10).unwrap();
        let rows: usize = 120;
        let ns = ul.n_strips();
        ul.nodes = (0..=rows)
            .flat_map(|r| {
                let x = -(r.saturating_sub(1) as f64);
                (0..ns).flat_map(move |s| [[x, s as f64, 0.0], [x, s as f64 + 1.0, 0.0]])
            })
            .collect();
        ul.rows = rows;
        ul.wake_gamma = vec![1.0; rows * ns];
        loop {
            let before = ul.rows;
            ul.coarsen();
            if ul.rows == before {
                break;
            }
        }
        let at = coarsened_rows(rows, 0.25);
        assert_eq!(at.len(), ul.rows + 1);
        for (r, &k) in at.iter().enumerate() {
            assert_eq!(-ul.node(r, 0, 0)[0], k);
        }
        assert!(at.len() < 40 && at[0] == 0.0 && at[1] == 0.0);
    }
}
