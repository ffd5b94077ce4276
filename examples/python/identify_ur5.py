"""Identify a UR5's inertial parameters from noisy joint torques.

The robot follows an exciting trajectory (a finite Fourier series per joint, the usual choice
in identification); its "measured" torques are the inverse dynamics plus Gaussian noise. The
torques are linear in the 60 inertial parameters, tau = Y(q, v, a) pi, but only the base
parameters (independent combinations of them) show in the torques: ``Robot.identify`` finds
them by QR with column pivoting and estimates them by least squares. The identified model then
predicts the torques of a fresh trajectory to about the noise level.
"""

import os

import numpy as np

import denavit as dv

robot = dv.Robot.builtin("ur5")
n = robot.dof
rng = np.random.default_rng(0)
N = int(os.environ.get("DENAVIT_EXAMPLE_N", "4000"))  # samples along the trajectory
noise = 0.5  # N m, standard deviation of the torque noise


def fourier_trajectory(rng, t, harmonics=4, w=2 * np.pi * 0.1):
    """q, v, a of q_j(t) = q0_j + sum_k a_jk sin(k w t) + b_jk cos(k w t), analytic derivatives."""
    a = rng.uniform(-0.5, 0.5, (n, harmonics)) / np.arange(1, harmonics + 1)
    b = rng.uniform(-0.5, 0.5, (n, harmonics)) / np.arange(1, harmonics + 1)
    q0 = rng.uniform(-1, 1, n)
    k = np.arange(1, harmonics + 1) * w
    s, c = np.sin(np.outer(t, k)), np.cos(np.outer(t, k))  # (N, harmonics)
    q = q0 + s @ a.T + c @ b.T
    v = (c * k) @ a.T - (s * k) @ b.T
    acc = -(s * k**2) @ a.T - (c * k**2) @ b.T
    return q, v, acc


t = np.linspace(0.0, 10.0, N)
q, v, a = fourier_trajectory(rng, t)
tau = robot.inverse_dynamics(q, v, a) + rng.normal(0.0, noise, (N, n))

ident = robot.identify(q, v, a, tau)
beta_true = ident.base_map @ robot.inertial_parameters()
print(f"{len(robot.inertial_parameters())} inertial parameters, {len(ident.base_parameters)} base parameters")
print(f"fit residual (RMS) {ident.residual:.3f} N m (noise {noise} N m), condition number {ident.condition_number:.3g}")
err = np.abs(ident.base_parameters - beta_true)
print(f"base parameters: median error {np.median(err):.3g}, largest {err.max():.3g} (largest |beta| {np.abs(beta_true).max():.3g})")

# validation on a fresh trajectory (no noise in the reference)
qf, vf, af = fourier_trajectory(np.random.default_rng(1), t[: max(N // 4, 10)])
truth = robot.inverse_dynamics(qf, vf, af)
pred = ident.predict(qf, vf, af)
rms = np.sqrt(np.mean((pred - truth) ** 2, axis=0))
print("prediction RMS error per joint on a fresh trajectory (N m):", np.array2string(rms, precision=3))
print(f"largest torque on it: {np.abs(truth).max():.1f} N m")
assert ident.residual < 2 * noise, "the fit should explain the torques up to the noise"
assert rms.max() < 2 * noise, "the identified model should predict fresh torques to the noise level"
