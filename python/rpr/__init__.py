"""rpr: exact, fast, closed-form kinematics and dynamics of three-link R-P-R manipulators (a revolute, a prismatic and
a revolute joint), the kinematic schemes of S. V. Alekseeva (2019), on NumPy arrays.

Every function of a state takes one state (arrays of shape (3,)) or a batch (shape (N, 3)) and returns NumPy float64
arrays; a batch runs in C++ without the GIL, optionally over threads. docs/python.md describes the API.

    import rpr
    m = rpr.Model.example(1)
    tau = rpr.inverse_dynamics(m, [0, 0.3, 0], [0, 0, 0], [0, 0, 0])

The compiled module comes in copies for x86-64 levels; the highest the processor supports is imported (cpu_level
names it: "baseline" or e.g. "x86-64-v3"; the environment variable RPR_CPU_LEVEL chooses one).
"""

from typing import TYPE_CHECKING

from ._errors import Error, FileError, IkError, ParameterError, SimulationError  # noqa: F401
from ._load import load as _load

_rpr, cpu_level = _load(__name__)

if TYPE_CHECKING:
    from ._rpr import *  # noqa: F401,F403
    from ._rpr import __version__, has_cvode  # noqa: F401
else:
    globals().update({name: getattr(_rpr, name) for name in dir(_rpr) if not name.startswith("_")})
    __version__ = _rpr.__version__


def _model_from_state(state):
    """A Model from its pickled state, in whichever copy of the module this process runs."""
    model = Model.__new__(Model)
    model.__setstate__(state)
    return model


# A Model pickles through the package, not through the copy of the module that made it, so that it unpickles on a
# machine that runs another copy.
Model.__reduce__ = lambda self: (_model_from_state, (self.__getstate__(),))
