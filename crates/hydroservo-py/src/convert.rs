//! Python values to TOML and JSON text to Python values.
//!
//! A scenario given as a dict becomes TOML text and goes through the same
//! parser as a file, so a dict and the text it was read from are one
//! scenario. Results that the command line writes as JSON (`metrics.json`,
//! `claims.json`, `summary.json`) are serialised the same way and read
//! with Python's `json`, which keeps their key order.

use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

/// A dict of scenario keys as a TOML table; `path` names it in messages.
pub fn toml_table(dict: &Bound<'_, PyDict>, path: &str) -> Result<toml::Table, String> {
    let mut table = toml::Table::new();
    for (k, v) in dict.iter() {
        let key: String = k.extract().map_err(|_| format!("{path}: keys must be strings, not {}", type_name(&k)))?;
        let at = if path.is_empty() { key.clone() } else { format!("{path}.{key}") };
        table.insert(key, toml_value(&v, &at)?);
    }
    Ok(table)
}

fn toml_value(v: &Bound<'_, PyAny>, path: &str) -> Result<toml::Value, String> {
    let out_of_range = |_| format!("{path}: {v} does not fit a 64-bit integer");
    if v.is_instance_of::<PyBool>() {
        Ok(toml::Value::Boolean(v.extract().map_err(|_| format!("{path}: not a bool"))?))
    } else if v.is_instance_of::<PyInt>() {
        Ok(toml::Value::Integer(v.extract().map_err(out_of_range)?))
    } else if v.is_instance_of::<PyFloat>() {
        Ok(toml::Value::Float(v.extract().map_err(|_| format!("{path}: not a float"))?))
    } else if let Ok(s) = v.cast::<PyString>() {
        Ok(toml::Value::String(s.to_str().map_err(|e| format!("{path}: {e}"))?.to_string()))
    } else if let Ok(d) = v.cast::<PyDict>() {
        Ok(toml::Value::Table(toml_table(d, path)?))
    } else if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let items = v.try_iter().map_err(|e| format!("{path}: {e}"))?;
        let mut array = Vec::new();
        for (i, item) in items.enumerate() {
            let item = item.map_err(|e| format!("{path}[{i}]: {e}"))?;
            array.push(toml_value(&item, &format!("{path}[{i}]"))?);
        }
        Ok(toml::Value::Array(array))
    } else if v.hasattr("__index__").unwrap_or(false) {
        // numpy's integer scalars
        Ok(toml::Value::Integer(v.extract().map_err(out_of_range)?))
    } else if v.hasattr("__float__").unwrap_or(false) {
        // numpy's float32 and other real numbers
        Ok(toml::Value::Float(v.extract().map_err(|_| format!("{path}: not a real number"))?))
    } else {
        Err(format!("{path}: a {} has no TOML form (use a bool, int, float, str, list or dict)", type_name(v)))
    }
}

fn type_name(v: &Bound<'_, PyAny>) -> String {
    v.get_type().name().map_or_else(|_| "value".to_string(), |n| n.to_string())
}

/// JSON text as Python values (dicts in the text's key order).
pub fn json_to_py<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyAny>> {
    static LOADS: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
    let loads = LOADS.get_or_try_init(py, || py.import("json")?.getattr("loads").map(Bound::unbind))?;
    loads.bind(py).call1((text,))
}
