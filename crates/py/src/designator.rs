//! `prospect.Designator`: entity descriptions in the paper's text syntax,
//! parsed, printed, built from Python values and read back as Python
//! values.
//!
//! Values map one to one: a symbol is a `str`, an integer an `int`, a real
//! a `float`, a pose a (4, 4) numpy array (or, in `to_dict`, a
//! `{"position": [x, y, z], "orientation": [qx, qy, qz, qw]}` dict), a list
//! a `list`, a nested description a `Designator` (or, in `to_dict`, a dict
//! with a `"kind"` key). Text values (`"..."` in the syntax) read back as
//! `str` too.

use numpy::{AllowTypeChange, PyArrayLike2, PyUntypedArray};
use prospect_designators::{Designator, Kind, Pose, Quantifier, Value};
use prospect_fetch_deliver::pose::{from_desig, to_desig};
use pyo3::IntoPyObjectExt;
use pyo3::exceptions::{PyKeyError, PyTypeError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

use crate::arrays::{pose_from_view, pose_to_array};
use crate::errors::Error;

/// An entity description: `(an action (type picking-up) (arm left))`.
///
/// Build one with `Designator.parse(text)`, `Designator.from_dict(d)` or
/// `Designator(kind, type=None, props=None, quantifier=None)`; `str(d)` is
/// its text, which parses back to an equal designator.
#[pyclass(module = "prospect", name = "Designator", frozen, eq, hash)]
#[derive(Clone, PartialEq)]
pub struct PyDesignator {
    /// The designator.
    pub inner: Designator,
}

impl std::hash::Hash for PyDesignator {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        self.inner.to_string().hash(state);
    }
}

impl From<Designator> for PyDesignator {
    fn from(inner: Designator) -> Self {
        PyDesignator { inner }
    }
}

fn kind_of(word: &str) -> Result<Kind, Error> {
    Kind::from_word(word).ok_or_else(|| {
        Error::Value(format!(
            "unknown designator kind \"{word}\" (kinds: action, object, location, motion)"
        ))
    })
}

fn quantifier_of(word: &str) -> Result<Quantifier, Error> {
    Quantifier::from_word(word).ok_or_else(|| {
        Error::Value(format!(
            "unknown quantifier \"{word}\" (quantifiers: a, an, the)"
        ))
    })
}

/// A designator from a dict: `{"kind": ..., "quantifier": ... (optional),
/// key: value, ...}`, keys in order.
fn from_dict(d: &Bound<'_, PyDict>) -> Result<Designator, Error> {
    let kind: String = d
        .get_item("kind")?
        .ok_or_else(|| Error::Value("a designator dict needs a \"kind\" key".into()))?
        .extract()?;
    let kind = kind_of(&kind)?;
    let quantifier = match d.get_item("quantifier")? {
        Some(q) => quantifier_of(&q.extract::<String>()?)?,
        None => Quantifier::indefinite_for(kind),
    };
    let mut out = Designator::new(quantifier, kind);
    for (k, v) in d.iter() {
        let key: String = k.extract()?;
        if key == "kind" || key == "quantifier" {
            continue;
        }
        out = out.with_repeated(key.as_str(), value_from_py(&v)?);
    }
    Ok(out)
}

/// A designator pose from a dict `{"position": [..3], "orientation": [..4]}`
/// (orientation optional, `[x, y, z, w]`).
fn pose_from_dict(d: &Bound<'_, PyDict>) -> Result<Pose, Error> {
    let position: [f64; 3] = d
        .get_item("position")?
        .ok_or_else(|| Error::Value("a pose dict needs a \"position\"".into()))?
        .extract()?;
    let orientation: [f64; 4] = match d.get_item("orientation")? {
        Some(o) => o.extract()?,
        None => [0.0, 0.0, 0.0, 1.0],
    };
    if position.iter().chain(&orientation).any(|v| !v.is_finite()) {
        return Err(Error::Value("a pose has a non-finite number".into()));
    }
    let norm = orientation.iter().map(|v| v * v).sum::<f64>().sqrt();
    if (norm - 1.0).abs() > 1e-6 {
        return Err(Error::Value(format!(
            "a pose's orientation must be a unit quaternion [x, y, z, w], its norm is {norm}"
        )));
    }
    Ok(Pose::new(position, orientation))
}

/// A designator value from a Python value.
pub fn value_from_py(v: &Bound<'_, PyAny>) -> Result<Value, Error> {
    if let Ok(d) = v.cast::<PyDesignator>() {
        return Ok(Value::Designator(d.get().inner.clone()));
    }
    if v.is_instance_of::<PyBool>() {
        return Err(Error::Py(PyTypeError::new_err(
            "designator values cannot be bool: use a symbol such as \"true\"",
        )));
    }
    if v.is_instance_of::<PyInt>() {
        return Ok(Value::Int(v.extract()?));
    }
    if v.is_instance_of::<PyFloat>() {
        return Ok(Value::Number(v.extract()?));
    }
    if let Ok(s) = v.cast::<PyString>() {
        return Ok(Value::symbol(&s.to_cow()?));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        if d.contains("kind")? {
            return Ok(Value::Designator(from_dict(d)?));
        }
        if d.contains("position")? {
            return Ok(Value::Pose(pose_from_dict(d)?));
        }
        return Err(Error::Value(
            "a dict value must be a designator (with \"kind\") or a pose (with \"position\")"
                .into(),
        ));
    }
    if v.cast::<PyUntypedArray>().is_ok() {
        let a: PyArrayLike2<'_, f64, AllowTypeChange> = v.extract()?;
        let iso = pose_from_view(a.as_array(), &|| "a pose value".to_string())?;
        return Ok(Value::Pose(to_desig(&iso)));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let items: Vec<Bound<'_, PyAny>> = v.extract()?;
        return Ok(Value::List(
            items.iter().map(value_from_py).collect::<Result<_, _>>()?,
        ));
    }
    Err(Error::Py(PyTypeError::new_err(format!(
        "cannot use a {} as a designator value (str, int, float, (4, 4) array, list, dict or Designator)",
        v.get_type().name()?
    ))))
}

/// A designator value as a Python value: poses as (4, 4) arrays, nested
/// descriptions as `Designator`.
pub fn value_to_py(py: Python<'_>, v: &Value) -> PyResult<Py<PyAny>> {
    Ok(match v {
        Value::Symbol(s) => s.as_str().into_py_any(py)?,
        Value::Int(i) => i.into_py_any(py)?,
        Value::Number(x) => x.into_py_any(py)?,
        Value::String(s) => s.into_py_any(py)?,
        Value::Pose(p) => pose_to_array(py, &from_desig(p)).into_any().unbind(),
        Value::List(items) => {
            let list = PyList::empty(py);
            for x in items {
                list.append(value_to_py(py, x)?)?;
            }
            list.into_any().unbind()
        }
        Value::Designator(d) => PyDesignator::from(d.clone()).into_py_any(py)?,
    })
}

/// A designator value as plain JSON-like Python data (`to_dict`).
fn value_to_plain(py: Python<'_>, v: &Value) -> PyResult<Py<PyAny>> {
    Ok(match v {
        Value::Pose(p) => {
            let d = PyDict::new(py);
            d.set_item("position", p.position.to_vec())?;
            d.set_item("orientation", p.orientation.to_vec())?;
            d.into_any().unbind()
        }
        Value::List(items) => {
            let list = PyList::empty(py);
            for x in items {
                list.append(value_to_plain(py, x)?)?;
            }
            list.into_any().unbind()
        }
        Value::Designator(d) => to_plain(py, d)?.into_any().unbind(),
        other => value_to_py(py, other)?,
    })
}

fn to_plain<'py>(py: Python<'py>, d: &Designator) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    out.set_item("kind", d.kind().as_str())?;
    out.set_item("quantifier", d.quantifier().as_str())?;
    for (k, v) in d.props() {
        if !out.contains(k.as_str())? {
            out.set_item(k.as_str(), value_to_plain(py, v)?)?;
        }
    }
    Ok(out)
}

#[pymethods]
impl PyDesignator {
    /// `Designator(kind, type=None, props=None, quantifier=None)`: a
    /// description of `kind` ("action", "object", "location", "motion"),
    /// with `type` first, then `props` (a dict or a list of (key, value)
    /// pairs, in order).
    #[new]
    #[pyo3(signature = (kind, r#type=None, props=None, quantifier=None))]
    fn new(
        kind: &str,
        r#type: Option<&str>,
        props: Option<&Bound<'_, PyAny>>,
        quantifier: Option<&str>,
    ) -> Result<PyDesignator, Error> {
        let kind = kind_of(kind)?;
        let q = match quantifier {
            Some(q) => quantifier_of(q)?,
            None => Quantifier::indefinite_for(kind),
        };
        let mut d = Designator::new(q, kind);
        if let Some(t) = r#type {
            d = d.with("type", t);
        }
        if let Some(props) = props {
            let pairs: Vec<(String, Bound<'_, PyAny>)> = match props.cast::<PyDict>() {
                Ok(dict) => dict
                    .iter()
                    .map(|(k, v)| Ok((k.extract()?, v)))
                    .collect::<PyResult<_>>()?,
                Err(_) => props.extract()?,
            };
            for (k, v) in pairs {
                d = d.with_repeated(k.as_str(), value_from_py(&v)?);
            }
        }
        Ok(d.into())
    }

    /// Parses the text syntax; raises `ParseError` with line and column.
    #[staticmethod]
    fn parse(text: &str) -> Result<PyDesignator, Error> {
        Ok(prospect_designators::parse_designator(text)?.into())
    }

    /// A designator from a dict `{"kind": ..., "quantifier": ... (optional),
    /// key: value, ...}`; nested dicts with a "kind" are designators, dicts
    /// with a "position" are poses.
    #[staticmethod]
    fn from_dict(d: &Bound<'_, PyDict>) -> Result<PyDesignator, Error> {
        Ok(from_dict(d)?.into())
    }

    /// "action", "object", "location" or "motion".
    #[getter]
    fn kind(&self) -> &'static str {
        self.inner.kind().as_str()
    }

    /// "a", "an" or "the".
    #[getter]
    fn quantifier(&self) -> &'static str {
        self.inner.quantifier().as_str()
    }

    /// The value of the `type` key, if it is a symbol.
    #[getter]
    fn r#type(&self) -> Option<String> {
        self.inner.type_name().map(str::to_owned)
    }

    /// The keys, in order (a repeated key appears each time).
    fn keys(&self) -> Vec<String> {
        self.inner
            .props()
            .iter()
            .map(|(k, _)| k.as_str().to_owned())
            .collect()
    }

    /// `(key, value)` pairs, in order.
    fn items(&self, py: Python<'_>) -> PyResult<Vec<(String, Py<PyAny>)>> {
        self.inner
            .props()
            .iter()
            .map(|(k, v)| Ok((k.as_str().to_owned(), value_to_py(py, v)?)))
            .collect()
    }

    /// The value of the first `key`, or `default`.
    #[pyo3(signature = (key, default=None))]
    fn get(
        &self,
        py: Python<'_>,
        key: &str,
        default: Option<Py<PyAny>>,
    ) -> PyResult<Option<Py<PyAny>>> {
        match self.inner.get(key) {
            Some(v) => Ok(Some(value_to_py(py, v)?)),
            None => Ok(default),
        }
    }

    fn __getitem__(&self, py: Python<'_>, key: &str) -> PyResult<Py<PyAny>> {
        match self.inner.get(key) {
            Some(v) => value_to_py(py, v),
            None => Err(PyKeyError::new_err(key.to_owned())),
        }
    }

    fn __contains__(&self, key: &str) -> bool {
        self.inner.has(key)
    }

    fn __len__(&self) -> usize {
        self.inner.props().len()
    }

    /// A new description with `key` set to `value` (the first `key`
    /// replaced in place, or appended); it has no grounding history.
    fn with_key(&self, key: &str, value: &Bound<'_, PyAny>) -> Result<PyDesignator, Error> {
        Ok(self.inner.clone().with(key, value_from_py(value)?).into())
    }

    /// A new description without any `key`.
    fn without(&self, key: &str) -> PyDesignator {
        self.inner.clone().without(key).into()
    }

    /// Plain data: `{"kind", "quantifier", key: value, ...}` with poses as
    /// `{"position", "orientation"}` and nested designators as dicts; reads
    /// back with `from_dict` (a repeated key keeps its first value).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        to_plain(py, &self.inner)
    }

    /// Whether reasoning rules produced this designator (it is a grounding).
    #[getter]
    fn is_grounded(&self) -> bool {
        self.inner.is_grounded()
    }

    /// Which solution of its description this grounding is (from 0).
    #[getter]
    fn solution_index(&self) -> Option<u32> {
        self.inner.solution_index()
    }

    /// The designator this one was grounded from.
    #[getter]
    fn source(&self) -> Option<PyDesignator> {
        self.inner.source().cloned().map(Into::into)
    }

    /// The description as written, before any grounding.
    #[getter]
    fn first(&self) -> PyDesignator {
        self.inner.first().clone().into()
    }

    /// The keys the reasoning rules added, with their values.
    fn inferred(&self, py: Python<'_>) -> PyResult<Vec<(String, Py<PyAny>)>> {
        self.inner
            .inferred()
            .iter()
            .map(|(k, v)| Ok((k.as_str().to_owned(), value_to_py(py, v)?)))
            .collect()
    }

    fn __str__(&self) -> String {
        self.inner.to_string()
    }

    fn __repr__(&self) -> String {
        format!("Designator.parse({:?})", self.inner.to_string())
    }
}
