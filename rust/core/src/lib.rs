//! morphwing-core: the physics of morphing-wing flight, free of Python.
//!
//! Everything here works in the body frame F of the aircraft (x forward,
//! y right, z down), SI units, radians. The Python extension
//! (`rust/py`, the `morphwing._core` module) only converts arrays and errors.
//!
//! * [`vlm`]: the vortex-lattice method of SPEC.md section 5: Biot-Savart
//!   kernels, the frozen [`vlm::Lattice`], and the factor-once
//!   [`vlm::SteadySolver`].
//! * [`model`]: the tree of bodies with its mass elements: mass sums,
//!   point kinematics, generalized actuator forces.
//! * [`flight`]: the state derivative in flight in one call, with the
//!   lattice reused while the shape stays put and refitted when it moves.
//! * [`shapes`]: interpolation of the lattice's solutions between exact
//!   shapes (along a straight path of the joints, about a settling shape).
#![deny(unsafe_code)]

pub mod error;
pub mod flight;
pub mod model;
pub mod shapes;
mod simd;
pub mod vlm;

pub use error::{CoreError, CoreResult};
