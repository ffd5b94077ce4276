"""The planar elbow drive comparison: direct, remote and parallelogram drives of the same arm."""
import numpy as np

import denavit as dv

results = dv.compare_drives()
for r in results:
    print(f"{r['drive']:>14}: peak {np.round(r['peak'], 2)} N m, rms {np.round(r['rms'], 2)} N m, "
          f"interaction peak {np.round(r['interaction_peak'], 2)} N m")
try:
    from denavit import plot

    plot.plot_torques(results[0]["t"], {r["drive"]: r["tau"] for r in results}, names=["motor 1", "motor 2"],
                      title="planar elbow: torque of each drive arrangement", out="drives.png")
    print("wrote drives.png")
except ImportError:
    print("(pip install matplotlib for the pictures)")
