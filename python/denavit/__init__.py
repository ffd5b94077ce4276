"""denavit: kinematics, singularities, inverse kinematics and dynamics of robot arms.

Conventions (everywhere): SI units and radians; 6-vectors and Jacobian rows are
``[linear; angular]``; gravity is a settable vector, default ``[0, 0, -9.81]``; ``q[i]`` moves
``robot.joint_names[i]``.
"""

from . import _core
from ._core import (
    DHLink,
    Robot,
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
)
from . import models

__version__ = _core.__version__

__all__ = [
    "DHLink",
    "Robot",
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
]
