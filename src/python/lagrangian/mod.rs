//! Bindings for `crate::lagrangian`: the `PlanarElbow` systems, the `Coupling` result (and the
//! sample-based analysis Python systems and robots use), `JointTrajectory`, `simulate` with its
//! `SimulationResult`, and the drive comparison. Inputs accept one row `(n,)` or a batch
//! `(N, n)` where the Robot methods do.
//!
//! One file per Python class ([`planar_elbow`], [`coupling`] with `Robot.coupling`,
//! [`trajectory`], [`simulation_result`]) and one for the module functions ([`functions`]);
//! this file keeps the helpers they share and the registration.
//!
//! The row mapper [`map`] is this area's own: serial, with no `Model` or `Data` (the systems here
//! are not rigid-body trees), and a Python float for a scalar item. The Robot mapper
//! (`PyRobot::map_rows_in`) needs a model, runs in parallel and rejects non-finite outputs, so it
//! does not fit without changing what these methods return.

mod coupling;
mod functions;
mod planar_elbow;
mod simulation_result;
mod trajectory;

pub use coupling::PyCoupling;
pub(crate) use coupling::STUBS_COUPLING;
pub use planar_elbow::PyPlanarElbow;
pub(crate) use planar_elbow::STUBS_PLANAR_ELBOW;
pub use simulation_result::PySimulationResult;
pub(crate) use simulation_result::STUBS_SIMULATION_RESULT;
pub use trajectory::PyJointTrajectory;
pub(crate) use trajectory::STUBS_JOINT_TRAJECTORY;

use super::convert::{self, Rows};
use super::errors::{guard, DimensionError, IntoPyResult};
use pyo3::prelude::*;

/// Evaluate `f(rows, out)` per row of the inputs (unbatched inputs broadcast); returns `item`
/// shaped output, `(N, *item)` when any input is batched, and a float for a scalar item.
fn map<'py>(
    py: Python<'py>,
    inputs: &[&Rows],
    item: &[usize],
    f: impl Fn(&[&[f64]], &mut [f64]) -> crate::Result<()>,
) -> PyResult<Bound<'py, PyAny>> {
    let out_len: usize = item.iter().product();
    let batch = convert::batch_len(inputs)?;
    let (batched, n) = (batch.is_some(), batch.unwrap_or(1));
    let mut out = convert::alloc(n.saturating_mul(out_len), "output")?;
    let stop = crate::parallel::Interrupt::new();
    guard(|| {
        for s in 0..n {
            if s % 1024 == 0 {
                stop.poll().py()?;
            }
            let rows: Vec<&[f64]> = inputs
                .iter()
                .map(|r| r.row(if r.batched { s } else { 0 }))
                .collect();
            f(&rows, &mut out[s * out_len..(s + 1) * out_len]).py()?;
        }
        Ok(())
    })?;
    if !batched && item.is_empty() {
        return Ok(out[0].into_pyobject(py)?.into_any());
    }
    convert::array(py, &convert::out_shape(batched, n, item), out)
}

fn params(obj: Option<&Bound<'_, PyAny>>, what: &str) -> PyResult<Option<Vec<f64>>> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else {
        return Ok(None);
    };
    let (data, shape) = convert::to_f64_array(obj, what)?;
    if shape.len() != 1 {
        return Err(DimensionError::new_err(format!(
            "{what}: expected a 1-D sequence, got shape {}",
            convert::shape_str(&shape)
        )));
    }
    Ok(Some(data))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyPlanarElbow>()?;
    m.add_class::<PyCoupling>()?;
    m.add_class::<PyJointTrajectory>()?;
    m.add_class::<PySimulationResult>()?;
    functions::register(m)?;
    Ok(())
}
