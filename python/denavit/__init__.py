"""denavit: kinematics, singularities, inverse kinematics and dynamics of robot arms.

Conventions (everywhere): SI units and radians; 6-vectors and Jacobian rows are
``[linear; angular]``; gravity is a settable vector, default ``[0, 0, -9.81]``; ``q[i]`` moves
``robot.joint_names[i]``.
"""

from . import _core
from ._core import (
    DHLink,
    Robot,
    SingularityCause,
    SingularityReport,
    IkResult,
    IkSolutions,
    Identification,
    IkFree,
    DenavitError,
    DimensionError,
    NonFiniteError,
    DTypeError,
    UrdfError,
    UnsupportedJointError,
    DHTableError,
    InvalidParameterError,
    NotPositiveDefiniteError,
    NotConvergedError,
    NumericalError,
    UnknownNameError,
    DenavitIOError,
    PlanarElbow,
    Coupling,
    JointTrajectory,
    SimulationResult,
    simulate,
    compare_drives,
    BUILTIN_NAMES,
)
from . import models
from .lagrangian import LagrangianSystem, ComputedTorque

__version__ = _core.__version__


def _symbolic(self, numeric: bool = False, symbols=("a", "d"), frame=None):
    """Symbolic A_i, T_0^i and J(q) of a DH robot in the notes' shorthand (needs sympy); see
    :func:`denavit.symbolic.derive`."""
    from .symbolic import derive

    return derive(self, numeric=numeric, symbols=symbols, frame=frame)


Robot.symbolic = _symbolic  # pure-Python method on the compiled class (sympy imported on use)

from . import interop as _interop  # noqa: E402 (needs Robot and DHLink above)

# Converters to and from Pinocchio and the Robotics Toolbox (both imported on use).
Robot.to_pinocchio = _interop.to_pinocchio
Robot.from_pinocchio = staticmethod(_interop.from_pinocchio)
Robot.from_toolbox = staticmethod(_interop.from_toolbox)
DHLink.from_toolbox = staticmethod(_interop.dhlink_from_toolbox)

__all__ = [
    "BUILTIN_NAMES",
    "DHLink",
    "Robot",
    "SingularityCause",
    "SingularityReport",
    "IkResult",
    "IkSolutions",
    "Identification",
    "IkFree",
    "models",
    "DenavitError",
    "DimensionError",
    "NonFiniteError",
    "DTypeError",
    "UrdfError",
    "UnsupportedJointError",
    "DHTableError",
    "InvalidParameterError",
    "NotPositiveDefiniteError",
    "NotConvergedError",
    "NumericalError",
    "UnknownNameError",
    "DenavitIOError",
    "PlanarElbow",
    "Coupling",
    "JointTrajectory",
    "SimulationResult",
    "simulate",
    "compare_drives",
    "LagrangianSystem",
    "ComputedTorque",
]
