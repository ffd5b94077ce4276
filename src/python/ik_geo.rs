//! `Robot.ik_all`'s geometric path (`ik_geo::ik_all`): the `IkFree` record of a solution family,
//! the parsing of `locked=` and `q_rest=`, and the conversion of the result.

use super::convert;
use super::errors::{guard, IntoPyResult, InvalidParameterError};
use super::ik::PyIkSolutions;
use crate::algorithm::ik_geo::families::Family;
use crate::algorithm::ik_geo::geometry::Chain;
use crate::algorithm::ik_geo::{
    ik_all_family, ik_all_on_flat, FreeFamily, IkAllFlat, IkAllOptions,
};
use std::cell::RefCell;
use std::sync::Arc;

thread_local! {
    /// The last (model, frame) chain solved on this thread, with its family.
    static LAST: RefCell<Option<(Arc<Model>, usize, Chain, Family)>> = const { RefCell::new(None) };
}
use crate::model::Model;
use crate::spatial::SE3;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyInt, PyString};

/// A one-parameter family of IK solutions at a singular target, as data.
#[pyclass(name = "IkFree", module = "denavit._core", frozen)]
pub struct PyIkFree {
    /// "wrist" or "shoulder" ("" for the DH closed forms' families).
    #[pyo3(get)]
    kind: String,
    /// Joint indices (0-based, into q) that move along the family.
    #[pyo3(get)]
    joints: Vec<usize>,
    /// (dof,) unit tangent of the family at the first solution.
    #[pyo3(get)]
    direction: Py<PyAny>,
    /// The combination that stays fixed ("q4 + q6"), or the free joint ("q6").
    #[pyo3(get)]
    combination: String,
    /// The value of `combination` on the first solution (rad), or None.
    #[pyo3(get)]
    value: Option<f64>,
    /// The same in a sentence.
    #[pyo3(get)]
    text: String,
}

#[pymethods]
impl PyIkFree {
    fn __str__(&self) -> PyResult<String> {
        guard(|| Ok(self.text.clone()))
    }
    fn __repr__(&self) -> PyResult<String> {
        guard(|| {
            Ok(format!(
                "IkFree(kind='{}', joints={:?}, combination='{}', value={:?})",
                self.kind, self.joints, self.combination, self.value
            ))
        })
    }
    /// `"q4 + q6" in free`: substring of the sentence (as when `free` was a string).
    fn __contains__(&self, item: &Bound<'_, PyAny>) -> PyResult<bool> {
        guard(|| {
            Ok(match item.cast::<PyString>() {
                Ok(s) => self.text.contains(s.to_str()?),
                Err(_) => false,
            })
        })
    }
    /// The record as a dict (JSON-ready).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        guard(|| {
            let d = PyDict::new(py);
            d.set_item("kind", &self.kind)?;
            d.set_item("joints", self.joints.clone())?;
            d.set_item("direction", self.direction.bind(py).call_method0("tolist")?)?;
            d.set_item("combination", &self.combination)?;
            d.set_item("value", self.value)?;
            d.set_item("text", &self.text)?;
            Ok(d)
        })
    }
}

/// An `IkFree` from the geometric solver's family.
pub fn free_family(py: Python<'_>, f: &FreeFamily) -> PyResult<Py<PyIkFree>> {
    Py::new(
        py,
        PyIkFree {
            kind: f.kind.to_string(),
            joints: f.joints.clone(),
            direction: PyArray1::from_vec(py, f.direction.clone())
                .into_any()
                .unbind(),
            combination: f.combination.clone(),
            value: f.value,
            text: f.text.clone(),
        },
    )
}

/// An `IkFree` carrying only the sentence of the DH closed forms (PPP, planar 2R).
pub fn free_text(py: Python<'_>, dof: usize, text: &str) -> PyResult<Py<PyIkFree>> {
    Py::new(
        py,
        PyIkFree {
            kind: String::new(),
            joints: Vec::new(),
            direction: PyArray1::from_vec(py, vec![0.0; dof]).into_any().unbind(),
            combination: String::new(),
            value: None,
            text: text.to_string(),
        },
    )
}

/// `locked={name or index: value}` and `q_rest` as options.
pub fn options(
    model: &Model,
    locked: Option<&Bound<'_, PyDict>>,
    q_rest: Option<&Bound<'_, PyAny>>,
) -> PyResult<IkAllOptions> {
    let mut opts = IkAllOptions::default();
    if let Some(d) = locked {
        for (k, v) in d.iter() {
            let j = if let Ok(s) = k.cast::<PyString>() {
                model.joint_index(s.to_str()?).py()?
            } else if k.cast::<PyInt>().is_ok() {
                // any size of int: -1 or 10**30 is a ValueError naming the range, never
                // pyo3's OverflowError
                let i = k.extract::<super::args::Int>()?;
                i.in_range("locked: joint index", 0, model.dof() as i128 - 1)? as usize
            } else {
                return Err(InvalidParameterError::new_err(
                    "locked: keys are joint names or indices",
                ));
            };
            let x: f64 = v.extract().map_err(|_| {
                InvalidParameterError::new_err(format!(
                    "locked: the value of joint '{}' is not a number",
                    model.joint_names[j]
                ))
            })?;
            opts.locked.push((j, x));
        }
    }
    if let Some(q) = q_rest {
        opts.q_rest = Some(convert::vector(q, "q_rest", model.dof())?);
    }
    Ok(opts)
}

/// The pose in `obj` when it is a (4, 4) float64 numpy array with finite values and the last
/// row `[0, 0, 0, 1]`: the common case read without the general parser's buffers (one
/// read-only borrow, no allocation). `None` for anything else, which the general parser then
/// reads or rejects with its message.
pub fn pose44(obj: &Bound<'_, PyAny>) -> Option<SE3> {
    use numpy::{PyArray2, PyArrayMethods, PyUntypedArrayMethods};
    let a = obj.cast::<PyArray2<f64>>().ok()?;
    if a.shape() != [4, 4] {
        return None;
    }
    let ro = a.try_readonly().ok()?;
    let v = ro.as_array();
    let c = |i: usize, j: usize| v[[i, j]];
    if (0..4).any(|i| (0..4).any(|j| !c(i, j).is_finite()))
        || (0..3).any(|j| c(3, j).abs() > 1e-9)
        || (c(3, 3) - 1.0).abs() > 1e-9
    {
        return None;
    }
    Some(SE3::new(
        nalgebra::Matrix3::new(
            c(0, 0),
            c(0, 1),
            c(0, 2),
            c(1, 0),
            c(1, 1),
            c(1, 2),
            c(2, 0),
            c(2, 1),
            c(2, 2),
        ),
        nalgebra::Vector3::new(c(0, 3), c(1, 3), c(2, 3)),
    ))
}

/// Solve and convert: the geometric path of `Robot.ik_all`.
pub fn solve(
    py: Python<'_>,
    model: &Arc<Model>,
    data: &mut crate::data::Data,
    target: &SE3,
    frame: usize,
    opts: &IkAllOptions,
) -> PyResult<PyIkSolutions> {
    // the chain and its family depend on the model, the frame and the options only: keep the
    // last one per thread (the Arc held here keeps the pointer from being reused)
    let plain = opts.locked.is_empty() && opts.q_rest.is_none();
    let hit = |c: &Option<(Arc<Model>, usize, Chain, Family)>| matches!(c, Some((m, f, _, _)) if Arc::ptr_eq(m, model) && *f == frame);
    if !plain || !LAST.with(|c| hit(&c.borrow())) {
        let (chain, fam) = ik_all_family(model, data, frame, opts).py()?;
        if !plain {
            let r = ik_all_on_flat(model, &chain, fam, target).py()?;
            return convert_result(py, model.dof(), r);
        }
        LAST.with(|c| *c.borrow_mut() = Some((model.clone(), frame, chain, fam)));
    }
    let r = LAST.with(|c| match &*c.borrow() {
        Some((_, _, chain, fam)) => ik_all_on_flat(model, chain, *fam, target),
        None => Err(crate::Error::InvalidParameter {
            what: "ik_all".into(),
            message: "internal: the chain cache is empty".into(),
        }),
    });
    convert_result(py, model.dof(), r.py()?)
}

/// `IkSolutions` from the geometric solver's result.
fn convert_result(py: Python<'_>, dof: usize, r: IkAllFlat) -> PyResult<PyIkSolutions> {
    let k = r.len();
    if r.dof != dof || r.solutions.len() != k * dof {
        return Err(super::errors::DimensionError::new_err(format!(
            "internal: {} solution values for {k} solutions of {dof} joints",
            r.solutions.len()
        )));
    }
    // written straight into the numpy buffer from the flat rows: one copy
    let solutions = convert::fill_array(py, &[k, dof], |out| {
        out.copy_from_slice(&r.solutions);
        Ok(())
    })?;
    let free = match &r.free {
        Some(f) => Some(free_family(py, f)?),
        None => None,
    };
    Ok(PyIkSolutions {
        solutions: solutions.unbind(),
        within_limits: PyArray1::from_slice(py, &r.within_limits)
            .into_any()
            .unbind(),
        status: r.status.as_str().to_string(),
        free,
        detail: r.detail,
        solver: r.solver.to_string(),
    })
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyIkFree>()
}
