//! Zero-copy views of numpy arrays, with errors that name the argument.

use crate::errors::InputError;
use numpy::{PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;

/// Describe an object for an error message: `float32 array of shape (3, 4)`.
fn describe(obj: &Bound<'_, PyAny>) -> String {
    let dtype = obj.getattr("dtype").and_then(|d| d.str().map(|s| s.to_string()));
    let shape = obj.getattr("shape").and_then(|s| s.str().map(|s| s.to_string()));
    match (dtype, shape) {
        (Ok(d), Ok(s)) => format!("{d} array of shape {s}"),
        _ => obj
            .get_type()
            .name()
            .map(|n| n.to_string())
            .unwrap_or_else(|_| "object".into()),
    }
}

fn shape_text(shape: &[Option<usize>]) -> String {
    let parts: Vec<String> = shape
        .iter()
        .map(|d| d.map_or("n".to_string(), |v| v.to_string()))
        .collect();
    if parts.len() == 1 {
        format!("({},)", parts[0])
    } else {
        format!("({})", parts.join(", "))
    }
}

/// View `obj` as a C-contiguous float64 array of the given shape (`None`:
/// any length) without copying it.
pub fn view_f64<'py>(
    obj: &Bound<'py, PyAny>,
    name: &str,
    shape: &[Option<usize>],
) -> PyResult<PyReadonlyArrayDyn<'py, f64>> {
    let want = shape_text(shape);
    let arr = obj.cast::<PyArrayDyn<f64>>().map_err(|_| {
        InputError::new_err(format!(
            "{name}: expected a float64 numpy array of shape {want}, got {}",
            describe(obj)
        ))
    })?;
    let got = arr.shape();
    let ok = got.len() == shape.len() && got.iter().zip(shape).all(|(g, w)| w.is_none_or(|w| *g == w));
    if !ok {
        return Err(InputError::new_err(format!(
            "{name}: expected shape {want}, got {}",
            describe(obj)
        )));
    }
    if !arr.is_c_contiguous() {
        return Err(InputError::new_err(format!(
            "{name}: the array must be C-contiguous (pass numpy.ascontiguousarray({name}))"
        )));
    }
    arr.try_readonly()
        .map_err(|e| InputError::new_err(format!("{name}: cannot borrow the array: {e}")))
}

/// View `obj` as a 1-D C-contiguous int64 array of length `n`.
pub fn view_i64<'py>(
    obj: &Bound<'py, PyAny>,
    name: &str,
    n: Option<usize>,
) -> PyResult<numpy::PyReadonlyArrayDyn<'py, i64>> {
    let want = shape_text(&[n]);
    let arr = obj.cast::<PyArrayDyn<i64>>().map_err(|_| {
        InputError::new_err(format!(
            "{name}: expected an int64 numpy array of shape {want}, got {}",
            describe(obj)
        ))
    })?;
    let got = arr.shape();
    if got.len() != 1 || n.is_some_and(|n| got[0] != n) || !arr.is_c_contiguous() {
        return Err(InputError::new_err(format!(
            "{name}: expected a contiguous array of shape {want}, got {}",
            describe(obj)
        )));
    }
    arr.try_readonly()
        .map_err(|e| InputError::new_err(format!("{name}: cannot borrow the array: {e}")))
}

/// The slice of a contiguous view (contiguity was checked on creation).
pub fn slice<'a, T: numpy::Element>(view: &'a PyReadonlyArrayDyn<'_, T>, name: &str) -> PyResult<&'a [T]> {
    view.as_slice()
        .map_err(|e| InputError::new_err(format!("{name}: {e}")))
}

/// Non-negative int64 values as indices, an error naming `name[i]` otherwise.
pub fn indices(v: &[i64], name: &str) -> PyResult<Vec<usize>> {
    v.iter()
        .enumerate()
        .map(|(i, &x)| {
            usize::try_from(x).map_err(|_| InputError::new_err(format!("{name}[{i}] = {x} must be >= 0")))
        })
        .collect()
}

/// `(n,)` int64 component ids in `0..2^32`, an error naming the entry otherwise.
pub fn component_ids(obj: &Bound<'_, PyAny>, n: usize) -> PyResult<Vec<u32>> {
    let view = view_i64(obj, "components", Some(n))?;
    slice(&view, "components")?
        .iter()
        .enumerate()
        .map(|(i, &x)| {
            u32::try_from(x).map_err(|_| {
                InputError::new_err(format!(
                    "components[{i}] = {x} is invalid: a component id is in 0..2^32"
                ))
            })
        })
        .collect()
}

/// `(n,)` flags given as a bool numpy array.
pub fn flags(obj: &Bound<'_, PyAny>, name: &str, n: usize) -> PyResult<Vec<bool>> {
    let arr = obj.cast::<numpy::PyArrayDyn<bool>>().map_err(|_| {
        InputError::new_err(format!(
            "{name}: expected a bool numpy array of shape ({n},), got {}",
            describe(obj)
        ))
    })?;
    let view = arr
        .try_readonly()
        .map_err(|e| InputError::new_err(format!("{name}: cannot borrow the array: {e}")))?;
    if view.shape() != [n] {
        return Err(InputError::new_err(format!(
            "{name}: expected a bool numpy array of shape ({n},), got {}",
            describe(obj)
        )));
    }
    Ok(view.as_array().iter().copied().collect())
}
