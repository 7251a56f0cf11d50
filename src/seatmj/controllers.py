"""Semi-active control laws for the MR damper (seat-physics.md section 3).

A controller is a small frozen object holding its parameters.  Each one has
two faces:

* ``params()`` / ``kind``: the numbers the compiled control callback
  (:mod:`seatmj.kernel`) reads from the run's ``mjData.userdata``;
* ``command(inputs)``: the plain-Python reference of the same law, used by
  the reference callback and the tests.

``command`` returns ``(desired_force, current)``: a law either asks for a
resisting force [N] (signed like the piston velocity when dissipative; the
damper model turns it into a current) or sets the current [A] directly
(``desired_force`` is then ``nan``).  The damper's semi-active limits are
applied afterwards, by the damper model, for every law.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import ClassVar

from .errors import ParameterError

CTL_FIELD_OFF = 0
CTL_CONSTANT_CURRENT = 1
CTL_SKYHOOK = 2
CTL_GROUNDHOOK = 3


@dataclass(frozen=True)
class ControlInputs:
    """What a control law may measure at one instant (SI units).

    Attributes:
        time: simulation time [s].
        stroke: piston displacement from its rest position, positive in
            extension [m] (the crash laws use compression = -stroke).
        v_rel: piston (relative) velocity [m/s].
        v_seat: seat absolute vertical velocity [m/s].
        v_floor: floor absolute vertical velocity [m/s].
        a_floor: floor absolute vertical acceleration [m/s^2].
    """

    time: float
    stroke: float
    v_rel: float
    v_seat: float
    v_floor: float
    a_floor: float


class Controller(ABC):
    """Base of all control laws; subclasses are frozen dataclasses."""

    kind: ClassVar[int]
    name: ClassVar[str]

    def params(self) -> tuple[float, ...]:
        return ()

    @abstractmethod
    def command(self, inputs: ControlInputs) -> tuple[float, float]:
        """Return ``(desired_force [N], current [A])``; the unused one is nan."""


@dataclass(frozen=True)
class FieldOff(Controller):
    """No field: I = 0 A."""

    kind: ClassVar[int] = CTL_FIELD_OFF
    name: ClassVar[str] = "off"

    def command(self, inputs: ControlInputs) -> tuple[float, float]:
        return math.nan, 0.0


@dataclass(frozen=True)
class ConstantCurrent(Controller):
    """Constant coil current ``current_a`` [A] (0.5 A on the test stand)."""

    current_a: float = 0.5
    kind: ClassVar[int] = CTL_CONSTANT_CURRENT
    name: ClassVar[str] = "constant"

    def __post_init__(self) -> None:
        if not self.current_a >= 0:
            raise ParameterError(f"current must be >= 0 A, got {self.current_a}")

    def params(self) -> tuple[float, ...]:
        return (self.current_a,)

    def command(self, inputs: ControlInputs) -> tuple[float, float]:
        return math.nan, self.current_a


def hook_gain(mass_kg: float, stiffness_n_per_m: float, zeta: float = 1.0) -> float:
    """Skyhook/groundhook gain ``C = 2 zeta omega_n M`` [N s/m] (Eq. 4.5)."""
    if not mass_kg > 0:
        raise ParameterError(f"mass must be positive, got {mass_kg} kg")
    if not stiffness_n_per_m > 0:
        raise ParameterError(f"stiffness must be positive, got {stiffness_n_per_m} N/m")
    if not zeta > 0:
        raise ParameterError(f"hook damping ratio must be positive, got {zeta}")
    return 2.0 * zeta * math.sqrt(stiffness_n_per_m / mass_kg) * mass_kg


@dataclass(frozen=True)
class Skyhook(Controller):
    """Skyhook (Eq. 4.4): ``F = C_sky v_s`` if ``v_s v >= 0``, else 0.

    ``v_s`` is the seat's absolute velocity and ``v`` the piston velocity.
    Build it for a seat with :meth:`for_seat` (Eq. 4.5, zeta_sky = 1).
    """

    c_sky: float
    kind: ClassVar[int] = CTL_SKYHOOK
    name: ClassVar[str] = "skyhook"

    def __post_init__(self) -> None:
        if not self.c_sky > 0:
            raise ParameterError(f"skyhook gain must be positive, got {self.c_sky} N s/m")

    @classmethod
    def for_seat(cls, mass_kg: float, stiffness_n_per_m: float, zeta: float = 1.0) -> Skyhook:
        return cls(hook_gain(mass_kg, stiffness_n_per_m, zeta))

    def params(self) -> tuple[float, ...]:
        return (self.c_sky,)

    def command(self, inputs: ControlInputs) -> tuple[float, float]:
        if inputs.v_seat * inputs.v_rel >= 0.0:
            return self.c_sky * inputs.v_seat, math.nan
        return 0.0, math.nan


@dataclass(frozen=True)
class Groundhook(Controller):
    """Groundhook (Eq. 1.4): ``F = -C_grnd v_2`` if ``-v_2 (v_1 - v_2) >= 0``, else 0.

    ``v_2`` is the floor's absolute velocity and ``v_1 - v_2`` the piston
    velocity; the sign makes the force resist the relative motion.
    """

    c_grnd: float
    kind: ClassVar[int] = CTL_GROUNDHOOK
    name: ClassVar[str] = "groundhook"

    def __post_init__(self) -> None:
        if not self.c_grnd > 0:
            raise ParameterError(f"groundhook gain must be positive, got {self.c_grnd} N s/m")

    @classmethod
    def for_seat(cls, mass_kg: float, stiffness_n_per_m: float, zeta: float = 1.0) -> Groundhook:
        return cls(hook_gain(mass_kg, stiffness_n_per_m, zeta))

    def params(self) -> tuple[float, ...]:
        return (self.c_grnd,)

    def command(self, inputs: ControlInputs) -> tuple[float, float]:
        if -inputs.v_floor * inputs.v_rel >= 0.0:
            return -self.c_grnd * inputs.v_floor, math.nan
        return 0.0, math.nan


VIBRATION_CONTROLLERS = ("off", "constant", "skyhook", "groundhook")
