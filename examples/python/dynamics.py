"""Dynamics: D(q), C(q, qdot), g(q), inverse and forward dynamics, and a torque profile."""
import numpy as np

import denavit as dv

puma = dv.models.puma560()
q = np.array([0.0, 0.5, -0.8, 0.1, 0.4, 0.0])
v = np.full(6, 0.2)
a = np.full(6, 0.5)
D = puma.mass_matrix(q)
C = puma.coriolis_matrix(q, v)
g = puma.gravity_torques(q)
tau = puma.inverse_dynamics(q, v, a)
assert np.allclose(tau, D @ a + C @ v + g)
assert np.allclose(puma.forward_dynamics(q, v, tau), a)
print("D(q) =\n", np.round(D, 3))
print("g(q) =", np.round(g, 3))

# Torques along a quintic move, drawn per joint.
t = np.linspace(0.0, 2.0, 201)
s = 10 * (t / 2) ** 3 - 15 * (t / 2) ** 4 + 6 * (t / 2) ** 5
qs = np.outer(s, [1.0, 0.5, -1.0, 0.5, 0.8, 1.0])
try:
    from denavit import plot

    tau_t = plot.torque_profile(puma, t, qs)
    plot.plot_torques(t, tau_t, names=puma.joint_names, out="puma_torques.png")
    print("peak torques:", np.round(np.abs(tau_t).max(axis=0), 2), "N m; wrote puma_torques.png")
except ImportError:
    print("(pip install matplotlib for the pictures)")
