//! The Python exception tree of morphwing, and the one conversion from core
//! errors.
//!
//! ```text
//! MorphwingError                 base of everything morphwing raises
//! ├── ConfigError                a configuration file or description is invalid
//! ├── InputError                 an argument has the wrong shape, dtype or value
//! ├── GeometryError              a panel or body cannot be built (degenerate)
//! └── SolverError                a linear system is singular or ill-conditioned
//! ```

use morphwing_core::CoreError;
use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;
use pyo3::PyErr;

create_exception!(
    morphwing._core,
    MorphwingError,
    PyException,
    "Base class of every error morphwing raises."
);
create_exception!(
    morphwing._core,
    ConfigError,
    MorphwingError,
    "A configuration file or description is invalid: the message names the file, the key path, the value and the rule."
);
create_exception!(
    morphwing._core,
    InputError,
    MorphwingError,
    "An argument has the wrong shape, dtype or value."
);
create_exception!(
    morphwing._core,
    GeometryError,
    MorphwingError,
    "A panel or body is degenerate (zero area, coincident points, NaN)."
);
create_exception!(
    morphwing._core,
    SolverError,
    MorphwingError,
    "A linear system is singular or too badly conditioned to solve."
);

/// Wrapper so that `?` turns a core error into the right Python exception.
#[derive(Debug)]
pub struct PyCoreError(pub CoreError);

impl From<CoreError> for PyCoreError {
    fn from(e: CoreError) -> Self {
        Self(e)
    }
}

impl From<PyCoreError> for PyErr {
    fn from(e: PyCoreError) -> Self {
        let msg = e.0.to_string();
        match e.0 {
            CoreError::Shape { .. }
            | CoreError::NotFinite { .. }
            | CoreError::InvalidArgument { .. }
            | CoreError::TooLarge { .. } => InputError::new_err(msg),
            CoreError::DegeneratePanel { panel, .. } => Python::attach(|py| {
                // The panel's index as a field of the error, for the caller
                // to name the surface and grid position.
                let err = GeometryError::new_err(msg);
                let _ = err.value(py).setattr("panel", panel);
                err
            }),
            CoreError::SingularSystem { .. }
            | CoreError::SingularInertia { .. }
            | CoreError::SingularDrivenJoints { .. } => SolverError::new_err(msg),
        }
    }
}
