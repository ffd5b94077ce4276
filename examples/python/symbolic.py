"""Symbolic A_i, T_0^3 and J in the notes' shorthand (needs sympy)."""
import denavit as dv

sk = dv.models.elbow_spherical_wrist().symbolic()
print(sk.text(["A", "T3"]))
print(sk.latex("T3"))
print(sk.text("T"))  # every T_0^i; sk.text("J") derives the 6x6 Jacobian (some seconds)
