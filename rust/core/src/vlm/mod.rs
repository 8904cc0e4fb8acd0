//! The vortex-lattice method (docs/physics.md section 5).
//!
//! * [`kernels`]: Biot-Savart velocity of straight and semi-infinite
//!   filaments and of horseshoe vortices, for unit circulation.
//! * [`lattice`]: the frozen panel geometry ([`Lattice`]).
//! * [`solver`]: influence-matrix assembly, the factor-once
//!   [`SteadySolver`], Kutta-Joukowski panel forces, totals about a point,
//!   Trefftz-plane induced drag.
//! * [`unsteady`]: ring vortices and a shed wake ([`unsteady::UnsteadyLattice`]).

pub mod kernels;
pub mod lattice;
pub mod linear;
pub mod mirror;
pub mod solver;
pub mod unsteady;

pub use lattice::Lattice;
pub use mirror::Mirror;
pub use solver::{
    assemble_normalwash, assemble_velocity, induced_velocity, induced_velocity_in, total_force_moment,
    trefftz_drag, OnsetBasis, Solution, SteadySolver,
};
