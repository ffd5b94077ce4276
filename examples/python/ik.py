"""Inverse kinematics: every closed-form solution, and the numeric solver (many targets at once)."""
import numpy as np

import denavit as dv

arm = dv.models.elbow_spherical_wrist()
q = np.radians([30, 45, -60, 20, 40, 10])
target = arm.fk(q)

sols = arm.ik_all(target)  # the spherical-wrist arm has up to 8 closed-form solutions
print(sols)

res = arm.ik(target, q0=np.zeros(6))  # Levenberg-Marquardt with limits and restarts
print(res)
assert np.abs(arm.fk(res.q) - target).max() < 1e-8

# Many targets in parallel (the GIL is released): (N, 4, 4) in, (N, dof) out.
rng = np.random.default_rng(0)
qs = rng.uniform(-1, 1, size=(200, 6))
many = arm.ik(arm.fk(qs), q0=qs + 0.05)
print("solved", np.count_nonzero(np.asarray(many.status) == "converged"), "of", len(qs))
