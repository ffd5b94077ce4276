"""Jacobian and singularities: J(q), the singularity report, a search, a singularity map."""
import numpy as np

import denavit as dv

arm = dv.models.elbow_spherical_wrist()
q = np.radians([30, 45, -60, 20, 40, 10])
J = arm.jacobian(q)  # (6, 6), rows [vx vy vz wx wy wz] in world axes at the tool origin
print(np.round(J, 3))
print(arm.singularity(q))

# The wrist is singular when q5 = 0 (axes 4 and 6 line up).
q_wrist = q.copy()
q_wrist[4] = 0.0
print(arm.singularity(q_wrist))

# Planar 2R: manipulability l1 l2 |sin q2|, zero when stretched or folded.
two = dv.models.planar_2r(1.0, 1.0, 1.0, 1.0)
print("w(q2 = 0.5) =", two.manipulability([0.0, 0.5], axes="position"), "= sin(0.5) =", np.sin(0.5))
try:
    from denavit import plot

    plot.plot_singularity_map(two, (0, 1), n=61, out="singularity_map.png")
    plot.plot_manipulability(two, [0.3, 1.2], out="ellipse.png")
    print("wrote singularity_map.png, ellipse.png")
except ImportError:
    print("(pip install matplotlib for the pictures)")
