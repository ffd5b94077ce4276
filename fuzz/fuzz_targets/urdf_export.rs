//! Names and numbers from the fuzzer -> a built model -> `to_urdf` -> `urdf::from_str`: the
//! export either refuses clearly (Err) or writes text that loads back as the same robot (names,
//! joint types, limits, kinematics), whatever the names contain (`-->`, quotes, `&`, `<`,
//! newlines, unicode). Never a panic, never a file that reads back as another robot.
#![no_main]
use denavit::{FrameKind, JointType, ModelBuilder, SE3};
use libfuzzer_sys::fuzz_target;
use nalgebra::Vector3;

fuzz_target!(|data: &[u8]| {
    // the input: up to 4 names separated by 0xFF, then bytes that pick joint kinds and limits
    let mut parts = data.split(|&b| b == 0xFF);
    let names: Vec<String> = parts
        .by_ref()
        .take(4)
        .map(|p| String::from_utf8_lossy(p).into_owned())
        .collect();
    let knobs: Vec<u8> = parts.flatten().copied().collect();
    let Some(robot_name) = names.first() else {
        return;
    };
    let mut b = ModelBuilder::new(robot_name);
    let mut parent = None;
    for (i, name) in names.iter().enumerate().skip(1) {
        let k = knobs.get(i).copied().unwrap_or(0);
        let kind = if k & 1 == 0 { JointType::Revolute } else { JointType::Prismatic };
        let limits = match (k >> 1) & 3 {
            0 => None,
            1 => Some((-1.0, 1.0)),
            2 => Some((0.5, 0.5)),
            _ => Some((0.0, 0.0)),
        };
        let placement = SE3::from_rpy_xyz([0.1 * i as f64, 0.2, -0.3], [0.1, 0.0, 0.2]);
        let Ok(j) = b.add_joint(name, parent, placement, kind, Vector3::new(0.0, 0.3, 1.0), limits)
        else {
            return;
        };
        if b.add_frame(name, Some(j), SE3::identity(), FrameKind::Link).is_err() {
            return;
        }
        parent = Some(j);
    }
    let Ok(model) = b.build() else {
        return;
    };
    let Ok(xml) = model.to_urdf() else {
        return;
    };
    let back = denavit::model::urdf::from_str(&xml).expect("an exported URDF must load back");
    assert_eq!(back.name(), model.name(), "robot name");
    assert_eq!(back.joint_names(), model.joint_names(), "joint names");
    assert_eq!(back.joint_types(), model.joint_types(), "joint types");
    assert_eq!(back.lower_limits(), model.lower_limits(), "lower limits");
    assert_eq!(back.upper_limits(), model.upper_limits(), "upper limits");
    let q = vec![0.3; model.dof()];
    let (mut d0, mut d1) = (denavit::Data::new(&model), denavit::Data::new(&back));
    denavit::algorithm::forward_kinematics(&model, &mut d0, &q).expect("fk");
    denavit::algorithm::forward_kinematics(&back, &mut d1, &q).expect("fk");
    for (a, b) in d0.world_from_joint.iter().zip(&d1.world_from_joint) {
        assert!((a.trans - b.trans).amax() < 1e-9 && (a.rot - b.rot).amax() < 1e-9, "kinematics");
    }
});
