//! Shared by the benches: the named robots, reproducible configurations, and the plain-text
//! model dump that `benches/pinocchio_cpp` reads so that Pinocchio times exactly the same model.
#![allow(dead_code)]

use denavit::{JointType, Model};
use rand::{Rng, SeedableRng};
use std::fmt::Write as _;
use std::path::PathBuf;

/// The directory of example-robot-data's `robots/` tree: `$DENAVIT_ROBOTS`, else found next to
/// a Python environment that has the `example-robot-data` wheel (`.venv` of this repo first).
pub fn robots_dir() -> Option<PathBuf> {
    if let Ok(d) = std::env::var("DENAVIT_ROBOTS") {
        return Some(PathBuf::from(d));
    }
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let venv = root.join(".venv/lib");
    if let Ok(rd) = std::fs::read_dir(&venv) {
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

/// A robot for the benches: its short name and the model.
pub struct Bot {
    /// Short name used in tables (`ur5`, `panda7`, `panda9`, `talos`, `puma560`).
    pub name: &'static str,
    /// The model.
    pub model: Model,
}

/// The named robots. URDF robots come from example-robot-data (see [`robots_dir`]); those that
/// cannot be found are skipped with a note on stderr. `panda7` is `panda.urdf` with its two
/// finger joints turned fixed; `talos` is `talos_reduced.urdf` (fixed base, a 30+ joint tree).
pub fn robots(filter: &[String]) -> Vec<Bot> {
    let want = |n: &str| filter.is_empty() || filter.iter().any(|f| f == n);
    let mut out = Vec::new();
    let dir = robots_dir();
    let urdf = |rel: &str, edit: &dyn Fn(String) -> String| -> Option<Model> {
        let d = dir.as_ref()?;
        let xml = std::fs::read_to_string(d.join(rel)).ok()?;
        match denavit::model::urdf::from_str(&edit(xml)) {
            Ok(m) => Some(m),
            Err(e) => {
                eprintln!("skipping {rel}: {e}");
                None
            }
        }
    };
    let id = |s: String| s;
    let fixed_fingers = |s: String| {
        let mut t = s;
        for j in ["panda_finger_joint1", "panda_finger_joint2"] {
            t = t.replace(
                &format!("name=\"{j}\" type=\"prismatic\""),
                &format!("name=\"{j}\" type=\"fixed\""),
            );
        }
        t
    };
    let list: [(&'static str, Box<dyn Fn() -> Option<Model>>); 5] = [
        (
            "ur5",
            Box::new(|| urdf("ur_description/urdf/ur5_robot.urdf", &id)),
        ),
        (
            "panda7",
            Box::new(|| urdf("panda_description/urdf/panda.urdf", &fixed_fingers)),
        ),
        (
            "panda9",
            Box::new(|| urdf("panda_description/urdf/panda.urdf", &id)),
        ),
        (
            "talos",
            Box::new(|| urdf("talos_data/robots/talos_reduced.urdf", &id)),
        ),
        ("puma560", Box::new(|| denavit::models::puma560().ok())),
    ];
    for (name, load) in list.iter() {
        if !want(name) {
            continue;
        }
        match load() {
            Some(mut model) => {
                // the benchmarked end effector: the last frame on the last joint (a URDF's
                // default can be a world-fixed frame, as UR5's `base`)
                let last = model.dof() - 1;
                if let Some(k) = model.frames().iter().rposition(|f| f.parent == Some(last)) {
                    let name = model.frames()[k].name.clone();
                    model.set_end_effector(&name).expect("a frame of the model");
                }
                out.push(Bot { name, model })
            }
            None => eprintln!("robot {name} not available (set DENAVIT_ROBOTS to example-robot-data's robots/ dir)"),
        }
    }
    out
}

/// `k` reproducible configurations `(q, v, a)` for `model` (seeded; q inside finite limits).
pub fn configs(model: &Model, k: usize) -> Vec<(Vec<f64>, Vec<f64>, Vec<f64>)> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let n = model.dof();
    (0..k)
        .map(|_| {
            let q = (0..n)
                .map(|i| {
                    let (lo, hi) = (model.lower_limits()[i], model.upper_limits()[i]);
                    if lo.is_finite() && hi.is_finite() && hi > lo {
                        rng.random_range(lo..hi)
                    } else {
                        rng.random_range(-3.0..3.0)
                    }
                })
                .collect();
            let v = (0..n).map(|_| rng.random_range(-2.0..2.0)).collect();
            let a = (0..n).map(|_| rng.random_range(-2.0..2.0)).collect();
            (q, v, a)
        })
        .collect()
}

fn nums(s: &mut String, xs: impl IntoIterator<Item = f64>) {
    for x in xs {
        let _ = write!(s, " {x:e}");
    }
}

/// The model as plain text, one joint or frame per line (read by `benches/pinocchio_cpp`):
/// `joint NAME R|P PARENT ax ay az R00..R22 px py pz mass cx cy cz Ixx Ixy Ixz Iyy Iyz Izz`, then
/// `frame NAME PARENT R00..R22 px py pz` (`PARENT` -1 for the world), rotations row-major.
pub fn dump_model(m: &Model) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "name {}", m.name().replace(' ', "_"));
    let mut g = String::new();
    nums(&mut g, m.gravity().iter().copied());
    let _ = writeln!(s, "gravity{g}");
    let _ = writeln!(s, "njoints {}", m.dof());
    for i in 0..m.dof() {
        let t = match m.joint_types()[i] {
            JointType::Revolute => "R",
            JointType::Prismatic => "P",
        };
        let p = m.parents()[i].map_or(-1, |p| p as i64);
        let _ = write!(s, "joint {} {t} {p}", m.joint_names()[i].replace(' ', "_"));
        nums(&mut s, m.joint_axes()[i].iter().copied());
        let pl = &m.joint_placements()[i];
        nums(
            &mut s,
            (0..3).flat_map(|r| (0..3).map(move |c| pl.rot[(r, c)])),
        );
        nums(&mut s, pl.trans.iter().copied());
        let y = &m.inertias()[i];
        nums(&mut s, [y.mass]);
        nums(&mut s, y.com.iter().copied());
        let ic = &y.inertia_com;
        nums(
            &mut s,
            [
                ic[(0, 0)],
                ic[(0, 1)],
                ic[(0, 2)],
                ic[(1, 1)],
                ic[(1, 2)],
                ic[(2, 2)],
            ],
        );
        s.push('\n');
    }
    let _ = writeln!(s, "nframes {}", m.nframes());
    for f in m.frames() {
        let p = f.parent.map_or(-1, |p| p as i64);
        let _ = write!(s, "frame {} {p}", f.name.replace(' ', "_"));
        let pl = &f.placement;
        nums(
            &mut s,
            (0..3).flat_map(|r| (0..3).map(move |c| pl.rot[(r, c)])),
        );
        nums(&mut s, pl.trans.iter().copied());
        s.push('\n');
    }
    let _ = writeln!(s, "ee {}", m.end_effector());
    s
}

/// The configurations as text: a header `nconf K dof N`, then one line `q v a` per configuration.
pub fn dump_configs(cs: &[(Vec<f64>, Vec<f64>, Vec<f64>)]) -> String {
    let n = cs.first().map_or(0, |c| c.0.len());
    let mut s = format!("nconf {} dof {}\n", cs.len(), n);
    for (q, v, a) in cs {
        nums(&mut s, q.iter().chain(v).chain(a).copied());
        s.push('\n');
    }
    s
}
