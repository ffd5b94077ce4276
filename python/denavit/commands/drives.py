"""``denavit drives``: the torques three drive arrangements of the planar elbow arm need for the
same motion of its two links (the notes, sections 7 and 8).

Default parameters (SI; all links uniform rods unless said; vertical plane, g = 9.81 m/s^2):

* direct and remote: upper arm 2 kg, 1 m; forearm 1 kg, 1 m (lc = l/2, I = m l^2/12).
* parallelogram: the same upper arm (link 1); crank (link 2) 0.5 kg, 0.5 m; coupler (link 3)
  1 kg, 1 m; forearm (link 4) 1 kg, a 1.5 m rod from the coupler joint through the elbow to the
  tool (1 m reach, lc4 = 0.25 m from the elbow, I4 = 0.1875 kg m^2). These satisfy
  m3 l2 lc3 = m4 l1 lc4 = 0.25, so the parallelogram is decoupled.

Motion: a rest-to-rest quintic over 1 s (``--duration``) of the absolute link angles, upper arm
-45 -> +90 deg, forearm -90 -> 0 deg. Direct drive: q = (theta1, theta2 - theta1); remote:
q = theta; parallelogram: q = (theta1, theta2 - 180 deg). Per motor: the peak |tau|, the RMS
torque sqrt(1/T int tau^2 dt), and the peak interaction torque (the part of tau_k caused by the
other joint: tau_k - d_kk qdd_k - c_kkk qd_k^2 - phi_k).
"""

from __future__ import annotations

import argparse
import math
import sys

import numpy as np

from .. import JointTrajectory, PlanarElbow, compare_drives
from .common import dump_json, positive_int

DRIVES = ("direct", "remote", "parallelogram")


def register(sub) -> None:
    p = sub.add_parser(
        "drives",
        help="compare direct, remote and parallelogram drives of the planar elbow arm",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--plot", metavar="PNG", help="write a plot of the motor torques to PNG (needs matplotlib)")
    p.add_argument("--json", action="store_true", help="print JSON for scripts instead of a table")
    p.add_argument("--duration", type=float, default=1.0, help="duration of the motion in s (default 1.0)")
    p.add_argument("--samples", type=positive_int, default=501, help="time samples (default 501)")
    p.set_defaults(func=run)


def motion(duration: float = 1.0) -> JointTrajectory:
    """The documented default motion (absolute link angles) over ``duration`` s."""
    return JointTrajectory.quintic([-math.pi / 4, -math.pi / 2], [math.pi / 2, 0.0], 0.0, duration)


def comparison(duration: float = 1.0, samples: int = 501) -> dict:
    """The comparison as plain data: per drive the torques, peak, RMS, interaction and coupling."""
    arms = [PlanarElbow(d) for d in DRIVES]
    results = compare_drives(arms, motion(duration), samples)
    out = {"duration": duration, "samples": samples, "drives": []}
    for arm, r in zip(arms, results):
        c = arm.coupling()
        out["drives"].append(
            {
                "drive": r["drive"],
                "params": {"m": arm.m, "l": arm.l, "lc": arm.lc, "I": arm.I, "g": arm.g},
                "peak": r["peak"],
                "rms": r["rms"],
                "interaction_peak": r["interaction_peak"],
                "coupling": c.to_dict(),
                "t": r["t"],
                "q": r["q"],
                "tau": r["tau"],
            }
        )
    out["robot_check"] = robot_check(out["drives"][0], duration)
    return out


def robot_check(direct: dict, duration: float):
    """Max |tau| difference between the direct drive and a Robot of the same two rods
    (``models.planar_2r``), when Robot dynamics are available; else None."""
    from .. import models

    robot = models.planar_2r(1.0, 1.0, 2.0, 1.0)
    if not hasattr(robot, "inverse_dynamics"):
        return None
    theta, theta_d, theta_dd = motion(duration).evaluate(np.asarray(direct["t"]))
    q = np.c_[theta[:, 0], theta[:, 1] - theta[:, 0]]
    qd = np.c_[theta_d[:, 0], theta_d[:, 1] - theta_d[:, 0]]
    qdd = np.c_[theta_dd[:, 0], theta_dd[:, 1] - theta_dd[:, 0]]
    tau = robot.inverse_dynamics(q, qd, qdd)
    return float(np.abs(tau - np.asarray(direct["tau"])).max())


def table(data: dict) -> str:
    lines = [
        f"planar elbow: torques for the same {data['duration']:g} s link motion ({data['samples']} samples)",
        "",
        f"{'drive':<14} {'motor':>5} {'peak N m':>10} {'RMS N m':>10} {'interaction':>12}   terms",
    ]
    for d in data["drives"]:
        c = d["coupling"]
        terms = []
        terms.append("Coriolis" if c["has_coriolis"] else "no Coriolis")
        terms.append("centrifugal" if c["has_centrifugal"] else "no centrifugal")
        if c["decoupled"]:
            terms.append("decoupled")
        for k in range(2):
            lines.append(
                f"{d['drive'] if k == 0 else '':<14} {k + 1:>5} {d['peak'][k]:>10.3f} {d['rms'][k]:>10.3f} {d['interaction_peak'][k]:>12.3f}"
                + (f"   {', '.join(terms)}" if k == 0 else "")
            )
        if c.get("decoupling_condition") is not None:
            lines.append(f"{'':<14} m3 l2 lc3 - m4 l1 lc4 = {c['decoupling_condition']:.3g} kg m^2")
    if data.get("robot_check") is not None:
        lines.append("")
        lines.append(f"check: direct drive vs Robot planar_2r(1, 1, 2, 1): max |tau difference| = {data['robot_check']:.2e} N m")
    return "\n".join(lines)


def plot(data: dict, path: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(3, 1, figsize=(8, 9), sharex=True)
    t = np.asarray(data["drives"][0]["t"])
    theta, _, _ = motion(data["duration"]).evaluate(t)
    axes[0].plot(t, np.degrees(theta[:, 0]), label="upper arm theta1")
    axes[0].plot(t, np.degrees(theta[:, 1]), label="forearm theta2")
    axes[0].set_ylabel("link angle (deg)")
    axes[0].set_title("planar elbow: the same link motion, three drives")
    axes[0].legend(loc="best")
    styles = {"direct": "-", "remote": "--", "parallelogram": ":"}
    for k in range(2):
        ax = axes[k + 1]
        for d in data["drives"]:
            tau = np.asarray(d["tau"])
            ax.plot(t, tau[:, k], styles[d["drive"]], lw=2, label=f"{d['drive']} (peak {d['peak'][k]:.1f}, RMS {d['rms'][k]:.1f})")
        ax.set_ylabel(f"motor {k + 1} torque (N m)")
        ax.grid(alpha=0.3)
        ax.legend(loc="best", fontsize=8)
    axes[-1].set_xlabel("t (s)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def run(args) -> int:
    if not (args.duration > 0 and math.isfinite(args.duration)):
        raise ValueError("--duration must be a positive number of seconds")
    data = comparison(args.duration, args.samples)
    if args.plot:
        plot(data, args.plot)
    if args.json:
        slim = {k: v for k, v in data.items() if k != "drives"}
        slim["drives"] = [{k: v for k, v in d.items() if k not in ("t", "q", "tau")} for d in data["drives"]]
        print(dump_json(slim))
    else:
        print(table(data))
        if args.plot:
            print(f"\nwrote {args.plot}", file=sys.stderr)
    return 0
