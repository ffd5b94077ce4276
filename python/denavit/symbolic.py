"""Symbolic forward kinematics and Jacobians of DH robots, in the course notes' form (needs sympy:
``pip install denavit[symbolic]``).

For a robot built from a DH table, :func:`derive` (also ``robot.symbolic()``) gives every
``A_i(q_i)``, the running products ``T_0^i`` and the geometric Jacobian ``J(q)`` (rows
``[linear; angular]``, world axes at the end-effector origin: the notes' ``J`` and
``robot.jacobian``'s default) as simplified sympy matrices. Printing uses the notes' shorthand:
``c1 = cos(q1)``, ``s1 = sin(q1)``, ``c23 = cos(q2 + q3)``, ``s234 = sin(q2 + q3 + q4)``.

Link parameters are symbols (``a2``, ``d1``; zero entries stay 0, twist angles stay exact
numbers such as ``pi/2``) or, with ``numeric=True``, the robot's numbers, kept as exact
rationals (``0.4318`` is ``2159/5000`` inside, printed ``0.4318``). Joint variables are ``q1 ..
qn`` for every joint (a prismatic joint's ``q_i`` adds to ``d_i``, a revolute joint's to
``theta_i``, as in the notes' tables). The standard convention is
``A_i = Rot_z(theta_i) Trans_z(d_i) Trans_x(a_i) Rot_x(alpha_i)``; the modified (Craig) one is
``A_i = Rot_x(alpha_{i-1}) Trans_x(a_{i-1}) Rot_z(theta_i) Trans_z(d_i)``, whose row ``i``
parameters are named ``a{i-1}``, ``alpha{i-1}``.

Example::

    import denavit as dv
    sk = dv.models.elbow_spherical_wrist().symbolic()
    print(sk.T(3))          # T_0^3 in shorthand
    print(sk.latex("T3"))   # the same as LaTeX
    J = sk.jacobian_function()([0.1, 0.2, 0.3, 0.4, 0.5, 0.6])  # numbers, (6, 6)
"""

from __future__ import annotations

import math
from fractions import Fraction
from typing import Any, Callable, Iterable, Optional, Sequence

import numpy as np

try:
    import sympy as sp
except ImportError as e:  # pragma: no cover - exercised only without sympy
    raise ImportError("denavit.symbolic needs sympy: pip install 'denavit[symbolic]' (or pip install sympy)") from e

__all__ = ["derive", "SymbolicRobot", "shorthand", "to_text", "to_latex"]


# ---- numbers ------------------------------------------------------------------------------------


def _exact(x: float, tol: float = 1e-12) -> sp.Expr:
    """A float as an exact sympy number: 0, integers and the shortest decimal it prints as."""
    x = float(x)
    if abs(x) < tol:
        return sp.Integer(0)
    if abs(x - round(x)) < tol:
        return sp.Integer(int(round(x)))
    return sp.Rational(repr(x))


def _exact_angle(x: float, tol: float = 1e-12) -> sp.Expr:
    """An angle as a rational multiple of pi when it is one (denominator up to 24), else exact."""
    x = float(x)
    f = Fraction(x / math.pi).limit_denominator(24)
    if abs(float(f) * math.pi - x) < tol:
        return sp.Rational(f.numerator, f.denominator) * sp.pi
    return _exact(x, tol)


def _is_decimal(r: sp.Rational) -> bool:
    """Whether a non-integer rational has a finite decimal expansion (denominator 2^a 5^b)."""
    d = int(r.q)
    if d == 1:
        return False
    for f in (2, 5):
        while d % f == 0:
            d //= f
    return d == 1


def _decimals(expr: Any) -> Any:
    """Decimal rationals (the DH numbers, 2159/5000) as floats (0.4318), for printing only."""
    expr = sp.sympify(expr)
    return expr.xreplace({r: sp.Float(r, 17) for r in expr.atoms(sp.Rational) if _is_decimal(r)})


def to_text(expr: Any) -> str:
    """Plain text of an expression or matrix (shorthand symbols, decimals kept short)."""
    return sp.sstr(_decimals(expr), full_prec=False)


def to_latex(expr: Any) -> str:
    """LaTeX of an expression or matrix (``c_{23}``, ``s_{1}``, decimals kept short)."""
    return sp.latex(_decimals(expr), full_prec=False, mat_str="bmatrix", mat_delim="")


# ---- the notes' shorthand -----------------------------------------------------------------------


def _joint_sum(arg: sp.Expr, qs: Sequence[sp.Symbol]) -> Optional[list[int]]:
    """Joint numbers (1-based) if ``arg`` is q_i + q_j + ... with unit coefficients."""
    terms = sp.Add.make_args(sp.expand(arg))
    idx = []
    for t in terms:
        if t in qs:
            idx.append(qs.index(t) + 1)
        else:
            return None
    return sorted(idx) if len(set(idx)) == len(idx) else None


def shorthand(expr: Any, qs: Sequence[sp.Symbol]) -> Any:
    """Replace cos(q_i) by c_i, sin(q2 + q3) by s23 and so on (other arguments stay as they are),
    and pull common factors out (``c1*(a2*c2 + a3*c23)``)."""

    def rep(f):
        idx = _joint_sum(f.args[0], qs)
        if idx is None:
            return f
        sep = "_" if max(idx) > 9 else ""
        return sp.Symbol(("c" if f.func == sp.cos else "s") + sep.join(str(i) for i in idx), real=True)

    def one(e):
        e = sp.sympify(e).replace(lambda x: isinstance(x, (sp.cos, sp.sin)), rep)
        return sp.factor_terms(e)

    if isinstance(expr, sp.MatrixBase):
        return expr.applyfunc(one)
    return one(expr)


def _simplify(e: sp.Expr) -> sp.Expr:
    e = sp.expand(e)
    if e.has(sp.sin, sp.cos):
        e = sp.trigsimp(e)
    return e


# ---- the derivation -----------------------------------------------------------------------------


def _dh_matrix(convention: str, a, alpha, d, theta) -> sp.Matrix:
    ct, st, ca, sa = sp.cos(theta), sp.sin(theta), sp.cos(alpha), sp.sin(alpha)
    if convention == "standard":
        return sp.Matrix([[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [0, sa, ca, d], [0, 0, 0, 1]])
    return sp.Matrix([[ct, -st, 0, a], [st * ca, ct * ca, -sa, -sa * d], [st * sa, ct * sa, ca, ca * d], [0, 0, 0, 1]])


def _exact_pose(m: np.ndarray) -> sp.Matrix:
    return sp.Matrix(4, 4, [_exact(x) for x in np.asarray(m, float).ravel()])


class SymbolicRobot:
    """Symbolic kinematics of a DH robot; see the module docs. Matrices are full sympy
    expressions in ``q`` (evaluate them with :meth:`evaluate` or the ``*_function`` helpers);
    :meth:`text`, :meth:`latex` and ``str()`` print them in the notes' shorthand."""

    def __init__(self, robot, numeric: bool = False, symbols: Iterable[str] = ("a", "d"), frame: Optional[str] = None):
        links = robot.dh_links()
        if links is None:
            from . import InvalidParameterError

            raise InvalidParameterError(f"symbolic: '{robot.name}' was not built from a DH table (symbolic derivation needs DH parameters)")
        self.robot_name: str = robot.name
        self.convention: str = robot.dh_convention
        self.n: int = len(links)
        self.joint_types: list[str] = list(robot.joint_types)
        self.q: tuple[sp.Symbol, ...] = sp.symbols(f"q1:{self.n + 1}", real=True)
        symbols = set() if numeric else set(symbols)
        unknown = symbols - {"a", "alpha", "d", "theta"}
        if unknown:
            raise ValueError(f"symbolic: symbols must name DH parameters 'a', 'alpha', 'd', 'theta', not {sorted(unknown)}")
        #: Values of the parameter symbols (symbol -> float), to evaluate the expressions.
        self.parameters: dict[sp.Symbol, float] = {}
        #: The DH table as sympy entries: one dict (a, alpha, d, theta) per row, joint variable added.
        self.table: list[dict[str, sp.Expr]] = []
        off = 1 if self.convention == "modified" else 0
        for i, link in enumerate(links, start=1):
            row = {}
            for key in ("a", "alpha", "d", "theta"):
                value = float(getattr(link, key))
                number = _exact_angle(value) if key in ("alpha", "theta") else _exact(value)
                if key in symbols and number != 0:
                    sub = i - off if key in ("a", "alpha") else i
                    s = sp.Symbol(f"{key}{sub}", real=True)
                    self.parameters[s] = value
                    row[key] = s
                else:
                    row[key] = number
            if link.joint == "revolute":
                row["theta"] = row["theta"] + self.q[i - 1]
            else:
                row["d"] = row["d"] + self.q[i - 1]
            self.table.append(row)
        self.base: sp.Matrix = _exact_pose(robot.base)
        self.tool: sp.Matrix = _exact_pose(robot.tool)
        self._frame = frame or robot.end_effector
        #: A_i(q_i), i = 1..n (index 0 is A_1).
        self.A: list[sp.Matrix] = [
            _dh_matrix(self.convention, r["a"], r["alpha"], r["d"], r["theta"]).applyfunc(_simplify) for r in self.table
        ]
        self._T: list[sp.Matrix] = [self.base]
        self._J: Optional[sp.Matrix] = None

    # -- products ---------------------------------------------------------------------------------

    def T(self, i: Optional[int] = None) -> sp.Matrix:
        """``T_0^i = base A_1 ... A_i`` (default ``i = n``), simplified; ``T(0)`` is the base."""
        i = self.n if i is None else int(i)
        if not 0 <= i <= self.n:
            raise ValueError(f"T: i must be in 0..{self.n}, got {i}")
        while len(self._T) <= i:
            k = len(self._T)
            self._T.append((self._T[-1] * self.A[k - 1]).applyfunc(_simplify))
        return self._T[i]

    def pose(self, frame: Optional[str] = None) -> sp.Matrix:
        """World pose of a frame: ``base``, ``link1`` .. ``linkN`` or ``tool`` (default: the
        robot's end effector when it is one of these)."""
        frame = frame or self._frame
        if frame == "base":
            return self.T(0)
        if frame == "tool":
            if self.tool == sp.eye(4):
                return self.T()
            t = self.T() * self.tool
            if self.tool[:3, :3] == sp.eye(3):  # a pure offset: only the position changes
                return t[:3, :3].row_join(t[:3, 3].applyfunc(_simplify)).col_join(t[3:, :])
            return t.applyfunc(_simplify)
        if frame.startswith("link") and frame[4:].isdigit() and 1 <= int(frame[4:]) <= self.n:
            return self.T(int(frame[4:]))
        raise ValueError(f"symbolic: frame '{frame}' is not base, link1..link{self.n} or tool")

    def jacobian(self, frame: Optional[str] = None) -> sp.Matrix:
        """The geometric Jacobian (6, n) of ``frame`` (default: the end effector): rows
        ``[v; w]`` in world axes at the frame origin. ``Jv = dp/dq``; ``Jw`` column k is joint
        k's axis (``z_{k-1}``, standard; ``z_k``, modified) for revolute joints, 0 for prismatic."""
        use_cache = frame is None or frame == self._frame
        if use_cache and self._J is not None:
            return self._J
        frame = frame or self._frame
        p = self.pose(frame)[:3, 3]
        # Joints after link i do not move it; the tool moves with every joint.
        moving = 0 if frame == "base" else int(frame[4:]) if frame.startswith("link") else self.n
        cols = []
        for k in range(self.n):
            # The derivative of a simplified product is already in sum-of-angle form.
            jv = p.diff(self.q[k]).applyfunc(sp.expand)
            if k >= moving:
                jw = sp.zeros(3, 1)
            elif self.joint_types[k] == "revolute":
                axis_frame = self.T(k + 1 if self.convention == "modified" else k)
                jw = axis_frame[:3, 2]
            else:
                jw = sp.zeros(3, 1)
            cols.append(jv.col_join(jw))
        j = sp.Matrix.hstack(*cols)
        if use_cache:
            self._J = j
        return j

    # -- numbers ----------------------------------------------------------------------------------

    def _lambdify(self, expr) -> Callable[[Any], np.ndarray]:
        e = sp.sympify(expr).subs({s: _exact(v) for s, v in self.parameters.items()})
        f = sp.lambdify([self.q], e, "numpy")

        def call(q):
            q = np.asarray(q, dtype=float)
            if q.shape != (self.n,):
                raise ValueError(f"q: expected shape ({self.n},), got {q.shape}")
            return np.asarray(f(q), dtype=float)

        return call

    def evaluate(self, expr, q) -> np.ndarray:
        """Numbers of any expression or matrix derived here at joint values ``q``."""
        return self._lambdify(expr)(q)

    def fk_function(self, frame: Optional[str] = None) -> Callable[[Any], np.ndarray]:
        """A numpy function q -> (4, 4) pose of ``frame``."""
        return self._lambdify(self.pose(frame))

    def jacobian_function(self, frame: Optional[str] = None) -> Callable[[Any], np.ndarray]:
        """A numpy function q -> (6, n) Jacobian of ``frame``."""
        return self._lambdify(self.jacobian(frame))

    # -- printing ---------------------------------------------------------------------------------

    def shorthand(self, expr) -> Any:
        """``expr`` with c1, s23, ... (see :func:`shorthand`)."""
        return shorthand(expr, list(self.q))

    def _items(self, parts: Sequence[str]):
        for part in parts:
            if part == "A":
                for i, a in enumerate(self.A, start=1):
                    yield f"A_{i}", f"A_{{{i}}}", a
            elif part == "T":
                for i in range(1, self.n + 1):
                    yield f"T_0^{i}", f"T_0^{{{i}}}", self.T(i)
            elif part.startswith("T") and part[1:].isdigit():
                i = int(part[1:])
                yield f"T_0^{i}", f"T_0^{{{i}}}", self.T(i)
            elif part == "tool":
                yield "T_0^tool", r"T_0^{\mathrm{tool}}", self.pose("tool")
            elif part == "J":
                yield f"J({self._frame})", r"J(q)", self.jacobian()
            else:
                raise ValueError(f"unknown part '{part}' (use 'A', 'T', 'T3', 'tool', 'J')")

    def text(self, parts: Sequence[str] | str = ("A", "T", "J")) -> str:
        """The chosen parts as plain text in shorthand: 'A' (every A_i), 'T' (every T_0^i),
        'T3' (one product), 'tool', 'J'."""
        parts = [parts] if isinstance(parts, str) else parts
        out = [self._legend()]
        for name, _, m in self._items(parts):
            out.append(f"{name} =\n{_matrix_text(self.shorthand(m))}")
        return "\n\n".join(out)

    def latex(self, parts: Sequence[str] | str = ("A", "T", "J")) -> str:
        """The chosen parts (see :meth:`text`) as LaTeX equations, one per line."""
        parts = [parts] if isinstance(parts, str) else parts
        return "\n".join(f"{tex} = {to_latex(self.shorthand(m))}" for _, tex, m in self._items(parts))

    def _legend(self) -> str:
        params = ", ".join(f"{s} = {v:g}" for s, v in self.parameters.items())
        return (
            f"{self.robot_name}: {self.convention} DH, c1 = cos(q1), s23 = sin(q2 + q3), ...\n"
            + (f"parameters: {params}" if params else "parameters: the robot's numbers")
        )

    def __str__(self) -> str:
        return self.text(("A", "T"))

    def __repr__(self) -> str:
        return f"SymbolicRobot('{self.robot_name}', {self.convention} DH, n={self.n}, symbols={sorted(map(str, self.parameters))})"

    def _repr_latex_(self) -> str:  # Jupyter
        return "$$" + to_latex(self.shorthand(self.T())) + "$$"


def _matrix_text(m: sp.Matrix, width: int = 110) -> str:
    """A matrix as aligned rows when it fits in ``width``, else entry by entry."""
    cells = [[to_text(m[r, c]) for c in range(m.cols)] for r in range(m.rows)]
    w = [max(len(cells[r][c]) for r in range(m.rows)) for c in range(m.cols)]
    if sum(w) + 3 * m.cols + 4 <= width:
        return "\n".join("  [ " + "   ".join(cells[r][c].rjust(w[c]) for c in range(m.cols)) + " ]" for r in range(m.rows))
    return "\n".join(f"  [{r + 1},{c + 1}] {cells[r][c]}" for r in range(m.rows) for c in range(m.cols))


def derive(robot, numeric: bool = False, symbols: Iterable[str] = ("a", "d"), frame: Optional[str] = None) -> SymbolicRobot:
    """Symbolic A_i, T_0^i and J(q) of a DH robot (see the module docs).

    ``numeric=False`` makes the non-zero DH parameters named in ``symbols`` (default lengths
    ``a`` and ``d``; add ``"alpha"``, ``"theta"`` for angles) into symbols ``a2``, ``d1``, ...;
    ``numeric=True`` uses the robot's numbers. ``frame`` is the Jacobian's frame (default: the
    robot's end effector)."""
    return SymbolicRobot(robot, numeric=numeric, symbols=symbols, frame=frame)
