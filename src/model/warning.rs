//! [`ModelWarning`]: what a loader accepted but found suspicious, as data a program can act on
//! (Python receives each one's [`Display`](std::fmt::Display) text).

use std::fmt;

/// Something a model was built from that was accepted but looks wrong (listed in
/// [`super::Model::warnings`]). Its `Display` is the sentence a person reads.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[non_exhaustive]
pub enum ModelWarning {
    /// A body's inertia is physically inconsistent (see
    /// [`crate::spatial::Inertia::physical_issues`]) but was accepted (not strict).
    InconsistentInertia {
        /// Which body or link (`"link 2 inertia"`, `"link 'wrist' (URDF line 12)"`).
        body: String,
        /// What is wrong with it.
        issue: String,
    },
    /// A joint axis that was not a unit vector, normalised.
    AxisNormalised {
        /// Which element (a URDF joint, with its place in the file).
        element: String,
        /// The axis as given.
        axis: [f64; 3],
        /// Its norm.
        norm: f64,
    },
    /// A mimic relation ignored because one of its joints is fixed.
    MimicIgnored {
        /// Which element (a URDF joint, with its place in the file).
        element: String,
        /// The mimicking joint.
        joint: String,
        /// The joint it follows.
        mimicked: String,
    },
    /// A note in words (given to [`super::ModelBuilder::warn`], or read back from a dict).
    Note(String),
}

impl fmt::Display for ModelWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ModelWarning::InconsistentInertia { body, issue } => write!(f, "{body}: {issue}"),
            ModelWarning::AxisNormalised {
                element,
                axis,
                norm,
            } => {
                let unit = axis.map(|x| x / norm);
                write!(
                    f,
                    "{element}: axis {axis:?} is not a unit vector (norm {norm}); normalised to {:?}",
                    unit.as_slice()
                )
            }
            ModelWarning::MimicIgnored {
                element,
                joint,
                mimicked,
            } => write!(
                f,
                "{element}: ignored, joint '{joint}' or '{mimicked}' is fixed"
            ),
            ModelWarning::Note(s) => f.write_str(s),
        }
    }
}
