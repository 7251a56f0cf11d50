"""Exceptions raised by seatmj.  Every one names the problem it reports."""


class SeatmjError(Exception):
    """Base class: a problem the user can fix (bad input, missing file)."""


class ParameterError(SeatmjError, ValueError):
    """An invalid physical or numerical parameter (negative mass, empty range...)."""


class ModelFileError(SeatmjError, FileNotFoundError):
    """An MJCF model file that cannot be found or compiled."""


class SimulationError(SeatmjError, RuntimeError):
    """A simulation that diverged, or whose control law failed while stepping."""


class ProofError(SimulationError):
    """A run that cannot prove its physics ran: the control callback did not run on every
    step, or the floor motion applied is not the one asked for.  Not the user's input:
    the command line exits 1 (2 is for input the user can fix)."""


class CallbackError(SeatmjError, RuntimeError):
    """A problem installing or removing the global MuJoCo control callback."""
