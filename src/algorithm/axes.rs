//! The task axes: which rows of a 6 x n world Jacobian (or of a 6-vector pose error, rows
//! `[x, y, z, rx, ry, rz]`, linear first) an analysis or a solver works on. One type for the
//! singularity analysis ([`super::singularity::Axes`]) and the numeric IK
//! ([`super::ik::IkAxes`]), both names kept as aliases of [`TaskAxes`].
//!
//! What does not live here: the row selection itself (each algorithm reads [`TaskAxes::rows`]
//! or [`TaskAxes::mask`]).

use crate::error::{Error, Result};

/// Which task-space rows take part: all six `[vx, vy, vz, wx, wy, wz]`, the linear rows 0-2,
/// the angular rows 3-5, or chosen rows.
///
/// Parsed from text by [`str::parse`] (or [`TaskAxes::parse`]), case-insensitively:
/// `"all"` (also `"full"`, `"pose"`), `"position"` (also `"translation"`, `"linear"`, `"xyz"`),
/// `"orientation"` (also `"rotation"`, `"angular"`, `"rpy"`).
///
/// # Example
/// ```
/// use denavit::algorithm::axes::TaskAxes;
/// let a: TaskAxes = "translation".parse().unwrap();
/// assert_eq!(a, TaskAxes::Position);
/// assert_eq!(a.rows(), vec![0, 1, 2]);
/// assert_eq!(TaskAxes::from_rows(&[5, 0]).unwrap().rows(), vec![0, 5]);
/// assert!("sideways".parse::<TaskAxes>().is_err());
/// ```
#[derive(Debug, Clone, PartialEq, Eq, Hash, Default)]
pub enum TaskAxes {
    /// All six rows `[vx, vy, vz, wx, wy, wz]`. The default.
    #[default]
    All,
    /// The linear rows 0, 1, 2.
    Position,
    /// The angular rows 3, 4, 5.
    Orientation,
    /// Chosen rows (each in `0..6`; [`TaskAxes::from_rows`] sorts them and refuses repeats).
    Rows(Vec<usize>),
}

impl TaskAxes {
    /// Parse a name (see the type's docs for the accepted names).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for any other text.
    pub fn parse(s: &str) -> Result<Self> {
        match s.trim().to_ascii_lowercase().as_str() {
            "all" | "full" | "pose" => Ok(Self::All),
            "position" | "translation" | "linear" | "xyz" => Ok(Self::Position),
            "orientation" | "rotation" | "angular" | "rpy" => Ok(Self::Orientation),
            _ => Err(Error::InvalidParameter {
                what: "axes".into(),
                message: format!(
                    "'{s}' is not 'all', 'position', 'orientation' or a list of rows 0..5"
                ),
            }),
        }
    }

    /// Rows given as indices; checked (each in 0..6, no repeats, at least one), then sorted.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for an empty list, a row above 5 or a repeated row.
    pub fn from_rows(rows: &[usize]) -> Result<Self> {
        let mut r = rows.to_vec();
        r.sort_unstable();
        if r.is_empty() || r.iter().any(|&i| i > 5) || r.windows(2).any(|w| w[0] == w[1]) {
            return Err(Error::InvalidParameter {
                what: "axes".into(),
                message: format!(
                    "rows {rows:?} must be distinct indices in 0..5 (0-2 linear, 3-5 angular)"
                ),
            });
        }
        Ok(Self::Rows(r))
    }

    /// The selected row indices, in the order given (`Rows` as stored).
    pub fn rows(&self) -> Vec<usize> {
        match self {
            Self::All => (0..6).collect(),
            Self::Position => vec![0, 1, 2],
            Self::Orientation => vec![3, 4, 5],
            Self::Rows(r) => r.clone(),
        }
    }

    /// A 6-element mask of the selected rows.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a row outside `0..6` or an empty list.
    pub fn mask(&self) -> Result<[bool; 6]> {
        Ok(match self {
            Self::All => [true; 6],
            Self::Position => [true, true, true, false, false, false],
            Self::Orientation => [false, false, false, true, true, true],
            Self::Rows(r) => {
                let mut m = [false; 6];
                for &i in r {
                    if i >= 6 {
                        return Err(Error::InvalidParameter {
                            what: "axes".into(),
                            message: format!("row {i} is not in 0..6"),
                        });
                    }
                    m[i] = true;
                }
                if !m.iter().any(|x| *x) {
                    return Err(Error::InvalidParameter {
                        what: "axes".into(),
                        message: "no rows selected".into(),
                    });
                }
                m
            }
        })
    }

    /// Check rows for an analysis that indexes them directly: each in `0..6`, at least one,
    /// no repeats (what [`TaskAxes::from_rows`] guarantees).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the offending rows.
    pub fn check_rows(&self) -> Result<()> {
        match self {
            Self::Rows(r) => Self::from_rows(r).map(|_| ()),
            _ => Ok(()),
        }
    }

    /// Whether all six rows are selected.
    pub(crate) fn is_all(&self) -> bool {
        self.rows().len() == 6
    }
}

impl std::str::FromStr for TaskAxes {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        Self::parse(s)
    }
}

impl std::fmt::Display for TaskAxes {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::All => f.write_str("all"),
            Self::Position => f.write_str("position"),
            Self::Orientation => f.write_str("orientation"),
            Self::Rows(r) => write!(f, "{r:?}"),
        }
    }
}
