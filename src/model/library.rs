//! Built-in robots, each with the source of its numbers. Also reachable as `denavit::models`.
//!
//! | function | what | joints |
//! |---|---|---|
//! | [`cartesian`] | the course notes' PPP arm (example 5) | 3 prismatic |
//! | [`elbow_spherical_wrist`] | the notes' 6-DOF elbow arm with spherical wrist (example 6) | 6 revolute |
//! | [`puma560`] | Unimation Puma 560, standard DH, Armstrong/Corke inertial parameters | 6 revolute |
//! | [`puma560_with_motors`] | the same with the Toolbox's motor inertias, gear ratios and friction | 6 revolute |
//! | [`stanford`] | the Stanford arm (Scheinman), standard DH | 5 revolute + 1 prismatic |
//! | [`ur5`] | Universal Robots UR5, UR's DH and masses | 6 revolute |
//! | [`planar_2r`] | a planar elbow arm with uniform rods, gravity along -y | 2 revolute |

use super::dh::{DhConvention, DhLink, DhTable};
use super::Model;
use crate::error::Result;
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::{FRAC_PI_2, PI};

const DEG: f64 = PI / 180.0;

fn diag(x: f64, y: f64, z: f64) -> Matrix3<f64> {
    Matrix3::from_diagonal(&Vector3::new(x, y, z))
}

/// Inertia about the centre of a uniform solid cylinder of mass `m`, radius `r`, length `l`,
/// with its axis along `axis` (0 = x, 1 = y, 2 = z).
fn cylinder(m: f64, r: f64, l: f64, axis: usize) -> Matrix3<f64> {
    let along = 0.5 * m * r * r;
    let across = m * (3.0 * r * r + l * l) / 12.0;
    let mut d = [across; 3];
    d[axis] = along;
    diag(d[0], d[1], d[2])
}

/// One built-in robot: its name, the other names it answers to, and how to build it with
/// default parameters.
#[derive(Debug, Clone, Copy)]
pub struct Builtin {
    /// The canonical name (in [`NAMES`]).
    pub name: &'static str,
    /// Other accepted spellings (after lower-casing and `-` to `_`).
    pub aliases: &'static [&'static str],
    /// The model with default parameters.
    pub build: fn() -> Result<Model>,
}

/// The built-in robots, listed once: [`NAMES`], [`by_name`], the Python `BUILTIN_NAMES`,
/// `Robot.builtin` and `denavit.models` all derive from this table.
pub const BUILTINS: [Builtin; 6] = [
    Builtin {
        name: "cartesian",
        aliases: &["ppp"],
        build: cartesian,
    },
    Builtin {
        name: "elbow_spherical_wrist",
        aliases: &["notes6"],
        build: || elbow_spherical_wrist(0.4, 0.4, 0.35, 0.1),
    },
    Builtin {
        name: "puma560",
        aliases: &["puma"],
        build: puma560,
    },
    Builtin {
        name: "stanford",
        aliases: &[],
        build: stanford,
    },
    Builtin {
        name: "ur5",
        aliases: &[],
        build: ur5,
    },
    Builtin {
        name: "planar_2r",
        aliases: &["planar2r", "2r"],
        build: || planar_2r(1.0, 1.0, 1.0, 1.0),
    },
];

/// The names accepted by [`by_name`] (and by the CLI), from [`BUILTINS`].
pub const NAMES: [&str; BUILTINS.len()] = {
    let mut out = [""; BUILTINS.len()];
    let mut i = 0;
    while i < BUILTINS.len() {
        out[i] = BUILTINS[i].name;
        i += 1;
    }
    out
};

/// A built-in robot by name or alias (case-insensitive, `-` as `_`), with default parameters.
///
/// # Errors
/// `Some(Err)` only as the named robot's constructor (never, for the default parameters); `None`
/// for an unknown name.
///
/// # Example
/// ```
/// let ur5 = denavit::models::by_name("UR5").unwrap().unwrap();
/// assert_eq!(ur5.dof(), 6);
/// assert!(denavit::models::by_name("r2d2").is_none());
/// ```
pub fn by_name(name: &str) -> Option<Result<Model>> {
    let key = name.to_ascii_lowercase().replace('-', "_");
    BUILTINS
        .iter()
        .find(|b| b.name == key || b.aliases.contains(&key.as_str()))
        .map(|b| (b.build)())
}

/// The course notes' Cartesian (PPP) arm, example 5: standard DH
///
/// | link | a | alpha | d | theta |
/// |---|---|---|---|---|
/// | 1 | 0 | -90 deg | d1* | 0 |
/// | 2 | 0 | -90 deg | d2* | -90 deg |
/// | 3 | 0 | 0 | d3* | 0 |
///
/// giving `T_0^3 = [[0,0,1,d3],[0,-1,0,d2],[1,0,0,d1]]`: x = d3, y = d2, z = d1.
/// Joint limits 0..1 m. Each carriage is given 1 kg at its frame origin with the inertia of a
/// 0.1 m cube (the notes give no masses; these make the dynamics non-trivial).
///
/// # Errors
/// None for these built-in parameters (checked by the tests); the `Result` is
/// [`crate::DhTable::to_model`]'s ([`crate::Error::DhTable`] or
/// [`crate::Error::InvalidParameter`]).
pub fn cartesian() -> Result<Model> {
    let cube = 1.0 * (0.1f64 * 0.1 + 0.1 * 0.1) / 12.0;
    let link = |alpha: f64, theta: f64| {
        DhLink::prismatic(0.0, alpha, 0.0, theta)
            .with_limits(0.0, 1.0)
            .with_inertia(1.0, [0.0; 3], diag(cube, cube, cube))
    };
    let table = DhTable::new(
        DhConvention::Standard,
        vec![
            link(-FRAC_PI_2, 0.0),
            link(-FRAC_PI_2, -FRAC_PI_2),
            link(0.0, 0.0),
        ],
    );
    table.to_model("cartesian")
}

/// The course notes' 6-DOF elbow arm with a spherical wrist, example 6: standard DH
///
/// | link | a | alpha | d | theta |
/// |---|---|---|---|---|
/// | 1 | 0 | +90 deg | d1 | q1 |
/// | 2 | a2 | 0 | 0 | q2 |
/// | 3 | a3 | 0 | 0 | q3 |
/// | 4 | 0 | -90 deg | 0 | q4 |
/// | 5 | 0 | +90 deg | 0 | q5 |
/// | 6 | 0 | 0 | d6 | q6 |
///
/// The notes call the link lengths d2, d3; they are the DH `a` entries. Their table gives
/// alpha_5 = -90 deg while their A_5 and T_3^6 use +90 deg; we take +90 deg (the usual spherical
/// wrist, and the notes' own matrices). Defaults used by [`by_name`]: d1 = 0.4, a2 = 0.4,
/// a3 = 0.35, d6 = 0.1 m. Masses (not in the notes): links 2 and 3 uniform aluminium-like rods of
/// 2 kg and 1.5 kg, the base column 3 kg, the wrist links 0.5, 0.5 and 0.2 kg; limits +-170 deg
/// (+-120 deg for joint 5).
///
/// # Errors
/// As [`crate::DhTable::to_model`]: [`crate::Error::DhTable`] for non-finite or huge lengths.
pub fn elbow_spherical_wrist(d1: f64, a2: f64, a3: f64, d6: f64) -> Result<Model> {
    let rod = |m: f64, l: f64| cylinder(m, 0.04, l, 0);
    let links = vec![
        DhLink::revolute(0.0, FRAC_PI_2, d1, 0.0).with_inertia(
            3.0,
            [0.0, -d1 / 2.0, 0.0],
            cylinder(3.0, 0.06, d1, 1),
        ),
        DhLink::revolute(a2, 0.0, 0.0, 0.0).with_inertia(2.0, [-a2 / 2.0, 0.0, 0.0], rod(2.0, a2)),
        DhLink::revolute(a3, 0.0, 0.0, 0.0).with_inertia(1.5, [-a3 / 2.0, 0.0, 0.0], rod(1.5, a3)),
        DhLink::revolute(0.0, -FRAC_PI_2, 0.0, 0.0).with_inertia(
            0.5,
            [0.0; 3],
            cylinder(0.5, 0.04, 0.08, 1),
        ),
        DhLink::revolute(0.0, FRAC_PI_2, 0.0, 0.0).with_inertia(
            0.5,
            [0.0; 3],
            cylinder(0.5, 0.04, 0.08, 1),
        ),
        DhLink::revolute(0.0, 0.0, d6, 0.0).with_inertia(
            0.2,
            [0.0, 0.0, -d6 / 2.0],
            cylinder(0.2, 0.03, d6, 2),
        ),
    ];
    let links = links
        .into_iter()
        .enumerate()
        .map(|(k, l)| {
            if k == 4 {
                l.with_limits(-120.0 * DEG, 120.0 * DEG)
            } else {
                l.with_limits(-170.0 * DEG, 170.0 * DEG)
            }
        })
        .collect();
    DhTable::new(DhConvention::Standard, links).to_model("elbow_spherical_wrist")
}

/// Unimation Puma 560, standard DH (Corke, "A robotics toolbox for MATLAB", 1996, `mdl_puma560`):
/// a = [0, 0.4318, 0.0203, 0, 0, 0] m, d = [0, 0, 0.15005, 0.4318, 0, 0] m,
/// alpha = [90, 0, -90, 90, -90, 0] deg. Inertial parameters from Armstrong, Khatib and Burdick,
/// "The explicit dynamic model and inertial parameters of the PUMA 560 arm" (1986), as
/// tabulated by Corke: masses [0, 17.4, 4.8, 0.82, 0.34, 0.09] kg, centres of mass in link frames,
/// diagonal inertias about the centre of mass; motor (rotor) inertia and friction are not included.
/// Link 1 has no mass but a rotational inertia of 0.35 kg m^2 about its y axis (= joint 1's axis),
/// as published. Limits (deg): [-160 160; -45 225; -225 45; -110 170; -100 100; -266 266].
///
/// # Errors
/// None for these built-in parameters (checked by the tests); the `Result` is
/// [`crate::DhTable::to_model`]'s ([`crate::Error::DhTable`] or
/// [`crate::Error::InvalidParameter`]).
///
/// # Example
/// ```
/// let puma = denavit::models::puma560().unwrap();
/// assert_eq!(puma.dof(), 6);
/// ```
pub fn puma560() -> Result<Model> {
    let lim = [
        (-160.0, 160.0),
        (-45.0, 225.0),
        (-225.0, 45.0),
        (-110.0, 170.0),
        (-100.0, 100.0),
        (-266.0, 266.0),
    ];
    let links = vec![
        DhLink::revolute(0.0, FRAC_PI_2, 0.0, 0.0).with_inertia(
            0.0,
            [0.0; 3],
            diag(0.0, 0.35, 0.0),
        ),
        DhLink::revolute(0.4318, 0.0, 0.0, 0.0).with_inertia(
            17.4,
            [-0.3638, 0.006, 0.2275],
            diag(0.13, 0.524, 0.539),
        ),
        DhLink::revolute(0.0203, -FRAC_PI_2, 0.15005, 0.0).with_inertia(
            4.8,
            [-0.0203, -0.0141, 0.070],
            diag(0.066, 0.086, 0.0125),
        ),
        DhLink::revolute(0.0, FRAC_PI_2, 0.4318, 0.0).with_inertia(
            0.82,
            [0.0, 0.019, 0.0],
            diag(1.8e-3, 1.3e-3, 1.8e-3),
        ),
        DhLink::revolute(0.0, -FRAC_PI_2, 0.0, 0.0).with_inertia(
            0.34,
            [0.0; 3],
            diag(0.3e-3, 0.4e-3, 0.3e-3),
        ),
        DhLink::revolute(0.0, 0.0, 0.0, 0.0).with_inertia(
            0.09,
            [0.0, 0.0, 0.032],
            diag(0.15e-3, 0.15e-3, 0.04e-3),
        ),
    ];
    let links = links
        .into_iter()
        .zip(lim)
        .map(|(l, (lo, hi))| l.with_limits(lo * DEG, hi * DEG))
        .collect();
    DhTable::new(DhConvention::Standard, links).to_model("puma560")
}

/// The [`puma560`] with its motors, as in the Robotics Toolbox's `mdl_puma560` (MATLAB) and
/// `models.DH.Puma560` (Python), from Corke and Armstrong-Helouvry, "A search for consensus among
/// model parameters reported for the PUMA 560 robot" (ICRA 1994), motor side:
/// rotor inertia `Jm = [200, 200, 200, 33, 33, 33] 1e-6` kg m^2, gear ratio
/// `G = [-62.6111, 107.815, -53.7063, 76.0364, 71.923, 76.686]`, viscous friction
/// `B = [1.48e-3, 0.817e-3, 1.38e-3, 71.2e-6, 82.6e-6, 36.7e-6]` N m s/rad and Coulomb friction
/// `Tc = [Tc+, Tc-]` = `[0.395, -0.435]`, `[0.126, -0.071]`, `[0.132, -0.105]`,
/// `[11.2e-3, -16.9e-3]`, `[9.26e-3, -14.5e-3]`, `[3.96e-3, -10.5e-3]` N m. The joints get
/// armature `Jm G^2`, viscous friction `B G^2` and Coulomb friction `|G| Tc`
/// ([`crate::algorithm::actuator`]).
///
/// # Errors
/// None for these built-in parameters (checked by the tests); the `Result` is
/// [`crate::DhTable::to_model`]'s ([`crate::Error::DhTable`] or
/// [`crate::Error::InvalidParameter`]).
pub fn puma560_with_motors() -> Result<Model> {
    const JM: [f64; 6] = [200e-6, 200e-6, 200e-6, 33e-6, 33e-6, 33e-6];
    const G: [f64; 6] = [-62.6111, 107.815, -53.7063, 76.0364, 71.923, 76.686];
    const B: [f64; 6] = [1.48e-3, 0.817e-3, 1.38e-3, 71.2e-6, 82.6e-6, 36.7e-6];
    const TC: [[f64; 2]; 6] = [
        [0.395, -0.435],
        [0.126, -0.071],
        [0.132, -0.105],
        [11.2e-3, -16.9e-3],
        [9.26e-3, -14.5e-3],
        [3.96e-3, -10.5e-3],
    ];
    let rigid = puma560()?;
    let Some(mut table) = rigid.dh else {
        return Err(crate::Error::DhTable {
            message: "puma560 lost its DH table".into(),
        });
    };
    for (k, l) in table.links.iter_mut().enumerate() {
        *l = l.clone().with_motor(JM[k], G[k], B[k], TC[k]);
    }
    table.to_model("puma560")
}

/// The Stanford arm (Scheinman 1969), standard DH as in Corke's `mdl_stanford` (Robotics
/// Toolbox for MATLAB; kinematics from Stanford AIM-177, figure 2.3): d1 = 0.412, d2 = 0.154,
/// joint 3 prismatic (theta = -90 deg, d in [0.3048, 1.27] m, 12 to 50 inches), d6 = 0.263 m;
/// alpha = [-90, 90, 0, -90, 90, 0] deg. Its wrist axes intersect.
/// Dynamics verbatim from the same file (Paul, "Robot Manipulators", 1981, tables 6.4 and 6.6):
/// masses [9.29, 5.01, 4.25, 1.08, 0.63, 0.51] kg, centres of mass and diagonal inertias about
/// them in link frames; armature inertias are not included. Note that the published centres of
/// mass of links 2, 3, 5 and 6 (1.054, 6.447, 0.566, 1.554) look like centimetres rather than
/// metres; they are kept as published so that results compare with the Toolbox.
///
/// # Errors
/// None for these built-in parameters (checked by the tests); the `Result` is
/// [`crate::DhTable::to_model`]'s ([`crate::Error::DhTable`] or
/// [`crate::Error::InvalidParameter`]).
pub fn stanford() -> Result<Model> {
    let r = 170.0 * DEG;
    let links = vec![
        DhLink::revolute(0.0, -FRAC_PI_2, 0.412, 0.0)
            .with_limits(-r, r)
            .with_inertia(9.29, [0.0, 0.0175, -0.1105], diag(0.276, 0.255, 0.071)),
        DhLink::revolute(0.0, FRAC_PI_2, 0.154, 0.0)
            .with_limits(-r, r)
            .with_inertia(5.01, [0.0, -1.054, 0.0], diag(0.108, 0.018, 0.100)),
        DhLink::prismatic(0.0, 0.0, 0.0, -FRAC_PI_2)
            .with_limits(0.3048, 1.27)
            .with_inertia(4.25, [0.0, 0.0, -6.447], diag(2.51, 2.51, 0.006)),
        DhLink::revolute(0.0, -FRAC_PI_2, 0.0, 0.0)
            .with_limits(-r, r)
            .with_inertia(1.08, [0.0, 0.092, -0.054], diag(0.002, 0.001, 0.001)),
        DhLink::revolute(0.0, FRAC_PI_2, 0.0, 0.0)
            .with_limits(-90.0 * DEG, 90.0 * DEG)
            .with_inertia(0.63, [0.0, 0.0, 0.566], diag(0.003, 0.003, 0.0004)),
        DhLink::revolute(0.0, 0.0, 0.263, 0.0)
            .with_limits(-r, r)
            .with_inertia(0.51, [0.0, 0.0, 1.554], diag(0.013, 0.013, 0.0003)),
    ];
    DhTable::new(DhConvention::Standard, links).to_model("stanford")
}

/// Universal Robots UR5 (CB3 / e-Series kinematics as published by Universal Robots, "DH
/// parameters for calculations of kinematics and dynamics"): d1 = 0.089159, a2 = -0.425,
/// a3 = -0.39225, d4 = 0.10915, d5 = 0.09465, d6 = 0.0823 m, alpha = [90, 0, 0, 90, -90, 0] deg.
/// Masses [3.7, 8.393, 2.275, 1.219, 1.219, 0.1879] kg and centres of mass (link frames) from
/// the same page. UR does not publish rotational inertias; we use uniform solid cylinders
/// (radius 0.06 m for the shoulder and arm links, 0.045 m for the wrists) about each centre of
/// mass, as ur_description does. Limits +-360 deg on every joint.
///
/// # Errors
/// None for these built-in parameters (checked by the tests); the `Result` is
/// [`crate::DhTable::to_model`]'s ([`crate::Error::DhTable`] or
/// [`crate::Error::InvalidParameter`]).
///
/// # Example
/// ```
/// let ur5 = denavit::models::ur5().unwrap();
/// let mut data = denavit::Data::new(&ur5);
/// denavit::algorithm::forward_kinematics(&ur5, &mut data, &[0.0; 6]).unwrap();
/// // the wrist is about 0.8 m from the base at the zero configuration
/// assert!(data.world_from_joint[5].trans.norm() > 0.5);
/// ```
pub fn ur5() -> Result<Model> {
    let d = [0.089159, 0.0, 0.0, 0.10915, 0.09465, 0.0823];
    let a = [0.0, -0.425, -0.39225, 0.0, 0.0, 0.0];
    let alpha = [FRAC_PI_2, 0.0, 0.0, FRAC_PI_2, -FRAC_PI_2, 0.0];
    let m = [3.7, 8.393, 2.275, 1.219, 1.219, 0.1879];
    let com = [
        [0.0, -0.02561, 0.00193],
        [0.2125, 0.0, 0.11336],
        [0.15, 0.0, 0.0265],
        [0.0, -0.0018, 0.01634],
        [0.0, 0.0018, 0.01634],
        [0.0, 0.0, -0.001159],
    ];
    let inertia = [
        cylinder(m[0], 0.06, 0.15, 1),
        cylinder(m[1], 0.06, 0.425, 0),
        cylinder(m[2], 0.06, 0.39225, 0),
        cylinder(m[3], 0.045, 0.12, 1),
        cylinder(m[4], 0.045, 0.12, 1),
        cylinder(m[5], 0.0375, 0.0345, 2),
    ];
    let links = (0..6)
        .map(|i| {
            DhLink::revolute(a[i], alpha[i], d[i], 0.0)
                .with_limits(-2.0 * PI, 2.0 * PI)
                .with_inertia(m[i], com[i], inertia[i])
                .with_name(
                    [
                        "shoulder_pan",
                        "shoulder_lift",
                        "elbow",
                        "wrist_1",
                        "wrist_2",
                        "wrist_3",
                    ][i],
                )
        })
        .collect();
    DhTable::new(DhConvention::Standard, links).to_model("ur5")
}

/// A planar elbow (2R) arm in the x-y plane: standard DH rows `(a = l1, alpha = 0)`,
/// `(a = l2, alpha = 0)`. Each link is a uniform thin rod (mass `m_i`, centre of mass at its
/// middle, inertia `m_i l_i^2 / 12` about the axes across the rod). The arm moves in a vertical
/// plane: this model's gravity is `[0, -9.81, 0]` (along -y), unlike the crate's default.
/// Unlimited joints.
///
/// # Errors
/// As [`crate::DhTable::to_model`]: [`crate::Error::DhTable`] for non-finite or huge lengths,
/// [`crate::Error::InvalidParameter`] for a negative mass.
///
/// # Example
/// ```
/// let arm = denavit::models::planar_2r(1.0, 0.5, 2.0, 1.0).unwrap();
/// assert_eq!(arm.gravity(), nalgebra::Vector3::new(0.0, -9.81, 0.0));
/// assert!(denavit::models::planar_2r(1.0, 1.0, -1.0, 1.0).is_err());
/// ```
pub fn planar_2r(l1: f64, l2: f64, m1: f64, m2: f64) -> Result<Model> {
    let rod = |m: f64, l: f64| diag(0.0, m * l * l / 12.0, m * l * l / 12.0);
    let links = vec![
        DhLink::revolute(l1, 0.0, 0.0, 0.0).with_inertia(m1, [-l1 / 2.0, 0.0, 0.0], rod(m1, l1)),
        DhLink::revolute(l2, 0.0, 0.0, 0.0).with_inertia(m2, [-l2 / 2.0, 0.0, 0.0], rod(m2, l2)),
    ];
    let mut model = DhTable::new(DhConvention::Standard, links).to_model("planar_2r")?;
    model.gravity = Vector3::new(0.0, -9.81, 0.0);
    Ok(model)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_builtin_builds_and_answers_to_its_names() {
        for b in &BUILTINS {
            let m = (b.build)().expect(b.name);
            assert!(m.dof() > 0, "{}", b.name);
            for alias in std::iter::once(&b.name).chain(b.aliases) {
                let by = by_name(alias).expect(alias).expect(alias);
                assert_eq!(by.dof(), m.dof(), "{alias}");
                assert_eq!(by.name, m.name, "{alias}");
            }
            assert!(by_name(&b.name.to_ascii_uppercase().replace('_', "-")).is_some());
        }
        assert!(by_name("nonesuch").is_none());
        assert_eq!(NAMES.len(), BUILTINS.len());
    }
}
