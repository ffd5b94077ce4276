"""Systems given by their inertia matrix D(q) and potential energy V(q), in pure Python.

The equations of motion (the notes, section 10)::

    sum_j d_kj(q) qdd_j + sum_ij c_ijk(q) qd_i qd_j + phi_k(q) = tau_k
    c_ijk = 1/2 (d d_kj/d q_i + d d_ki/d q_j - d d_ij/d q_k),   phi_k = d V/d q_k
    D(q) qdd + C(q, qd) qd + g(q) = tau,   C_kj = sum_i c_ijk qd_i

Two ways to make a :class:`LagrangianSystem`:

* ``LagrangianSystem(mass_matrix=D, potential=V, dof=n)`` with Python callables ``D(q) -> (n, n)``
  and ``V(q) -> float``. Derivatives are taken numerically by **sixth-order central differences**
  with step ``h_i = step * max(1, |q_i|)``, ``step = 5e-3`` by default (about ``eps**(1/7)``, which
  balances the ``O(h^6)`` truncation error against the ``O(eps / h)`` round-off). For D and V
  whose derivatives are of the size of the functions themselves (trigonometric in revolute
  angles) the first derivatives (``c_ijk``, ``phi_k``) are accurate to about ``1e-13`` relative
  to ``max |D|`` / ``max |V|``, and the second derivatives of V (used only by ``coupling()`` to
  find gravity coupling) to about ``1e-10``. Complex-step differentiation would be exact but
  needs D and V to accept complex input, which arbitrary callables (``abs``, ``numpy.real``,
  branches) do not.
* ``LagrangianSystem.from_sympy(D, V, q)`` with sympy expressions: ``c_ijk`` and ``phi_k`` are
  differentiated symbolically (exact), compiled with ``sympy.lambdify``, and
  :meth:`LagrangianSystem.equations` prints the equations of motion in the notes' form, as text
  or LaTeX.

The method names are those of :class:`denavit.Robot` and :class:`denavit.PlanarElbow`:
``mass_matrix``, ``christoffel`` (``c[i, j, k] = c_ijk``, 0-based), ``coriolis_matrix``,
``gravity_torques``, ``inverse_dynamics``, ``forward_dynamics``, ``kinetic_energy``,
``potential_energy``, and ``coupling()``. Each accepts one configuration ``(n,)`` or a batch
``(N, n)``.

Also here: :class:`ComputedTorque` (a torque callable for :func:`denavit.simulate`).
"""

from __future__ import annotations

import math
from typing import Callable, Sequence

import numpy as np

from . import _core
from ._core import (
    DimensionError,
    InvalidParameterError,
    NonFiniteError,
    NotPositiveDefiniteError,
    NumericalError,
)

# Sixth-order central difference of a first derivative: offsets and weights (/ 60 h).
_D1_OFFSETS = (-3, -2, -1, 1, 2, 3)
_D1_WEIGHTS = (-1.0, 9.0, -45.0, 45.0, -9.0, 1.0)

DEFAULT_STEP = 5e-3


def _as_rows(x, n: int, what: str) -> tuple[np.ndarray, bool]:
    """(rows (N, n) float64, batched) from an array-like (n,) or (N, n); finite."""
    try:
        a = np.asarray(x, dtype=float)
    except (TypeError, ValueError) as e:
        raise _core.DTypeError(f"{what}: cannot be read as an array of numbers ({e})") from None
    if a.ndim == 1 and a.shape[0] == n:
        rows, batched = a[None, :], False
    elif a.ndim == 2 and a.shape[1] == n:
        rows, batched = a, True
    else:
        raise DimensionError(f"{what}: expected shape ({n},) or (N, {n}), got {a.shape}")
    if not np.all(np.isfinite(rows)):
        bad = np.argwhere(~np.isfinite(rows))[0]
        raise NonFiniteError(f"{what}{list(bad) if batched else [int(bad[1])]} is not finite")
    return rows, batched


class LagrangianSystem:
    """A mechanical system given by D(q) and V(q) (see the module docs for the two routes).

    Parameters
    ----------
    mass_matrix:
        ``D(q) -> (n, n)`` array-like, symmetric positive definite (kg m^2 for revolute
        coordinates); the kinetic energy is ``1/2 qd^T D(q) qd``.
    potential:
        ``V(q) -> float`` (J).
    dof:
        The number of coordinates ``n``.
    step:
        Relative step of the finite differences (default ``5e-3``; see the module docs).
    name:
        A label for ``repr`` and printed equations.
    """

    def __init__(
        self,
        mass_matrix: Callable[[np.ndarray], object],
        potential: Callable[[np.ndarray], float],
        dof: int,
        *,
        step: float = DEFAULT_STEP,
        name: str | None = None,
    ):
        if not callable(mass_matrix) or not callable(potential):
            raise InvalidParameterError("mass_matrix and potential must be callables of q")
        if int(dof) != dof or dof < 1:
            raise InvalidParameterError(f"dof must be a positive integer, got {dof!r}")
        if not (math.isfinite(step) and 0 < step < 1):
            raise InvalidParameterError(f"step must be in (0, 1), got {step!r}")
        self._D = mass_matrix
        self._V = potential
        self._n = int(dof)
        self._step = float(step)
        self.name = name or "LagrangianSystem"
        # set by from_sympy
        self._exact = None
        self._sym = None

    # ------------------------------------------------------------------ construction
    @classmethod
    def from_sympy(cls, D, V, q, *, params: dict | None = None, simplify: bool = True, name: str | None = None) -> "LagrangianSystem":
        """A system from sympy expressions: ``D`` an n x n Matrix (or nested list), ``V`` an
        expression, ``q`` the n coordinate symbols. Every other symbol must be given a value in
        ``params`` (``{symbol_or_name: value}``). Derivatives are exact (symbolic)."""
        import sympy as sp

        q = list(q)
        n = len(q)
        D = sp.Matrix(D)
        V = sp.sympify(V)
        if D.shape != (n, n):
            raise DimensionError(f"D: expected a {n} x {n} matrix for {n} coordinates, got {D.shape}")
        if params:
            subs = {(sp.Symbol(k) if isinstance(k, str) else k): v for k, v in params.items()}
            D = D.subs(subs)
            V = V.subs(subs)
        free = (D.free_symbols | V.free_symbols) - set(q)
        if free:
            names = ", ".join(sorted(str(s) for s in free))
            raise InvalidParameterError(f"D and V contain symbols other than q: {names}; give their values in params=")
        if (D - D.T).applyfunc(sp.simplify) != sp.zeros(n, n):
            raise InvalidParameterError("D(q) must be symmetric")
        simp = sp.simplify if simplify else (lambda e: e)
        dD = [D.diff(qi) for qi in q]
        c = [[[simp(sp.Rational(1, 2) * (dD[i][k, j] + dD[j][k, i] - dD[k][i, j])) for k in range(n)] for j in range(n)] for i in range(n)]
        phi = [simp(sp.diff(V, qk)) for qk in q]
        hess = [[sp.diff(phi[k], q[j]) for j in range(n)] for k in range(n)]
        D_s = D.applyfunc(simp)

        def compile_(expr):
            f = sp.lambdify(q, expr, modules="numpy")
            return lambda x: np.asarray(f(*x), dtype=float)

        f_D = compile_(D_s)
        f_V = compile_(V)
        sys = cls(lambda x: f_D(x), lambda x: float(f_V(x)), n, name=name)
        sys._exact = {
            "dD": compile_(sp.Array(dD)),
            "c": compile_(sp.Array(c)),
            "phi": compile_(sp.Matrix(phi)),
            "hess": compile_(sp.Matrix(hess)),
        }
        sys._sym = {"q": q, "D": D_s, "V": V, "c": c, "phi": phi}
        return sys

    # ------------------------------------------------------------------ properties
    @property
    def dof(self) -> int:
        """The number of coordinates n."""
        return self._n

    @property
    def exact(self) -> bool:
        """True for a system made by :meth:`from_sympy` (symbolic derivatives)."""
        return self._exact is not None

    def __repr__(self) -> str:
        how = "sympy, exact derivatives" if self.exact else f"callables, 6th-order differences, step {self._step:g}"
        return f"LagrangianSystem(name={self.name!r}, dof={self._n}, {how})"

    # ------------------------------------------------------------------ single-row kernels
    def _mass(self, q: np.ndarray) -> np.ndarray:
        raw = np.asarray(self._D(q))
        if np.iscomplexobj(raw):
            # float() would drop the imaginary parts silently (and D would not be Hermitian-real)
            if np.any(raw.imag != 0):
                raise InvalidParameterError(f"mass_matrix(q) returned complex values at q = {q.tolist()}; D(q) must be real")
            raw = raw.real
        try:
            d = np.asarray(raw, dtype=float)
        except (TypeError, ValueError):
            raise InvalidParameterError(f"mass_matrix(q) did not return real numbers (dtype {raw.dtype})") from None
        if d.shape != (self._n, self._n):
            raise DimensionError(f"mass_matrix(q) returned shape {d.shape}, expected ({self._n}, {self._n})")
        if not np.all(np.isfinite(d)):
            raise NumericalError(f"mass_matrix(q) is not finite at q = {q.tolist()}")
        # D(q) is symmetric by definition (K = 1/2 qd^T D qd sees only its symmetric part, while
        # forward and inverse dynamics would use all of it and disagree)
        asym = float(np.max(np.abs(d - d.T))) if d.size else 0.0
        if asym > 1e-9 * max(1.0, float(np.max(np.abs(d)))):
            raise InvalidParameterError(f"mass_matrix(q) is not symmetric at q = {q.tolist()} (max |D - D^T| = {asym:.3g})")
        return d

    def _pot(self, q: np.ndarray) -> float:
        v = np.asarray(self._V(q), dtype=float)
        if v.size != 1:
            raise DimensionError(f"potential(q) returned shape {v.shape}, expected a scalar")
        v = float(v.reshape(()))
        if not math.isfinite(v):
            raise NumericalError(f"potential(q) is not finite at q = {q.tolist()}")
        return v

    def _diff(self, f: Callable[[np.ndarray], np.ndarray], q: np.ndarray, i: int) -> np.ndarray:
        h = self._step * max(1.0, abs(q[i]))
        acc = 0.0
        for o, w in zip(_D1_OFFSETS, _D1_WEIGHTS):
            x = q.copy()
            x[i] += o * h
            acc = acc + w * np.asarray(f(x), dtype=float)
        return acc / (60.0 * h)

    def _dmass(self, q: np.ndarray) -> np.ndarray:
        """dD[i] = d D / d q_i, shape (n, n, n)."""
        if self._exact:
            return self._exact["dD"](q).reshape(self._n, self._n, self._n)
        return np.stack([self._diff(self._mass, q, i) for i in range(self._n)])

    def _christoffel(self, q: np.ndarray) -> np.ndarray:
        n = self._n
        if self._exact:
            return self._exact["c"](q).reshape(n, n, n)
        dD = self._dmass(q)
        # c[i, j, k] = 1/2 (dD[i][k, j] + dD[j][k, i] - dD[k][i, j])
        return 0.5 * (np.einsum("ikj->ijk", dD) + np.einsum("jki->ijk", dD) - np.einsum("kij->ijk", dD))

    def _gravity(self, q: np.ndarray) -> np.ndarray:
        if self._exact:
            return self._exact["phi"](q).reshape(self._n)
        return np.array([self._diff(lambda x: self._pot(x), q, k) for k in range(self._n)], dtype=float)

    def _hessian(self, q: np.ndarray) -> np.ndarray:
        """d phi_k / d q_j at [k, j]."""
        if self._exact:
            return self._exact["hess"](q).reshape(self._n, self._n)
        cols = [self._diff(self._gravity, q, j) for j in range(self._n)]
        h = np.stack(cols, axis=1)
        return 0.5 * (h + h.T)

    def _map(self, args, names, kernel, item_ndim):
        rows = [_as_rows(a, self._n, w) for a, w in zip(args, names)]
        batched = any(b for _, b in rows)
        if not batched:
            return kernel(*[r[0] for r, _ in rows])
        ns = {r.shape[0] for r, b in rows if b}
        if len(ns) != 1:
            raise DimensionError(f"batched inputs disagree on N: {sorted(ns)}")
        N = ns.pop()
        out = [kernel(*[r[s] if b else r[0] for r, b in rows]) for s in range(N)]
        return np.array(out, dtype=float)

    # ------------------------------------------------------------------ public API
    def mass_matrix(self, q) -> np.ndarray:
        """D(q), shape (n, n) or (N, n, n)."""
        return self._map([q], ["q"], self._mass, 2)

    def mass_matrix_derivatives(self, q) -> np.ndarray:
        """``dD[i] = d D / d q_i``, shape (n, n, n) or (N, n, n, n)."""
        return self._map([q], ["q"], self._dmass, 3)

    def christoffel(self, q) -> np.ndarray:
        """``c[i, j, k] = c_ijk(q)`` (first kind, the notes' order, 0-based), (n, n, n)."""
        return self._map([q], ["q"], self._christoffel, 3)

    def coriolis_matrix(self, q, v) -> np.ndarray:
        """C(q, v) with ``C[k, j] = sum_i c_ijk v_i``."""
        return self._map([q, v], ["q", "v"], lambda q, v: np.einsum("ijk,i->kj", self._christoffel(q), v), 2)

    def gravity_torques(self, q) -> np.ndarray:
        """g(q) = phi(q) = dV/dq, (n,)."""
        return self._map([q], ["q"], self._gravity, 1)

    def potential_hessian(self, q) -> np.ndarray:
        """``H[k, j] = d phi_k / d q_j = d^2 V / d q_j d q_k``, (n, n)."""
        return self._map([q], ["q"], self._hessian, 2)

    def inverse_dynamics(self, q, v, a) -> np.ndarray:
        """tau = D(q) a + C(q, v) v + g(q)."""

        def k(q, v, a):
            c = np.einsum("ijk,i->kj", self._christoffel(q), v)
            return self._mass(q) @ a + c @ v + self._gravity(q)

        return self._map([q, v, a], ["q", "v", "a"], k, 1)

    def forward_dynamics(self, q, v, tau) -> np.ndarray:
        """a = D(q)^-1 (tau - C(q, v) v - g(q)) (Cholesky)."""

        def k(q, v, tau):
            c = np.einsum("ijk,i->kj", self._christoffel(q), v)
            rhs = tau - c @ v - self._gravity(q)
            try:
                L = np.linalg.cholesky(self._mass(q))
            except np.linalg.LinAlgError:
                raise NotPositiveDefiniteError(f"D(q) is not positive definite at q = {q.tolist()}") from None
            return np.linalg.solve(L.T, np.linalg.solve(L, rhs))

        return self._map([q, v, tau], ["q", "v", "tau"], k, 1)

    def kinetic_energy(self, q, v):
        """K = 1/2 v^T D(q) v (J): a float, or (N,)."""
        return self._map([q, v], ["q", "v"], lambda q, v: float(0.5 * v @ self._mass(q) @ v), 0)

    def potential_energy(self, q):
        """V(q) (J): a float, or (N,)."""
        return self._map([q], ["q"], self._pot, 0)

    def coupling(self, samples: int = 32, tol: float = 1e-9, seed: int = 0, low: float = -math.pi, high: float = math.pi):
        """Which terms couple the joints (:class:`denavit.Coupling`), sampled at ``samples``
        seeded points uniform in ``[low, high]`` per coordinate, relative tolerance ``tol``
        (use ``tol >= 1e-8`` for callables: their differences are accurate to ~1e-13 for c_ijk
        but ~1e-10 for the gravity Hessian)."""
        pts = _core.coupling_points(self._n, samples, seed, low, high)
        D = np.array([self._mass(p) for p in pts])
        c = np.array([self._christoffel(p) for p in pts])
        g = np.array([self._gravity(p) for p in pts])
        H = np.array([self._hessian(p) for p in pts])
        return _core.coupling_from_samples(D, c, g, H, tol)

    def simulate(self, q0, v0, t1, **kwargs):
        """:func:`denavit.simulate` on this system."""
        return _core.simulate(self, q0, v0, t1, **kwargs)

    # ------------------------------------------------------------------ printed equations
    def equations(self, latex: bool = False) -> str:
        """The equations of motion in the notes' form, one ``tau_k`` per coordinate, followed
        by the non-zero ``d_kj``, ``c_ijk`` and ``phi_k`` (sympy systems only)::

            tau_1 = d_11 q1'' + d_12 q2'' + c_121 q1' q2' + c_211 q2' q1' + c_221 q2'^2 + phi_1
        """
        if self._sym is None:
            raise InvalidParameterError("equations() needs a system made by LagrangianSystem.from_sympy")
        import sympy as sp

        q, D, c, phi = self._sym["q"], self._sym["D"], self._sym["c"], self._sym["phi"]
        n = self._n
        idx = lambda *a: "".join(str(i + 1) for i in a)  # noqa: E731
        lines = []
        for k in range(n):
            terms, defs = [], []
            for j in range(n):
                if D[k, j] != 0:
                    terms.append((rf"d_{{{idx(k, j)}}} \ddot{{{sp.latex(q[j])}}}", f"d_{idx(k, j)} {q[j]}''"))
                    defs.append((rf"d_{{{idx(k, j)}}} = {sp.latex(D[k, j])}", f"d_{idx(k, j)} = {D[k, j]}"))
            for i in range(n):
                for j in range(n):
                    e = c[i][j][k]
                    if e == 0:
                        continue
                    if i == j:
                        terms.append((rf"c_{{{idx(i, j, k)}}} \dot{{{sp.latex(q[i])}}}^2", f"c_{idx(i, j, k)} {q[i]}'^2"))
                    else:
                        terms.append((rf"c_{{{idx(i, j, k)}}} \dot{{{sp.latex(q[i])}}} \dot{{{sp.latex(q[j])}}}", f"c_{idx(i, j, k)} {q[i]}' {q[j]}'"))
                    if i <= j:
                        same = f" = c_{idx(j, i, k)}" if i != j else ""
                        same_l = rf" = c_{{{idx(j, i, k)}}}" if i != j else ""
                        defs.append((rf"c_{{{idx(i, j, k)}}}{same_l} = {sp.latex(e)}", f"c_{idx(i, j, k)}{same} = {e}"))
            if phi[k] != 0:
                terms.append((rf"\phi_{{{k + 1}}}", f"phi_{k + 1}"))
                defs.append((rf"\phi_{{{k + 1}}} = {sp.latex(phi[k])}", f"phi_{k + 1} = {phi[k]}"))
            if latex:
                rhs = " + ".join(t[0] for t in terms) or "0"
                lines.append(rf"\tau_{{{k + 1}}} &= {rhs}")
                lines.extend(rf"&\quad {d[0]}" for d in defs)
            else:
                rhs = " + ".join(t[1] for t in terms) or "0"
                lines.append(f"tau_{k + 1} = {rhs}")
                lines.extend(f"    {d[1]}" for d in defs)
        if latex:
            return "\\begin{aligned}\n" + " \\\\\n".join(lines) + "\n\\end{aligned}"
        return "\n".join(lines)

    def equations_latex(self) -> str:
        """:meth:`equations` as LaTeX (an ``aligned`` block)."""
        return self.equations(latex=True)


class ComputedTorque:
    """Computed-torque control about a :class:`denavit.JointTrajectory`: a callable
    ``torque(t, q, v) = model.inverse_dynamics(q, v, qdd_d + kd (v_d - v) + kp (q_d - q))``
    for :func:`denavit.simulate`. ``model`` is anything with ``inverse_dynamics`` (a
    ``PlanarElbow``, a ``LagrangianSystem``, a ``Robot``); with an exact model the error obeys
    ``e'' + kd e' + kp e = 0`` per joint."""

    def __init__(self, model, trajectory, kp: float | Sequence[float] = 100.0, kd: float | Sequence[float] = 20.0):
        n = trajectory.dof
        self.model = model
        self.trajectory = trajectory
        self.kp = np.broadcast_to(np.asarray(kp, dtype=float), (n,)).copy()
        self.kd = np.broadcast_to(np.asarray(kd, dtype=float), (n,)).copy()
        if np.any(self.kp < 0) or np.any(self.kd < 0) or not np.all(np.isfinite(np.r_[self.kp, self.kd])):
            raise InvalidParameterError("kp and kd must be finite and >= 0")

    def __call__(self, t: float, q, v) -> np.ndarray:
        qr, vr, ar = self.trajectory.evaluate(t)
        a = ar + self.kd * (vr - np.asarray(v)) + self.kp * (qr - np.asarray(q))
        return np.asarray(self.model.inverse_dynamics(q, v, a), dtype=float)


__all__ = ["LagrangianSystem", "ComputedTorque", "DEFAULT_STEP"]
