//! The one error type of the core. Messages carry the offending values so
//! that the Python layer can show them unchanged.

use thiserror::Error;

/// Every way a core computation can refuse its input or fail.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum CoreError {
    /// An input array has the wrong length or shape.
    #[error("{name}: expected {expected}, got {got}")]
    Shape {
        name: &'static str,
        expected: String,
        got: String,
    },
    /// A value is NaN or infinite.
    #[error("{name}[{index}] is not finite ({value})")]
    NotFinite {
        name: &'static str,
        index: usize,
        value: f64,
    },
    /// A panel of the lattice cannot carry a vortex.
    #[error("panel {panel} is degenerate: {reason}")]
    DegeneratePanel { panel: usize, reason: String },
    /// A scalar argument is outside its valid range.
    #[error("{name} = {value} is invalid: {rule}")]
    InvalidArgument {
        name: &'static str,
        value: f64,
        rule: &'static str,
    },
    /// The influence matrix is singular or too badly conditioned to trust.
    #[error(
        "the vortex-lattice system is singular or badly conditioned \
         (pivot ratio {pivot_ratio:.3e} < {threshold:.1e}); look for \
         overlapping or coincident panels, or panels lying on another \
         panel's trailing legs"
    )]
    SingularSystem { pivot_ratio: f64, threshold: f64 },
    /// The coupled equations of motion have no unique solution.
    #[error(
        "the spatial inertia at O{} is singular (mass {mass} kg): the \
         equations of motion have no unique solution; check the mass \
         elements' masses and inertias",
        if *apparent_mass { " minus the apparent mass of the lattice" } else { "" }
    )]
    SingularInertia { mass: f64, apparent_mass: bool },
    /// The load-driven joints' rows of the mass matrix are singular.
    #[error(
        "the mass matrix of the load-driven joints is singular (joint {joint}, \
         pivot {pivot:.3e}): a load-driven joint must move some mass (or a \
         rotor inertia) of its own"
    )]
    SingularDrivenJoints { joint: usize, pivot: f64 },
    /// A computation would need more memory than the machine has free.
    #[error(
        "{what} needs about {:.1} GB, more than 80 % of the {:.1} GB of memory \
         available: use fewer panels, fewer wake rows or fewer steps",
        bytes / 1e9,
        available / 1e9
    )]
    TooLarge {
        what: String,
        bytes: f64,
        available: f64,
    },
}

/// Result alias of the core.
pub type CoreResult<T> = Result<T, CoreError>;

/// Check that `values` holds `rows` rows of `cols` numbers.
pub fn check_len(name: &'static str, values: &[f64], rows: usize, cols: usize) -> CoreResult<()> {
    if values.len() == rows * cols {
        Ok(())
    } else {
        Err(CoreError::Shape {
            name,
            expected: format!("{rows} x {cols} = {} numbers", rows * cols),
            got: format!("{} numbers", values.len()),
        })
    }
}

/// Check that every value is finite.
pub fn check_finite(name: &'static str, values: &[f64]) -> CoreResult<()> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(index) => Err(CoreError::NotFinite {
            name,
            index,
            value: values[index],
        }),
    }
}

/// Check that `values` holds finite points, `m x 3` numbers; returns `m`.
pub fn check_points(name: &'static str, values: &[f64]) -> CoreResult<usize> {
    if values.len() % 3 != 0 {
        return Err(CoreError::Shape {
            name,
            expected: "m x 3 numbers".into(),
            got: format!("{} numbers", values.len()),
        });
    }
    check_finite(name, values)?;
    Ok(values.len() / 3)
}
