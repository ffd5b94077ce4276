//! `Robot.to_urdf`: the model as URDF text (see `crate::model::urdf_export`).

use super::errors::{guard, IntoPyResult};
use super::robot::PyRobot;
use pyo3::prelude::*;

#[pymethods]
impl PyRobot {
    /// The robot as URDF text; also written to `path` when given.
    ///
    /// Moving links' frames are their joint frames and carry the inertias; every other frame
    /// (DH link frames, tool, welded URDF links) is a massless link on a fixed joint. Reading
    /// the text back (`Robot.from_urdf_string`, Pinocchio, MuJoCo) gives the same kinematics and
    /// dynamics to ~1e-15. Gravity and the DH table are recorded in comments only.
    #[pyo3(signature = (path=None))]
    fn to_urdf(&self, path: Option<std::path::PathBuf>) -> PyResult<String> {
        let model = self.model();
        let xml = guard(|| model.to_urdf().py())?;
        if let Some(p) = path {
            std::fs::write(&p, &xml)
                .map_err(|e| crate::Error::Io {
                    path: p.display().to_string(),
                    message: e.to_string(),
                })
                .py()?;
        }
        Ok(xml)
    }
}
