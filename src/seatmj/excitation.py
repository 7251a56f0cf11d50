"""Floor excitation signals: pure functions of time, written like ``scipy.signal.chirp``.

All return the floor's *upward* acceleration ``a0(t)`` in m/s^2 (or its
velocity in m/s).  The run imposes ``a0`` exactly through the floor frame (see
:mod:`seatmj.kernel`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .errors import ParameterError


def sine_acceleration(t, amplitude: float, frequency: float):
    """Constant-amplitude sine floor acceleration.

    ``a0(t) = A sin(2 pi f t)``

    Args:
        t: time [s] (scalar or array).
        amplitude: acceleration amplitude ``A`` [m/s^2].
        frequency: drive frequency ``f`` [Hz].

    Returns:
        floor acceleration [m/s^2].
    """
    return amplitude * np.sin(2.0 * np.pi * frequency * np.asarray(t, dtype=float))


def sine_velocity(t, amplitude: float, frequency: float):
    """Zero-mean floor velocity of :func:`sine_acceleration`.

    ``v0(t) = -A / (2 pi f) cos(2 pi f t)``  [m/s]; ``d v0/dt = a0`` exactly.
    """
    w = 2.0 * np.pi * frequency
    return -amplitude / w * np.cos(w * np.asarray(t, dtype=float))


def log_sweep_phase(t, f0: float, f1: float, t1: float):
    """Phase of a logarithmic sweep from ``f0`` at t=0 to ``f1`` at ``t1`` [rad].

    ``phi(t) = 2 pi f0 t1 / ln(f1/f0) * ((f1/f0)^(t/t1) - 1)``, the phase of
    ``scipy.signal.chirp(..., method='logarithmic')``; its derivative over
    2 pi is the instantaneous frequency ``f(t) = f0 (f1/f0)^(t/t1)`` [Hz].
    """
    t = np.asarray(t, dtype=float)
    if f0 == f1:
        return 2.0 * np.pi * f0 * t
    k = math.log(f1 / f0)
    return 2.0 * np.pi * f0 * t1 / k * (np.exp(k * t / t1) - 1.0)


def log_sweep_frequency(t, f0: float, f1: float, t1: float):
    """Instantaneous frequency ``f(t) = f0 (f1/f0)^(t/t1)`` of the log sweep [Hz]."""
    return f0 * (f1 / f0) ** (np.asarray(t, dtype=float) / t1)


def log_sweep_acceleration(t, amplitude: float, f0: float, f1: float, t1: float):
    """Constant-amplitude logarithmic sine sweep of floor acceleration.

    ``a0(t) = A sin(phi(t))`` with ``phi`` from :func:`log_sweep_phase`.

    Args:
        t: time [s].
        amplitude: acceleration amplitude ``A`` [m/s^2].
        f0, f1: start and end frequency [Hz].
        t1: time at which the sweep reaches ``f1`` [s].
    """
    return amplitude * np.sin(log_sweep_phase(t, f0, f1, t1))


# --- excitation objects: parameters the kernel encodes ---------------------

EXC_NONE = 0
EXC_SINE = 1
EXC_LOG_SWEEP = 2


@dataclass(frozen=True)
class NoExcitation:
    """Floor at rest (static equilibrium, free response)."""

    kind = EXC_NONE

    def params(self) -> tuple[float, ...]:
        return ()

    def acceleration(self, t):
        return np.zeros_like(np.asarray(t, dtype=float))

    def initial_velocity(self) -> float:
        return 0.0


@dataclass(frozen=True)
class Sine:
    """Sine floor acceleration of amplitude ``amplitude`` [m/s^2] at ``frequency`` [Hz]."""

    amplitude: float
    frequency: float
    kind = EXC_SINE

    def __post_init__(self) -> None:
        if not self.amplitude > 0:
            raise ParameterError(f"excitation amplitude must be positive, got {self.amplitude}")
        if not self.frequency > 0:
            raise ParameterError(f"excitation frequency must be positive, got {self.frequency}")

    def params(self) -> tuple[float, ...]:
        return (self.amplitude, self.frequency)

    def acceleration(self, t):
        return sine_acceleration(t, self.amplitude, self.frequency)

    def initial_velocity(self) -> float:
        return float(sine_velocity(0.0, self.amplitude, self.frequency))


@dataclass(frozen=True)
class LogSweep:
    """Log sine sweep of amplitude [m/s^2] from ``f0`` to ``f1`` [Hz] in ``t1`` [s].

    The floor velocity starts at ``-A/(2 pi f0)`` (the zero-mean value of a
    sine at ``f0``) and is integrated from the acceleration while stepping.
    """

    amplitude: float
    f0: float
    f1: float
    t1: float
    kind = EXC_LOG_SWEEP

    def __post_init__(self) -> None:
        if not self.amplitude > 0:
            raise ParameterError(f"sweep amplitude must be positive, got {self.amplitude}")
        if not (self.f0 > 0 and self.f1 > 0):
            raise ParameterError(f"sweep frequencies must be positive, got {self.f0}, {self.f1}")
        if not self.t1 > 0:
            raise ParameterError(f"sweep duration must be positive, got {self.t1}")

    def params(self) -> tuple[float, ...]:
        k = 0.0 if self.f0 == self.f1 else math.log(self.f1 / self.f0)
        return (self.amplitude, self.f0, self.f1, self.t1, k)

    def acceleration(self, t):
        return log_sweep_acceleration(t, self.amplitude, self.f0, self.f1, self.t1)

    def initial_velocity(self) -> float:
        return -self.amplitude / (2.0 * math.pi * self.f0)
