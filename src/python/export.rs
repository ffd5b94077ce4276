//! `Robot.to_urdf` (the model as URDF text, see `crate::model::urdf_export`) and the tree's
//! structure for drawing (`frame_parents`, `joint_poses`).

use super::convert;
use super::declare::{getters, robot_methods};
use super::errors::{guard, IntoPyResult};
use super::robot::PyRobot;
use crate::algorithm::kinematics;
use pyo3::prelude::*;

robot_methods! {
    section "export";

    /// The robot as URDF text; also written to `path` when given.
    ///
    /// Moving links' frames are their joint frames and carry the inertias; every other frame
    /// (DH link frames, tool, welded URDF links) is a massless link on a fixed joint. Reading
    /// the text back (`Robot.from_urdf_string`, Pinocchio, MuJoCo) gives the same kinematics and
    /// dynamics to ~1e-15. Gravity and the DH table are recorded in comments only.
    stub "(self, path: Union[str, PathLike[str], None] = None) -> str";
    #[pyo3(signature = (path=None))]
    fn to_urdf(&self, path: Option<std::path::PathBuf>) -> PyResult<String> {
        let model = self.model();
        let xml = model.to_urdf().py()?;
        if let Some(p) = path {
            write_atomically(&p, xml.as_bytes())
                .map_err(|e| crate::Error::Io {
                    path: p.display().to_string(),
                    message: e.to_string(),
                })
                .py()?;
        }
        Ok(xml)
    }

    /// World pose (4, 4) of every joint frame at `q`, shape (dof, 4, 4), or (N, dof, 4, 4) for q
    /// of shape (N, dof). Joint `i` moves about / along its axis at the origin of its frame.
    stub "(self, q: ArrayLike) -> FloatArray";
    fn joint_poses<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let model = self.model();
        let n = model.dof();
        let q = convert::rows(q, "q", n)?;
        self.map_rows(py, &[&q], &[n, 4, 4], |m, d, ins, out| {
            kinematics::forward_kinematics_unchecked(m, d, ins[0]);
            for (k, t) in d.world_from_joint.iter().enumerate() {
                convert::write_row_major(&t.to_homogeneous(), &mut out[16 * k..16 * (k + 1)]);
            }
            Ok(())
        })
    }
}

/// Write `bytes` to `path` so that a reader (or a crash) sees the old file or the new one,
/// never half of one: a temporary file in the same folder, flushed, then renamed over `path`.
fn write_atomically(path: &std::path::Path, bytes: &[u8]) -> std::io::Result<()> {
    use std::io::Write;
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => std::path::PathBuf::from("."),
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = dir.join(format!(".{name}.{}.tmp", std::process::id()));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

// The tree's structure, for drawing and for tools that rebuild the model elsewhere.
getters! {
    const STUBS_ROBOT;
    class PyRobot as "Robot";
    section "export:Robot";

    /// The joint whose body carries each frame (index into `joint_names`), -1 for frames fixed
    /// to the world; in `frame_names` order.
    frame_parents: Vec<i64> as "list[int]" =
        |s| s.model().frames.iter().map(|f| f.parent.map_or(-1, |j| j as i64)).collect();

    /// Joint axes (dof, 3): unit vectors in each joint's own frame (DH joints: z).
    joint_axes<'py>(py): Bound<'py, PyAny> as "FloatArray" = |s| {
        let m = s.model();
        let data: Vec<f64> = m.joint_axes.iter().flat_map(|a| [a.x, a.y, a.z]).collect();
        convert::array(py, &[m.dof(), 3], data)
    };
}
