//! The unsteady vortex lattice in flight (docs/physics.md section 5, the
//! unsteady lattice in flight): ring vortices on the panels and a wake shed
//! from the trailing edges once per accepted step, the wake the state of
//! this stage ([`crate::vlm::unsteady::UnsteadyLattice`]).
//!
//! * **Over a step** the wake's rows 1 on stay where the last accepted step
//!   left them, fixed in the air; row 0, the shedding line, follows the
//!   trailing edges of each evaluation, so that the newest ring stretches
//!   from where the wing is to where it was at the step's start. Each
//!   evaluation solves the rings with that wake: the circulations are a
//!   function of the state alone, and RK4's stages see one smooth problem.
//! * **The unsteady term** `rho A n d(dphi)/dt` takes `dG/dt` from the
//!   time derivative of the ring system, `A dG/dt = d/dt (b - A G)` at
//!   fixed `G`, nothing lagged: its part in the body accelerations is the
//!   six unit solutions `A^-1 [n, x_c x n]` (an apparent mass the coupled
//!   solve moves to its left-hand side); the rest, with the body
//!   accelerations zero, the body's motion through the wake as its mean
//!   over one wake step (the instant advanced one step) and the joints'
//!   motion as a forward difference (`q + h qdot`, `qdot + h qddot`; see
//!   [`crate::vlm::unsteady::Rates`]).
//! * **[`Aerodynamics::advance`]**, at each accepted step ending a wake step,
//!   solves the accepted state, sheds its trailing-edge circulations as a
//!   new wake row (a free wake's nodes moved with the velocity there) and
//!   places the shedding lines again if the air's velocity past the trailing
//!   edges has changed by more than 10 %.
//! * **The start** is a steady flight flown forever: at the first
//!   evaluation the wake is laid along the path of the shedding lines and
//!   solved with the rings ([`UnsteadyLattice::start_steady`]).

use super::{AeroLoads, Aerodynamics, LatticeStats, LoadRate, Loads, Motion, Panels, PointLoads, V3};
use crate::error::{CoreError, CoreResult};
use crate::model::{add, cross, dot, mat_mul, mat_vec, rotation, scale, Model, Poses};
use crate::vlm::unsteady::{Pose, Rates, UnsteadyLattice, WakeOptions};
use std::sync::Arc;

/// Options of the unsteady lattice in flight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnsteadyOptions {
    /// The shed wake.
    pub wake: WakeOptions,
    /// The wake's step, s: one wake row is shed at each accepted step of the
    /// flight that ends at a whole multiple of it (the flight's step, or a
    /// whole multiple of that).
    pub dt: f64,
    /// Rows the flight will shed (to refuse, before allocating, a wake that
    /// would not fit in memory).
    pub steps: usize,
}

/// Largest displacement of a lattice point over the difference of the rate
/// along the joints' motion, in shortest bound-leg lengths.
const SHIFT: f64 = 1e-5;

/// Joints whose lattice points move, and change their speed over a wake
/// step, by less than this fraction of the air's speed have settled: the
/// motion's share of the circulations and of their rate is below 1e-9 of
/// the air's.
const STILL: f64 = 1e-9;

/// A settled shape is held until a lattice point has moved from it by more
/// than this many shortest bound legs (each new shape is factored afresh).
const SETTLED: f64 = 1e-9;

/// The unsteady lattice as the flight kernel's aerodynamic stage.
#[derive(Debug)]
pub struct Unsteady {
    model: Arc<Model>,
    panels: Arc<Panels>,
    lattice: UnsteadyLattice,
    options: UnsteadyOptions,
    /// The wake's rows at the start: the steady flight's wake as long as
    /// `max_rows` steps' travel (before coarsening).
    start_rows: usize,
    /// Shedding lines behind the trailing edges over the current step, body
    /// axes (empty before the start).
    offsets: Vec<[V3; 2]>,
    /// Force points and centroids in F at q = 0, and the shortest bound leg.
    force_point0: Vec<V3>,
    centroid0: Vec<V3>,
    shortest: f64,
    poses: Poses,
    /// Scratch: corners and corner rates of the instant, and of the
    /// instant with its joints moved on.
    corners: [Vec<f64>; 2],
    rates: [Vec<f64>; 2],
    /// The corners of the shape settled joints hold (empty while they move).
    settled: Vec<f64>,
    /// The last evaluation: the potential-jump rates at zero body
    /// acceleration (`n`) and per unit acceleration (`n x 6`), the density,
    /// the Kutta-Joukowski forces and the bound circulations.
    jump0: Vec<f64>,
    jump_units: Vec<f64>,
    density: Option<f64>,
    panel_force: Vec<f64>,
    circulation: Vec<f64>,
    evaluations: usize,
}

impl Unsteady {
    /// The unsteady lattice of `panels` on `model`. The panels may turn
    /// their normals (incidence) but must use the quarter-chord rule, one
    /// component and a wake from every strip.
    pub fn new(model: Arc<Model>, panels: Arc<Panels>, options: UnsteadyOptions) -> CoreResult<Self> {
        let p = &*panels;
        // the value of each refusal: the first panel concerned
        let refuse = |name: &'static str, panel: usize, rule: &'static str| {
            Err(CoreError::InvalidArgument {
                name,
                value: panel as f64,
                rule,
            })
        };
        if !p.placement.is_empty() {
            return refuse(
                "placement (panel)",
                0,
                "the unsteady lattice puts its rings on the quarter-chord rule: give the surfaces named spacing laws",
            );
        }
        if let Some(k) = p.component.iter().position(|&c| c != p.component[0]) {
            return refuse(
                "component (panel)",
                k,
                "the unsteady lattice sees all its panels as one component",
            );
        }
        if let Some(k) = p.no_wake.iter().position(|&w| w) {
            return refuse(
                "no_wake (panel)",
                k,
                "the unsteady lattice sheds a wake from every strip",
            );
        }
        if !(options.dt.is_finite() && options.dt > 0.0) {
            return Err(CoreError::InvalidArgument {
                name: "dt",
                value: options.dt,
                rule: "the unsteady lattice needs the flight's time step, finite and > 0 s",
            });
        }
        let n = p.strips.len();
        if p.body.len() != n || p.corners0.len() != 12 * n {
            return Err(CoreError::Shape {
                name: "panels",
                expected: format!("{n} bodies and {} corner numbers", 12 * n),
                got: format!("{} and {}", p.body.len(), p.corners0.len()),
            });
        }
        if let Some(&b) = p.body.iter().find(|&&b| b >= model.n_bodies()) {
            return Err(CoreError::InvalidArgument {
                name: "panel body",
                value: b as f64,
                rule: "each panel's body must be one of the model's",
            });
        }
        let start_rows = if options.wake.max_rows > 0 {
            options.wake.max_rows
        } else {
            200
        };
        // the memory guard counts the start's rows too
        let mut lattice = UnsteadyLattice::new(&p.strips, options.wake, options.steps.max(start_rows))?;
        if !p.incidence.is_empty() {
            lattice = lattice.with_incidence(&p.incidence)?;
        }
        let lat = crate::vlm::Lattice::new(&p.corners0, &p.strips, [-1.0, 0.0, 0.0])?;
        let corner = |i: usize, k: usize| [0, 1, 2].map(|d| p.corners0[12 * i + 3 * k + d]);
        let force_point0 = (0..n).map(|i| [0, 1, 2].map(|d| lat.force_point[d][i])).collect();
        let centroid0 = (0..n)
            .map(|i| {
                let c = [0, 1, 2, 3].map(|k| corner(i, k));
                [0, 1, 2].map(|d| 0.25 * (c[0][d] + c[1][d] + c[2][d] + c[3][d]))
            })
            .collect();
        let shortest = (0..n)
            .map(|i| {
                let l = [0, 1, 2].map(|d| lat.bound_b[d][i] - lat.bound_a[d][i]);
                dot(l, l).sqrt()
            })
            .fold(f64::INFINITY, f64::min);
        let poses = model.poses(&vec![0.0; model.n_joints()])?;
        Ok(Self {
            lattice,
            options,
            start_rows,
            offsets: Vec::new(),
            force_point0,
            centroid0,
            shortest,
            poses,
            corners: [vec![0.0; 12 * n], vec![0.0; 12 * n]],
            rates: [vec![0.0; 12 * n], vec![0.0; 12 * n]],
            settled: Vec::new(),
            jump0: vec![0.0; n],
            jump_units: vec![0.0; 6 * n],
            density: None,
            panel_force: vec![0.0; 3 * n],
            circulation: vec![0.0; n],
            evaluations: 0,
            model,
            panels,
        })
    }

    fn n(&self) -> usize {
        self.force_point0.len()
    }

    /// The wake's lattice (its rows, circulations and nodes).
    pub fn lattice(&self) -> &UnsteadyLattice {
        &self.lattice
    }

    /// Corners and their rates relative to the body axes at `(q, qdot)`,
    /// into scratch slot `k`.
    fn pose_corners(&mut self, k: usize, q: &[f64], qdot: &[f64]) -> CoreResult<()> {
        self.model.poses_into(q, &mut self.poses)?;
        let (model, panels, poses) = (&self.model, &self.panels, &self.poses);
        let (corners, rates) = (&mut self.corners[k], &mut self.rates[k]);
        for (i, &b) in panels.body.iter().enumerate() {
            let (r, t) = (&poses.rot[b], poses.trans[b]);
            for c in 0..4 {
                let o = 12 * i + 3 * c;
                let x0 = [panels.corners0[o], panels.corners0[o + 1], panels.corners0[o + 2]];
                let x = add(mat_vec(r, x0), t);
                let mut u = [0.0; 3];
                for &j in model.path(b) {
                    if qdot[j] != 0.0 {
                        u = add(u, scale(qdot[j], model.joint_jacobian(poses, j, x)));
                    }
                }
                corners[o..o + 3].copy_from_slice(&x);
                rates[o..o + 3].copy_from_slice(&u);
            }
        }
        Ok(())
    }

    /// Solve the lattice at `m`, the rate with it if `rate`.
    fn solve(&mut self, m: &Motion<'_>, rate: bool) -> CoreResult<()> {
        let nj = m.q.len();
        self.pose_corners(0, m.q, m.qdot)?;
        let fastest = |rates: &[f64]| {
            rates
                .chunks(3)
                .map(|u| dot([u[0], u[1], u[2]], [u[0], u[1], u[2]]).sqrt())
                .fold(0.0f64, f64::max)
        };
        let speed = fastest(&self.rates[0]);
        // joints that have settled move no lattice point by what a solve
        // resolves: held, at the shape they settled at until it moves on
        // (the points' accelerations along the joints', asked only of
        // joints that barely move, into slot 1, the shifted shape's scratch)
        let still = STILL * dot(m.velocity, m.velocity).sqrt();
        let moving = speed > still
            || (m.qddot.iter().any(|&v| v != 0.0) && {
                self.pose_corners(1, m.q, m.qddot)?;
                fastest(&self.rates[1]) * self.options.dt > still
            });
        if moving {
            self.settled.clear();
        } else if self.settled.len() == self.corners[0].len()
            && self
                .settled
                .iter()
                .zip(&self.corners[0])
                .all(|(a, b)| (a - b).abs() <= SETTLED * self.shortest)
        {
            self.corners[0].copy_from_slice(&self.settled);
        } else {
            self.settled.clone_from(&self.corners[0]);
        }
        if self.offsets.is_empty() {
            let pose = make_pose(&self.corners[0], &self.rates[0], m, m.rotation, m.position);
            let offsets = self.lattice.shed_offsets(&pose, self.options.dt)?;
            self.lattice
                .start_steady(&pose, &offsets, self.options.dt, self.start_rows)?;
            self.offsets = offsets;
        }
        let pose = make_pose(&self.corners[0], &self.rates[0], m, m.rotation, m.position);
        if !rate {
            return self.lattice.solve_flight(&pose, &self.offsets, m.density, None);
        }
        // the body's motion through the wake: its mean over the flight's
        // step (the instant advanced one step at zero body accelerations),
        // the rate of the lattice's own shedding; the shape's motion by a
        // forward difference
        let dt = self.options.dt;
        let advance = |k: f64| {
            let t = k * dt;
            let along = add(
                scale(t, m.velocity),
                scale(0.5 * t * t, cross(m.omega, m.velocity)),
            );
            (
                mat_mul(&m.rotation, &rotation_of(scale(t, m.omega))),
                add(m.position, mat_vec(&m.rotation, along)),
            )
        };
        let a1 = advance(1.0);
        let mut h = 0.0;
        if moving {
            // no lattice point moving more than SHIFT shortest legs (joints
            // at rest but accelerating: the difference is exact for any h)
            h = if speed > 0.0 {
                SHIFT * self.shortest / speed
            } else {
                1e-4
            };
            let qs: Vec<f64> = (0..nj).map(|j| m.q[j] + h * m.qdot[j]).collect();
            let rs: Vec<f64> = (0..nj).map(|j| m.qdot[j] + h * m.qddot[j]).collect();
            self.pose_corners(1, &qs, &rs)?;
        }
        let (c0, r0) = (&self.corners[0], &self.rates[0]);
        let pose = make_pose(c0, r0, m, m.rotation, m.position);
        let rates = Rates {
            advanced: vec![(make_pose(c0, r0, m, a1.0, a1.1), 1.0 / dt)],
            shape: moving.then(|| {
                (
                    make_pose(&self.corners[1], &self.rates[1], m, m.rotation, m.position),
                    h,
                )
            }),
        };
        self.lattice
            .solve_flight(&pose, &self.offsets, m.density, Some(&rates))
    }
}

fn make_pose<'a>(
    corners: &'a [f64],
    rates: &'a [f64],
    m: &Motion<'_>,
    rotation: [[f64; 3]; 3],
    position: V3,
) -> Pose<'a> {
    Pose {
        corners,
        corner_rates: rates,
        velocity: m.velocity,
        omega: m.omega,
        rotation,
        position,
    }
}

/// The rotation by the vector `phi` (its direction the axis, its length the
/// angle, rad).
fn rotation_of(phi: V3) -> [[f64; 3]; 3] {
    let t = dot(phi, phi).sqrt();
    if t == 0.0 {
        return [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    }
    rotation(scale(1.0 / t, phi), t)
}

/// The shedding lines are placed afresh at an accepted step when the air's
/// velocity past a trailing edge has changed by more than this fraction
/// since they were placed (between such steps they stay put in body axes,
/// and the ring system with them).
const REPLACE_OFFSETS: f64 = 0.1;

impl Aerodynamics for Unsteady {
    fn name(&self) -> &'static str {
        "unsteady"
    }

    fn n_panels(&self) -> usize {
        self.n()
    }

    fn loads(&mut self, m: &Motion<'_>, _forces: bool) -> CoreResult<AeroLoads> {
        self.density = None; // until this evaluation succeeds
        crate::error::check_finite("qddot", m.qddot)?;
        self.solve(m, true)?;
        self.evaluations += 1;
        let n = self.n();
        let ul = &self.lattice;
        let lat = ul.lattice().ok_or(CoreError::InvalidArgument {
            name: "lattice",
            value: 0.0,
            rule: "the lattice must be solved first",
        })?;
        self.jump0 = ul.potential_jump(ul.gamma_rate(), 1)?;
        self.jump_units = ul.potential_jump(ul.unit_rates(), 6)?;
        let kj = ul.forces();
        let centroid = ul.centroids();
        let rho = m.density;
        let mut loads = Loads::default();
        let mut rate: LoadRate = [[0.0; 6]; 6];
        for i in 0..n {
            let fp = [0, 1, 2].map(|d| lat.force_point[d][i]);
            loads = loads.plus(Loads::at(fp, [kj[3 * i], kj[3 * i + 1], kj[3 * i + 2]]));
            let c = [centroid[3 * i], centroid[3 * i + 1], centroid[3 * i + 2]];
            let nrm = [0, 1, 2].map(|d| lat.normal[d][i]);
            let a = rho * lat.area[i];
            loads = loads.plus(Loads::at(c, scale(a * self.jump0[i], nrm)));
            let cn = cross(c, nrm);
            for col in 0..6 {
                let k = a * self.jump_units[col * n + i];
                for r in 0..3 {
                    rate[r][col] += k * nrm[r];
                    rate[3 + r][col] += k * cn[r];
                }
            }
        }
        self.panel_force.copy_from_slice(kj);
        self.circulation = ul.bound_circulation();
        self.density = Some(rho);
        Ok(AeroLoads {
            loads,
            rate: Some(rate),
        })
    }

    fn point_loads(&mut self, accelerations: &[f64; 6], out: &mut PointLoads) {
        out.body.clear();
        out.point0.clear();
        out.force.clear();
        let (Some(rho), Some(lat)) = (self.density, self.lattice.lattice()) else {
            return;
        };
        let n = self.n();
        let body = &self.panels.body;
        for i in 0..n {
            out.body.push(body[i]);
            out.point0.push(self.force_point0[i]);
            out.force.push([0, 1, 2].map(|d| self.panel_force[3 * i + d]));
        }
        for i in 0..n {
            let mut jump = self.jump0[i];
            for (c, &a) in accelerations.iter().enumerate() {
                jump += a * self.jump_units[c * n + i];
            }
            let nrm = [0, 1, 2].map(|d| lat.normal[d][i]);
            out.body.push(body[i]);
            out.point0.push(self.centroid0[i]);
            out.force.push(scale(rho * lat.area[i] * jump, nrm));
        }
    }

    fn panel_forces(&mut self) -> &[f64] {
        &self.panel_force
    }

    fn circulation(&mut self) -> &[f64] {
        &self.circulation
    }

    fn stats(&self) -> LatticeStats {
        LatticeStats {
            factorizations: self.lattice.factorizations(),
            refits: self.lattice.refits(),
            unsteady_solves: self.evaluations,
            ..LatticeStats::default()
        }
    }

    fn restart(&mut self) {
        self.offsets.clear();
        self.density = None;
        self.settled.clear();
    }

    fn wake(&self) -> Option<(Vec<f64>, Vec<f64>, usize)> {
        if self.offsets.is_empty() {
            return None; // not started (or restarted): no wake of this flight yet
        }
        let l = &self.lattice;
        Some((l.wake_nodes(), l.wake_gamma().to_vec(), l.n_strips()))
    }

    fn advance(&mut self, t: f64, m: &Motion<'_>) -> CoreResult<()> {
        let k = t / self.options.dt;
        if !t.is_finite() || (k - k.round()).abs() > 1e-6 {
            return Ok(()); // not a step of the wake: the committed wake holds
        }
        self.solve(m, false)?;
        self.lattice.shed(self.options.dt, &m.rotation, m.position)?;
        let pose = make_pose(&self.corners[0], &self.rates[0], m, m.rotation, m.position);
        let fresh = self.lattice.shed_offsets(&pose, self.options.dt)?;
        let moved = fresh.iter().zip(&self.offsets).any(|(a, b)| {
            (0..2).any(|side| {
                let d = [0, 1, 2].map(|k| a[side][k] - b[side][k]);
                dot(d, d).sqrt() > REPLACE_OFFSETS * dot(b[side], b[side]).sqrt()
            })
        });
        if moved {
            self.offsets = fresh;
        }
        Ok(())
    }
}
