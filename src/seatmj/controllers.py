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

import numpy as np

from .errors import ParameterError
from .units import G

CTL_FIELD_OFF = 0
CTL_CONSTANT_CURRENT = 1
CTL_SKYHOOK = 2
CTL_GROUNDHOOK = 3
# crash laws (Chapter 3) for the MREA; kinds >= CTL_PASSIVE act on the stroke
CTL_PASSIVE = 4
CTL_CONSTANT_YIELD = 5
CTL_VLEA = 6
CTL_VPEA = 7
CTL_CLA = 8
CTL_STROKE_TARGET = 9


@dataclass(frozen=True)
class ControlInputs:
    """What a control law may measure at one instant (SI units).

    Attributes:
        time: simulation time [s].
        stroke: piston displacement from its rest position, positive in
            extension [m] (the crash laws use compression = -stroke).
        v_rel: piston (relative) velocity [m/s].
        stroke_rate: rate of the stroke (compression) [m/s], > 0 while stroking.
        v_seat: seat absolute vertical velocity [m/s].
        v_floor: floor absolute vertical velocity [m/s].
        a_floor: floor absolute vertical acceleration [m/s^2].
    """

    time: float
    stroke: float
    v_rel: float
    stroke_rate: float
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


# --- crash laws ---------------------------------------------------------------
#
# A crash law returns a stroking *load* magnitude [N] from the compression
# ``x`` (= inputs.stroke) and its rate ``u`` (> 0 while stroking); the run
# signs it to resist the piston velocity.  ``load(...)`` is the readable
# reference of the compiled ``kernel._crash_load``.

ALPHA_VLEA = 14.5
"""VLEA load factor [g] (Eq. 3.1; 20 % spinal-injury risk, seat-physics.md 7)."""


class CrashLaw(Controller):
    """A Chapter 3 law: a stroking load from stroke, stroke rate and floor motion."""

    @abstractmethod
    def load(self, stroke: float, rate: float, a_floor: float, v_floor_down: float) -> float:
        """Desired stroking load [N] >= 0."""

    def command(self, inputs: ControlInputs) -> tuple[float, float]:
        load = self.load(inputs.stroke, inputs.stroke_rate, inputs.a_floor, -inputs.v_floor)
        return (load if inputs.v_rel >= 0 else -load), math.nan


def _positive(name: str, value: float, unit: str) -> None:
    if not value > 0:
        raise ParameterError(f"{name} must be positive, got {value} {unit}")


@dataclass(frozen=True)
class Passive(CrashLaw):
    """Unpowered MREA: only its viscous floor Cp v."""

    kind: ClassVar[int] = CTL_PASSIVE
    name: ClassVar[str] = "passive"

    def load(self, stroke, rate, a_floor, v_floor_down) -> float:
        return 0.0


@dataclass(frozen=True)
class ConstantYield(CrashLaw):
    """Constant yield force ``yield_n`` [N] on top of the viscous floor (Chapter 2 MREA)."""

    yield_n: float = 5900.0
    kind: ClassVar[int] = CTL_CONSTANT_YIELD
    name: ClassVar[str] = "constant-yield"

    def __post_init__(self) -> None:
        _positive("yield force", self.yield_n, "N")

    def params(self) -> tuple[float, ...]:
        return (self.yield_n,)

    def load(self, stroke, rate, a_floor, v_floor_down) -> float:
        return self.yield_n

    def command(self, inputs: ControlInputs) -> tuple[float, float]:
        return math.nan, self.yield_n  # sets the yield directly


@dataclass(frozen=True)
class Vlea(CrashLaw):
    """Load limiting (Eqs. 3.1, 3.2): ``F_L = alpha M g``, alpha = 14.5."""

    load_n: float
    kind: ClassVar[int] = CTL_VLEA
    name: ClassVar[str] = "vlea"

    def __post_init__(self) -> None:
        _positive("VLEA load", self.load_n, "N")

    @classmethod
    def for_mass(cls, mass_kg: float, alpha_g: float = ALPHA_VLEA) -> Vlea:
        """From the occupied seat mass (weight sensor or ``K delta_static / g``)."""
        _positive("mass", mass_kg, "kg")
        return cls(alpha_g * G * mass_kg)

    def params(self) -> tuple[float, ...]:
        return (self.load_n,)

    def load(self, stroke, rate, a_floor, v_floor_down) -> float:
        return self.load_n


VPEA_NOTCH_START_M = 0.03
"""Default stroke where the VPEA notch starts [m] (seatmj default; see Vpea)."""
VPEA_NOTCH_END_M = 0.10
"""Default stroke where the VPEA notch ends [m]."""


@dataclass(frozen=True)
class Vpea(CrashLaw):
    """Notched profile (Eqs. 3.4, 3.5): ``G_s M g`` to ``delta_n``, ``G_n M g`` to
    ``delta_h``, ``G_h M g`` beyond.  Defaults 16 / 12.5 / 16 g; the thresholds
    (30 mm, 100 mm) are seatmj's defaults: the notch spans the stroke over which
    the lumbar load peaks, as in the dissertation's Fig. 3.x profiles, which
    seat-physics.md does not restate."""

    start_n: float
    notch_n: float
    end_n: float
    notch_start_m: float = VPEA_NOTCH_START_M
    notch_end_m: float = VPEA_NOTCH_END_M
    kind: ClassVar[int] = CTL_VPEA
    name: ClassVar[str] = "vpea"

    def __post_init__(self) -> None:
        for label, v in (("start", self.start_n), ("notch", self.notch_n), ("end", self.end_n)):
            _positive(f"VPEA {label} load", v, "N")
        if not 0 <= self.notch_start_m < self.notch_end_m:
            raise ParameterError(
                f"VPEA notch must satisfy 0 <= start < end, got {self.notch_start_m}, {self.notch_end_m} m"
            )

    @classmethod
    def for_mass(cls, mass_kg: float, g_start=16.0, g_notch=12.5, g_end=16.0, **kw) -> Vpea:
        _positive("mass", mass_kg, "kg")
        w = G * mass_kg
        return cls(g_start * w, g_notch * w, g_end * w, **kw)

    def params(self) -> tuple[float, ...]:
        return (self.start_n, self.notch_n, self.end_n, self.notch_start_m, self.notch_end_m)

    def load(self, stroke, rate, a_floor, v_floor_down) -> float:
        if stroke <= self.notch_start_m:
            return self.start_n
        if stroke < self.notch_end_m:
            return self.notch_n
        return self.end_n


CLA_MIN_SPEED_M_PER_S = 1.0
"""Default CLA minimum velocity [m/s]: the force starts at Z M v_min^2 (seatmj default)."""


@dataclass(frozen=True)
class Cla(CrashLaw):
    """Crash-load adaptive (Eqs. 3.6-3.8): ``F = Z M max(u, v_min)^2``, capped at ``cap_n``."""

    gain: float  # K_CLA = Z M [N s^2/m^2]
    cap_n: float
    min_speed: float = CLA_MIN_SPEED_M_PER_S
    kind: ClassVar[int] = CTL_CLA
    name: ClassVar[str] = "cla"

    def __post_init__(self) -> None:
        _positive("CLA gain", self.gain, "N s^2/m^2")
        _positive("CLA cap", self.cap_n, "N")
        if not self.min_speed >= 0:
            raise ParameterError(f"CLA minimum velocity must be >= 0, got {self.min_speed}")

    @classmethod
    def for_mass(cls, mass_kg: float, z: float, min_speed: float = CLA_MIN_SPEED_M_PER_S) -> Cla:
        _positive("mass", mass_kg, "kg")
        _positive("CLA Z", z, "1/m")
        return cls(z * mass_kg, ALPHA_VLEA * G * mass_kg, min_speed)

    def params(self) -> tuple[float, ...]:
        return (self.gain, self.cap_n, self.min_speed)

    def load(self, stroke, rate, a_floor, v_floor_down) -> float:
        speed = max(rate, self.min_speed)
        return min(self.gain * speed * speed, self.cap_n)


@dataclass(frozen=True)
class StrokeTarget(CrashLaw):
    """Stroke-targeting law: the smallest constant deceleration that ends the relative
    motion at ``target_m`` of stroke (see ``kernel._stroke_target_load``), capped at
    ``cap_n`` (default the VLEA load, 14.5 g of the mass: the law never asks for
    more than the load limiter would).  In a run its rate input is the larger of
    the seat's stroking rate and the occupied seat's mean stroking rate, observed
    as ``du/dt = a0 - F/M`` from the floor acceleration and the absorber's own
    force."""

    mass_kg: float
    target_m: float
    cap_n: float | None = None
    kind: ClassVar[int] = CTL_STROKE_TARGET
    name: ClassVar[str] = "stroke-target"

    def __post_init__(self) -> None:
        _positive("mass", self.mass_kg, "kg")
        _positive("target stroke", self.target_m, "m")

    @property
    def cap(self) -> float:
        return self.cap_n if self.cap_n is not None else ALPHA_VLEA * G * self.mass_kg

    def params(self) -> tuple[float, ...]:
        return (self.mass_kg, self.target_m, self.cap)

    def load(self, stroke, rate, a_floor, v_floor_down, slope: float = 0.0) -> float:
        """The law of ``kernel._stroke_target_load``; ``rate`` is the occupied seat's
        mean stroking rate and ``slope`` the floor deceleration's rate [m/s^3]."""
        from scipy.optimize import brentq

        remaining = max(self.target_m - stroke, 1e-9)
        u0, a_f, v_f = max(rate, 0.0), max(a_floor, 0.0), max(v_floor_down, 0.0)

        def phase(u, x, b, c, duration):
            # rate u + b t + c t^2 over `duration`: stop at its first zero
            roots = [r.real for r in np.roots([c, b, u]) if abs(r.imag) < 1e-12 and r.real > 0]
            t_stop = min(roots) if roots else -1.0
            if 0.0 <= t_stop <= duration:
                return True, 0.0, x + u * t_stop + b * t_stop**2 / 2 + c * t_stop**3 / 3
            t = duration
            return False, u + b * t + c * t * t, x + u * t + b * t * t / 2 + c * t**3 / 3

        def overshoot(decel: float) -> float:
            u, x = u0, 0.0
            if a_f > 0.0 and v_f > 0.0:
                if slope > 0.0:
                    a_p = math.sqrt(slope * v_f + 0.5 * a_f * a_f)
                    stopped, u, x = phase(u, x, a_f - decel, 0.5 * slope, (a_p - a_f) / slope)
                    if stopped:
                        return x
                    stopped, u, x = phase(u, x, a_p - decel, -0.5 * slope, a_p / slope)
                else:
                    fall = 2.0 * v_f / a_f
                    stopped, u, x = phase(u, x, a_f - decel, -0.5 * a_f / fall, fall)
                if stopped:
                    return x
            return x + (u * u / (2.0 * decel) if u > 0.0 else 0.0)

        if overshoot(1e-9) <= remaining:
            return 0.0
        if overshoot(2e4) > remaining:  # beyond ~2000 g: the kernel's bracket top
            return min(self.mass_kg * 2e4, self.cap)
        decel = brentq(lambda d: overshoot(d) - remaining, 1e-9, 2e4, xtol=1e-10, rtol=1e-12)
        return min(self.mass_kg * decel, self.cap)


CRASH_CONTROLLERS = ("passive", "constant-yield", "vlea", "vpea", "cla", "stroke-target")
