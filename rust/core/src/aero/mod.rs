//! Aerodynamic models of the flight kernel: the external-loads stage's
//! aerodynamic part, one file per model, all behind [`Aerodynamics`].
//!
//! * [`none`]: the vacuum.
//! * [`quasi_steady`]: the vortex lattice solved for the instantaneous
//!   boundary condition (docs/physics.md section 5), with its shape cache,
//!   interpolation between exact shapes and load tensor.
//! * [`quasi_unsteady`]: the quasi-steady lattice plus the unsteady pressure
//!   term `rho A n d(dphi)/dt`, whose part in the body accelerations is an
//!   apparent mass that the coupled solve moves to its left-hand side.
//! * [`unsteady`]: ring vortices and a wake shed once per accepted step, the
//!   wake the stage's own state, the unsteady term's apparent mass in the
//!   coupled solve as above.
//!
//! A new model (a derivative model, another wake) is one more file
//! here implementing [`Aerodynamics`], and one more arm of
//! [`crate::flight::AeroModel`].

pub mod none;
pub mod quasi_steady;
pub mod quasi_unsteady;
pub mod unsteady;

pub use none::Vacuum;
pub use quasi_steady::{LatticeOptions, QuasiSteady};
pub use quasi_unsteady::QuasiUnsteady;
pub use unsteady::{Unsteady, UnsteadyOptions};

use crate::error::CoreResult;
use crate::model::{add, cross};

pub(crate) type V3 = [f64; 3];

/// A force (N) and its moment about O (N m), body axes.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Loads {
    pub force: V3,
    pub moment: V3,
}

impl Loads {
    /// A force acting at `point` (body axes), with its moment about O.
    pub fn at(point: V3, force: V3) -> Self {
        Self {
            force,
            moment: cross(point, force),
        }
    }

    /// The sum of two loads.
    pub fn plus(self, other: Self) -> Self {
        Self {
            force: add(self.force, other.force),
            moment: add(self.moment, other.moment),
        }
    }
}

/// Panels of the vortex lattice, fixed to the bodies of the model.
#[derive(Debug, Clone)]
pub struct Panels {
    /// `n x 4 x 3` corners `[le_a, le_b, te_a, te_b]` in F at q = 0, m.
    pub corners0: Vec<f64>,
    /// Strip of each panel (as [`crate::vlm::Lattice::new`]).
    pub strips: Vec<usize>,
    /// Body of each panel.
    pub body: Vec<usize>,
    /// Direction of the trailing legs, body axes.
    pub trailing: V3,
    /// Incidence of each panel's normal, rad (empty: none; see
    /// [`crate::vlm::Lattice::with_incidence`]), fixed to the panel.
    pub incidence: Vec<f64>,
    /// Each horseshoe's place in its panel, `n x 3` (empty: the
    /// quarter-chord rule; see [`crate::vlm::Lattice::new_placed`]).
    pub placement: Vec<f64>,
    /// Component of each panel (empty: all in one; see
    /// [`crate::vlm::Lattice::with_components`]).
    pub component: Vec<u32>,
    /// Whether each panel's strip sheds no wake (empty: every strip sheds
    /// one; see [`crate::vlm::Lattice::with_no_wake`]).
    pub no_wake: Vec<bool>,
    /// Whether each panel's trailing legs follow its strip's side edges to
    /// the trailing edge (empty: none; see
    /// [`crate::vlm::Lattice::with_chord_legs`]).
    pub chord_legs: Vec<bool>,
}

impl Panels {
    /// The lattice of these panels posed at `corners` (body axes), with
    /// their incidences.
    pub fn lattice(&self, corners: &[f64]) -> CoreResult<crate::vlm::Lattice> {
        let placement = (!self.placement.is_empty()).then_some(self.placement.as_slice());
        let mut lat = crate::vlm::Lattice::new_placed(corners, &self.strips, self.trailing, placement)?;
        if !self.incidence.is_empty() {
            lat = lat.with_incidence(&self.incidence)?;
        }
        if !self.component.is_empty() {
            lat = lat.with_components(&self.component, crate::vlm::lattice::COMPONENT_CORE_WIDTH)?;
        }
        if !self.no_wake.is_empty() {
            lat = lat.with_no_wake(&self.no_wake)?;
        }
        if !self.chord_legs.is_empty() {
            lat = lat.with_chord_legs(&self.chord_legs)?;
        }
        Ok(lat)
    }
}

/// The motion the aerodynamics sees at one instant: the body's pose,
/// velocity and rates, the joints' coordinates, rates and accelerations, the
/// air.
#[derive(Debug, Clone, Copy)]
pub struct Motion<'a> {
    /// Rotation from body to earth (NED) axes, and the NED position of O, m
    /// (a wake shed into the air needs where the body is).
    pub rotation: [[f64; 3]; 3],
    pub position: V3,
    /// V_f, m/s, and omega, rad/s, body axes.
    pub velocity: V3,
    pub omega: V3,
    /// q, qdot, qddot (rad or m, per second, per second squared).
    pub q: &'a [f64],
    pub qdot: &'a [f64],
    pub qddot: &'a [f64],
    /// Air density, kg/m^3.
    pub density: f64,
}

/// `d(force, moment)/d(Vdot_f, omegadot)` of loads that depend on the body
/// accelerations (rows force then moment, columns Vdot_f then omegadot).
pub type LoadRate = [[f64; 6]; 6];

/// The aerodynamic loads of one instant, about O, body axes: the part that
/// does not depend on the body accelerations, and the derivative of the
/// rest with respect to them (the apparent mass), if any.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct AeroLoads {
    pub loads: Loads,
    pub rate: Option<LoadRate>,
}

impl AeroLoads {
    /// The loads at the body accelerations `(Vdot_f, omegadot)`.
    pub fn at(&self, accelerations: &[f64; 6]) -> Loads {
        let mut out = self.loads;
        if let Some(b) = &self.rate {
            for r in 0..3 {
                for (c, a) in accelerations.iter().enumerate() {
                    out.force[r] += b[r][c] * a;
                    out.moment[r] += b[3 + r][c] * a;
                }
            }
        }
        out
    }
}

/// Forces at points fixed to bodies: what the actuator loads of docs/physics.md
/// section 6 need from the aerodynamics.
#[derive(Debug, Clone, Default)]
pub struct PointLoads {
    /// Body of each point.
    pub body: Vec<usize>,
    /// The points in F at q = 0, m.
    pub point0: Vec<V3>,
    /// The forces, N, body axes.
    pub force: Vec<V3>,
}

/// What the lattice did, counted since the kernel was made.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct LatticeStats {
    /// Lattices assembled and factored from scratch.
    pub factorizations: usize,
    /// Lattices assembled and solved with borrowed factors.
    pub refits: usize,
    /// Shapes factored because borrowed factors stopped paying: the
    /// previous shape's needed more than
    /// [`quasi_steady::REFIT_MAX_STEPS`] steps (this one is then factored
    /// afresh, and counted in `factorizations` too), or a refitted
    /// lattice's failed to converge (it factored itself).
    pub refactored: usize,
    /// Onsets solved directly (the baseline: a refined solve and a velocity
    /// product per evaluation).
    pub direct_solves: usize,
    /// Unit-solution sets made (6 + nj refined solves at once).
    pub bases: usize,
    /// Evaluations by superposition of unit solutions.
    pub superposed: usize,
    /// Shapes that were their own mirror image, solved as two half systems.
    pub mirrored: usize,
    /// Interpolants built through stencils of exact shapes (their shapes
    /// are counted above as exact shapes).
    pub interpolants: usize,
    /// Segments interpolated along straight paths of the joints, and those
    /// solved but rejected for their error estimate (their shapes are
    /// counted above as exact shapes).
    pub segments: usize,
    pub segments_rejected: usize,
    /// Shapes evaluated from an interpolant instead of a lattice.
    pub interpolated: usize,
    /// Unsteady terms solved on an exact shape (quasi-unsteady: a solve of
    /// the time-differentiated system per evaluation of a moving shape).
    pub unsteady_solves: usize,
}

/// An aerodynamic model: the aerodynamic part of the external-loads stage.
///
/// [`Self::loads`] is called once per evaluation, before the coupled solve;
/// [`Self::point_loads`] after it, only when the actuator loads are asked
/// for, with the solved body accelerations; [`Self::advance`] once per
/// accepted time step, for models with state of their own (a shed wake;
/// the fixed-step RK4 runner calls it, `solve_ivp` reports no accepted
/// steps).
pub trait Aerodynamics: std::fmt::Debug + Send {
    /// The model's name as the Python API spells it.
    fn name(&self) -> &'static str;

    /// Panels of the lattice (0 for none).
    fn n_panels(&self) -> usize;

    /// The loads at `motion`; `forces`: the panel forces of this instant
    /// will be asked for (by [`Self::point_loads`] or
    /// [`Self::panel_forces`]).
    fn loads(&mut self, motion: &Motion<'_>, forces: bool) -> CoreResult<AeroLoads>;

    /// The point forces of the last [`Self::loads`] at the body
    /// accelerations `(Vdot_f, omegadot)`, into `out`.
    fn point_loads(&mut self, accelerations: &[f64; 6], out: &mut PointLoads);

    /// The quasi-steady panel forces of the last evaluation (`n x 3`, N).
    fn panel_forces(&mut self) -> &[f64];

    /// The circulations of the last evaluation, m^2/s.
    fn circulation(&mut self) -> &[f64];

    /// What the lattice has done so far.
    fn stats(&self) -> LatticeStats;

    /// Advance the model's own state over an accepted step ending at time
    /// `t` in state `motion` (the unsteady lattice sheds its wake).
    fn advance(&mut self, _t: f64, _motion: &Motion<'_>) -> CoreResult<()> {
        Ok(())
    }

    /// Forget the model's own state: the next evaluation starts afresh (the
    /// unsteady lattice lays the wake of a steady flight at that state).
    fn restart(&mut self) {}

    /// The model's shed wake, if it has one: its nodes (`(rows + 1) x
    /// n_strips x 2 x 3`, earth axes, m), ring circulations (`rows x
    /// n_strips`, m^2/s) and number of strips.
    fn wake(&self) -> Option<(Vec<f64>, Vec<f64>, usize)> {
        None
    }
}
