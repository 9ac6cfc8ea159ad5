"""The exceptions of rpr: the C++ library's rpr::Error, rpr::ParameterError, rpr::IkError, rpr::FileError and
rpr::SimulationError."""

from __future__ import annotations

from typing import Any


class Error(RuntimeError):
    """Base class of every exception rpr raises."""


class ParameterError(Error, ValueError):
    """A model parameter, an option or an argument is invalid.

    ``str(e)`` is "<field>: <reason>"; ``e.field`` is the field alone, in the spelling of the model file
    ("links[1].inertia", "drives[0].gear_ratio": indices count from 0, links[0] is link 1), the option
    ("rtol", "limits[2]") or the argument ("q", "qd[17]" for state 17 of a batch). For a model file the message
    starts with the file name. An empty field means the document as a whole (e.g. invalid JSON).
    """

    def __init__(self, message: str, field: str = "") -> None:
        super().__init__(message)
        self.field = field

    def __reduce__(self) -> Any:
        return (type(self), (str(self), self.field))


class IkError(Error, ValueError):
    """A gripper target has no inverse-kinematics solution (inverse_kinematics_nearest).

    ``e.status`` says why: "out_of_reach" or "outside_joint_limits"; the message names the reach interval missed or,
    for each solution, the joint and its limits.
    """

    def __init__(self, message: str, status: str = "") -> None:
        super().__init__(message)
        self.status = status

    def __reduce__(self) -> Any:
        return (type(self), (str(self), self.status))


class FileError(Error):
    """A file cannot be opened or read, or what it holds is invalid (a part catalog of rpr.select_drives).

    ``str(e)`` is one line that starts with the file name and, for a malformed row, its line and column:
    "motors.csv:5: column mass (4): not a number (got \"1.2kg\")".
    """


class SimulationError(Error):
    """A simulation run failed: the integrator gave up, the motor-torque function returned a non-finite value, or the
    step limit was reached. (An exception raised by the motor-torque function itself propagates unchanged.)

    ``e.flag`` is the solver's flag ("CV_TOO_MUCH_WORK", "RPR_NON_FINITE_STATE", ...), ``e.cause`` why the run ended
    ("solver", "too_much_work", "motor_callback_non_finite", "non_finite_state", ...), ``e.t``, ``e.q``, ``e.qd`` the
    last good state and ``e.partial`` the rpr.SimulationResult up to the failure.
    """

    def __init__(self, message: str, flag: str = "", cause: str = "", t: float = float("nan"), q: Any = None,
                 qd: Any = None, partial: Any = None) -> None:
        super().__init__(message)
        self.flag = flag
        self.cause = cause
        self.t = t
        self.q = q
        self.qd = qd
        self.partial = partial

    def __reduce__(self) -> Any:
        return (type(self), (str(self), self.flag, self.cause, self.t, self.q, self.qd, self.partial))
