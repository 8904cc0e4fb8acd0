//! morphwing-core: the physics of morphing-wing flight, free of Python.
//!
//! Everything here works in the body frame F of the aircraft (x forward,
//! y right, z down), SI units, radians. The Python extension
//! (`rust/py`, the `morphwing._core` module) only converts arrays and errors.
//!
//! * [`vlm`]: the vortex-lattice method of docs/physics.md section 5: Biot-Savart
//!   kernels, the frozen [`vlm::Lattice`], and the factor-once
//!   [`vlm::SteadySolver`].
//! * [`model`]: the tree of bodies with its mass elements: mass sums,
//!   point kinematics, generalized actuator forces.
//! * [`aero`]: the aerodynamic models of flight (none, quasi-steady,
//!   quasi-unsteady) behind one trait, the lattice's shape cache.
//! * [`flight`]: the state derivative in flight in one call, as named
//!   stages (kinematics, mass sums, external loads, the coupled solve,
//!   joint loads, the record); the actuators.
//! * [`shapes`]: interpolation of the lattice's solutions between exact
//!   shapes (along a straight path of the joints, about a settling shape).
#![deny(unsafe_code)]

pub mod aero;
pub mod error;
pub mod flight;
pub mod model;
pub mod record;
pub mod shapes;
mod simd;
pub mod vlm;

pub use error::{CoreError, CoreResult};
