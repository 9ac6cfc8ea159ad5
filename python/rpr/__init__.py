"""rpr: exact, fast, closed-form kinematics and dynamics of three-link R-P-R manipulators (a revolute, a prismatic and
a revolute joint), the three kinematic schemes of S. V. Alekseeva (2019), on NumPy arrays.

Every function of a state takes one state (arrays of shape (3,)) or a batch (shape (N, 3)) and returns NumPy float64
arrays; a batch runs in C++ without the GIL, optionally over threads. docs/python.md describes the API.

    import rpr
    m = rpr.Model.example(1)
    tau = rpr.inverse_dynamics(m, [0, 0.3, 0], [0, 0, 0], [0, 0, 0])
"""

from ._errors import Error, IkError, ParameterError, SimulationError
from ._rpr import *  # noqa: F401,F403
from ._rpr import __version__, has_cvode  # noqa: F401
