//! Results as plain Python values: anything the Rust crates serialise (the
//! same serde output the CLI prints with `--json`) becomes dicts, lists,
//! str, int, float, bool and None, so that `to_dict()` in Python has the
//! CLI's keys by construction.

use pyo3::IntoPyObjectExt;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use serde::Serialize;
use serde_json::Value;

use crate::errors::Error;

/// A JSON value as a Python object.
pub fn to_py(py: Python<'_>, v: &Value) -> PyResult<Py<PyAny>> {
    Ok(match v {
        Value::Null => py.None(),
        Value::Bool(b) => b.into_py_any(py)?,
        Value::Number(n) => match (n.as_i64(), n.as_u64()) {
            (Some(i), _) => i.into_py_any(py)?,
            (None, Some(u)) => u.into_py_any(py)?,
            _ => n.as_f64().unwrap_or(f64::NAN).into_py_any(py)?,
        },
        Value::String(s) => s.into_py_any(py)?,
        Value::Array(a) => {
            let list = PyList::empty(py);
            for x in a {
                list.append(to_py(py, x)?)?;
            }
            list.into_any().unbind()
        }
        Value::Object(o) => {
            let d = PyDict::new(py);
            for (k, x) in o {
                d.set_item(k, to_py(py, x)?)?;
            }
            d.into_any().unbind()
        }
    })
}

/// Anything serialisable as a Python object (via its JSON form).
pub fn serialize<T: Serialize>(py: Python<'_>, value: &T) -> Result<Py<PyAny>, Error> {
    let v = serde_json::to_value(value)
        .map_err(|e| Error::Value(format!("cannot convert a result to Python: {e}")))?;
    Ok(to_py(py, &v)?)
}
