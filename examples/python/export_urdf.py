"""Write a DH robot as URDF (for RViz, Pinocchio, MuJoCo) and check the copy."""
import numpy as np

import denavit as dv

puma = dv.models.puma560()
xml = puma.to_urdf("puma560.urdf")
print(xml[:400], "...")
back = dv.Robot.from_urdf("puma560.urdf")
q = np.array([0.1, -0.4, 0.9, 0.2, 0.3, -0.5])
assert np.abs(back.fk(q) - puma.fk(q)).max() < 1e-12
assert np.abs(back.mass_matrix(q) - puma.mass_matrix(q)).max() < 1e-12
print("round trip: same FK and D(q); warnings:", back.warnings)
