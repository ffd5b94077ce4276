"""Forward kinematics: a DH table, the notes' 6-DOF arm, every A_i and T_0^n, a URDF copy."""
import numpy as np

import denavit as dv

arm = dv.models.elbow_spherical_wrist(d1=0.4, a2=0.4, a3=0.35, d6=0.1)
print(arm)  # the DH table
q = np.radians([30, 45, -60, 20, 40, 10])
for i, a in enumerate(arm.dh_a_matrices(q), start=1):
    print(f"A_{i} =\n{np.round(a, 4)}")
print("T_0^6 (tool) =\n", np.round(arm.fk(q), 4))
frames = arm.fk_all(q)
print("wrist centre (link5 origin):", np.round(frames["link5"][:3, 3], 4))

# Your own table (angles in rad, lengths in m; q adds to theta for revolute joints).
mine = dv.Robot.from_dh([dv.DHLink(a=0.0, alpha=np.pi / 2, d=0.3), dv.DHLink(a=0.5), dv.DHLink(a=0.4)], name="rrr")
print(mine.fk([0.1, 0.2, 0.3])[:3, 3])

# The same robot through URDF: identical kinematics.
copy = dv.Robot.from_urdf_string(arm.to_urdf())
assert np.abs(copy.fk(q) - arm.fk(q)).max() < 1e-12
