//! Helpers shared by the integration tests (`mod common;` in each test file that uses them):
//! seeded random vectors, unit vectors, rotations and inertias, and the random branching trees
//! the dynamics, derivatives and typed-joint tests run on. Each caller picks its tree's
//! distribution with a [`TreeShape`], so a seed gives the same tree it gave before the helpers
//! were shared.
//!
//! What does not live here: the models themselves (`denavit::models`), reference algorithms.

// Each test crate uses a different subset of these helpers.
#![allow(dead_code)]

use denavit::model::{FrameKind, JointType, ModelBuilder};
use denavit::{Inertia, Model, SE3};
use nalgebra::{Matrix3, Rotation3, Unit, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// `n` numbers uniform in `(-r, r)`.
pub fn rvec(rng: &mut ChaCha8Rng, n: usize, r: f64) -> Vec<f64> {
    (0..n).map(|_| rng.random_range(-r..r)).collect()
}

/// A random unit vector: a uniform point of the cube `[-1, 1]^3` whose norm lies in
/// `(min_norm, 1)` (rejection, so the direction is uniform), normalised.
pub fn rand_unit_min(rng: &mut ChaCha8Rng, min_norm: f64) -> Vector3<f64> {
    loop {
        let v = Vector3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        let n = v.norm();
        if n > min_norm && n < 1.0 {
            return v / n;
        }
    }
}

/// A random unit vector ([`rand_unit_min`] with norms above 0.2).
pub fn rand_unit(rng: &mut ChaCha8Rng) -> Vector3<f64> {
    rand_unit_min(rng, 0.2)
}

/// A random unit vector ([`rand_unit_min`] with norms above 0.1; the lane-kernel trees).
pub fn rand_unit_wide(rng: &mut ChaCha8Rng) -> Vector3<f64> {
    rand_unit_min(rng, 0.1)
}

/// An axis that is a signed coordinate axis two times in three, a general one
/// ([`rand_unit_wide`]) otherwise.
pub fn rand_axis_mixed(rng: &mut ChaCha8Rng) -> Vector3<f64> {
    let k = rng.random_range(0..9);
    if k < 6 {
        let mut a = Vector3::zeros();
        a[k % 3] = if k < 3 { 1.0 } else { -1.0 };
        a
    } else {
        rand_unit_wide(rng)
    }
}

/// A rotation by an angle in `(-3, 3)` about an axis drawn by `unit` (drawn first).
pub fn rand_rotation_with(
    rng: &mut ChaCha8Rng,
    unit: fn(&mut ChaCha8Rng) -> Vector3<f64>,
) -> Matrix3<f64> {
    let axis = Unit::new_normalize(unit(rng));
    *Rotation3::from_axis_angle(&axis, rng.random_range(-3.0..3.0)).matrix()
}

/// A random rotation ([`rand_rotation_with`] on [`rand_unit`] axes).
pub fn rand_rotation(rng: &mut ChaCha8Rng) -> Matrix3<f64> {
    rand_rotation_with(rng, rand_unit)
}

/// A random physically consistent inertia: mass in [0.5, 2], principal moments in [0.05, 0.1]
/// (so the triangle inequality holds) in random axes, centre of mass within 0.3 m.
pub fn rand_inertia(rng: &mut ChaCha8Rng) -> Inertia {
    let r = rand_rotation(rng);
    let d = Matrix3::from_diagonal(&Vector3::new(
        rng.random_range(0.05..0.1),
        rng.random_range(0.05..0.1),
        rng.random_range(0.05..0.1),
    ));
    let com = Vector3::new(
        rng.random_range(-0.3..0.3),
        rng.random_range(-0.3..0.3),
        rng.random_range(-0.3..0.3),
    );
    Inertia::try_new(
        rng.random_range(0.5..2.0),
        com,
        r * d * r.transpose(),
        "random",
    )
    .unwrap()
}

/// The inertia of a uniform box with sides in [0.1, 1] m and mass in [0.5, 3] kg, turned by
/// 0.7 rad about a [`rand_unit_wide`] axis, centre of mass within 0.3 m.
pub fn rand_box_inertia(rng: &mut ChaCha8Rng) -> Inertia {
    let l = Vector3::new(
        rng.random_range(0.1..1.0),
        rng.random_range(0.1..1.0),
        rng.random_range(0.1..1.0),
    );
    let mass = rng.random_range(0.5..3.0);
    let ic = Matrix3::from_diagonal(&Vector3::new(
        mass * (l.y * l.y + l.z * l.z) / 12.0,
        mass * (l.x * l.x + l.z * l.z) / 12.0,
        mass * (l.x * l.x + l.y * l.y) / 12.0,
    ));
    let r = Rotation3::from_axis_angle(&Unit::new_normalize(rand_unit_wide(rng)), 0.7);
    let com = Vector3::new(
        rng.random_range(-0.3..0.3),
        rng.random_range(-0.3..0.3),
        rng.random_range(-0.3..0.3),
    );
    Inertia::new(mass, com, r * ic * r.transpose())
}

/// The distribution of a [`random_tree`]. The draws happen in a fixed order per joint (parent,
/// placement rotation and translation, type, axis, inertia), then the gravity direction.
#[derive(Clone, Copy)]
pub struct TreeShape {
    /// Probability that a joint after the first hangs from the world.
    pub root: f64,
    /// Probability that a joint not on the world continues the chain (its parent is the joint
    /// before it), drawn after `root`; `None` draws nothing and picks any earlier joint.
    pub chain: Option<f64>,
    /// Probability that a joint is prismatic.
    pub prismatic: f64,
    /// Unit vectors for the placement rotations' axes and the gravity direction.
    pub unit: fn(&mut ChaCha8Rng) -> Vector3<f64>,
    /// The joint axes.
    pub axis: fn(&mut ChaCha8Rng) -> Vector3<f64>,
    /// The link inertias.
    pub inertia: fn(&mut ChaCha8Rng) -> Inertia,
    /// Where each link frame `l{i}` sits on its joint (a translation).
    pub link_offset: [f64; 3],
}

impl TreeShape {
    /// General axes from [`rand_unit`], a quarter prismatic, a tenth on the world, inertias from
    /// [`rand_inertia`], link frames at the joints (the dynamics and derivatives tests).
    pub const GENERAL: TreeShape = TreeShape {
        root: 0.1,
        chain: None,
        prismatic: 0.25,
        unit: rand_unit,
        axis: rand_unit,
        inertia: rand_inertia,
        link_offset: [0.0; 3],
    };

    /// Mostly chains (15% of the joints after the first on the world, six in ten of the others
    /// continue the chain), 30% prismatic, [`rand_axis_mixed`] joint axes (coordinate axes two
    /// times in three), [`rand_unit_wide`] placements and gravity, [`rand_box_inertia`]
    /// inertias, link frames offset by (0.1, 0.2, -0.3) (the lane-kernel tests).
    pub const MIXED_AXES: TreeShape = TreeShape {
        root: 0.15,
        chain: Some(0.6),
        prismatic: 0.3,
        unit: rand_unit_wide,
        axis: rand_axis_mixed,
        inertia: rand_box_inertia,
        link_offset: [0.1, 0.2, -0.3],
    };
}

/// A random branching tree of `n` joints `j{i}` with link frames `l{i}`, random placements
/// (rotation about a `shape.unit` axis by up to 3 rad, translation within 0.5 m per
/// coordinate), joint types, axes, inertias and gravity direction (magnitude 9.81), drawn as
/// `shape` says from the seed.
pub fn random_tree(seed: u64, n: usize, shape: &TreeShape) -> Model {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut b = ModelBuilder::new("random_tree");
    for i in 0..n {
        let parent = if i == 0 || rng.random_range(0.0..1.0) < shape.root {
            None
        } else if shape.chain.is_some_and(|p| rng.random_range(0.0..1.0) < p) {
            Some(i - 1)
        } else {
            Some(rng.random_range(0..i))
        };
        let placement = SE3::new(
            rand_rotation_with(&mut rng, shape.unit),
            Vector3::new(
                rng.random_range(-0.5..0.5),
                rng.random_range(-0.5..0.5),
                rng.random_range(-0.5..0.5),
            ),
        );
        let jt = if rng.random_range(0.0..1.0) < shape.prismatic {
            JointType::Prismatic
        } else {
            JointType::Revolute
        };
        let j = b
            .add_joint(
                &format!("j{i}"),
                parent,
                placement,
                jt,
                (shape.axis)(&mut rng),
                None,
            )
            .unwrap();
        b.add_inertia(j, (shape.inertia)(&mut rng));
        let link = SE3::new(Matrix3::identity(), Vector3::from(shape.link_offset));
        b.add_frame(&format!("l{i}"), Some(j), link, FrameKind::Link)
            .unwrap();
    }
    let mut m = b.build().unwrap();
    m.set_gravity((shape.unit)(&mut rng) * 9.81).unwrap();
    m
}

/// example-robot-data's `robots` directory: `$DENAVIT_ROBOTS`, else the one inside `.venv` (or
/// the development venv) where `pip install example-robot-data` put it; `None` when absent.
pub fn robots_dir() -> Option<std::path::PathBuf> {
    if let Ok(d) = std::env::var("DENAVIT_ROBOTS") {
        return Some(std::path::PathBuf::from(d));
    }
    let root = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    for venv in [root.join(".venv"), std::path::PathBuf::from("/work/venv")] {
        let Ok(rd) = std::fs::read_dir(venv.join("lib")) else {
            continue;
        };
        for e in rd.flatten() {
            let p = e
                .path()
                .join("site-packages/cmeel.prefix/share/example-robot-data/robots");
            if p.is_dir() {
                return Some(p);
            }
        }
    }
    None
}

/// The branching URDF fixture (`tests/data/urdf/branching.urdf`: a tree with prismatic joints,
/// mimics and fixed links).
pub fn branching_urdf() -> Model {
    let path =
        std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/urdf/branching.urdf");
    denavit::model::urdf::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// The example-robot-data arms the kernel tests run on, as users load them: UR5, Panda (all 9
/// joints) and Talos (`talos_reduced.urdf`, a 32-joint tree). Each missing file, or the whole
/// package, is reported on stderr and skipped.
pub fn erd_robots() -> Vec<Model> {
    let Some(d) = robots_dir() else {
        eprintln!("example-robot-data not found: URDF robots skipped (set DENAVIT_ROBOTS)");
        return Vec::new();
    };
    let mut v = Vec::new();
    for rel in [
        "ur_description/urdf/ur5_robot.urdf",
        "panda_description/urdf/panda.urdf",
        "talos_data/robots/talos_reduced.urdf",
    ] {
        match std::fs::read_to_string(d.join(rel)) {
            Ok(xml) => v.push(denavit::model::urdf::from_str(&xml).unwrap()),
            Err(_) => eprintln!("{rel} not found under {}", d.display()),
        }
    }
    v
}
