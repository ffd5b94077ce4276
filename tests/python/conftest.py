"""Shared pytest fixtures and helpers.

``example-robot-data`` (PyPI, a test dependency) ships URDFs but no Python module in its 6.x
wheels: the files live under ``<site-packages>/cmeel.prefix/share/example-robot-data/robots``.
Use :func:`erd_urdf` (``from conftest import erd_urdf``) to get a path by a short name (or a path
relative to that folder).
"""

from __future__ import annotations

import os
import sysconfig

import pytest

def _find_erd_root() -> str:
    # A virtual environment made with --system-site-packages finds the wheel's files outside its
    # own purelib, so look in every site-packages directory.
    import site

    dirs = [sysconfig.get_paths()["purelib"], *site.getsitepackages()]
    candidates = [os.path.join(d, "cmeel.prefix", "share", "example-robot-data", "robots") for d in dirs]
    return next((c for c in candidates if os.path.isdir(c)), candidates[0])


_ERD_ROOT = _find_erd_root()

#: Short names for the URDFs the tests use.
ERD_ROBOTS = {
    "ur5": "ur_description/urdf/ur5_robot.urdf",
    "ur5_limited": "ur_description/urdf/ur5_joint_limited_robot.urdf",
    "ur10": "ur_description/urdf/ur10_robot.urdf",
    "panda": "panda_description/urdf/panda.urdf",
    "xarm7": "xarm_description/urdf/xarm7.urdf",
    "kinova": "kinova_description/robots/kinova.urdf",
    "z1": "z1_description/urdf/z1.urdf",
    "so100": "so_arm_description/urdf/so100.urdf",
    "double_pendulum": "double_pendulum_description/urdf/double_pendulum.urdf",
    "double_pendulum_continuous": "double_pendulum_description/urdf/double_pendulum_continuous.urdf",
    "talos": "talos_data/robots/talos_reduced.urdf",
    "talos_full": "talos_data/robots/talos_full_v2.urdf",
    "romeo": "romeo_description/urdf/romeo_small.urdf",
    "solo12": "solo_description/robots/solo12.urdf",
    "baxter": "baxter_description/urdf/baxter.urdf",
    "tiago": "tiago_description/robots/tiago_no_hand.urdf",
    "allegro": "allegro_hand_description/urdf/allegro_right_hand.urdf",
    "g1": "g1_description/urdf/g1_29dof_rev_1_0.urdf",
}


def erd_root() -> str:
    return _ERD_ROOT


def erd_urdf(name: str) -> str:
    """Path of an example-robot-data URDF by short name (see ``ERD_ROBOTS``) or relative path.
    Skips the calling test when example-robot-data is not installed."""
    rel = ERD_ROBOTS.get(name, name)
    path = os.path.join(_ERD_ROOT, rel)
    if not os.path.exists(path):
        pytest.skip(f"example-robot-data URDF not available: {path}")
    return path


def pin_q(model, joint_names, q):
    """Pinocchio's configuration vector for denavit's ``q``: joints matched by name, continuous
    joints written as (cos, sin) as Pinocchio stores them."""
    import numpy as np
    import pinocchio as pin

    qp = pin.neutral(model)
    for i, name in enumerate(joint_names):
        j = model.joints[model.getJointId(name)]
        if j.nq == 2:
            qp[j.idx_q : j.idx_q + 2] = [np.cos(q[i]), np.sin(q[i])]
        else:
            qp[j.idx_q] = q[i]
    return qp
