"""Floor excitation signals: pure functions of time, written like ``scipy.signal.chirp``.

All return the floor's *upward* acceleration ``a0(t)`` in m/s^2 (or its
velocity in m/s).  The run imposes ``a0`` exactly through the floor frame (see
:mod:`seatmj.kernel`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numba import carray, njit

from .errors import ParameterError
from .io import read_table_csv
from .kernel.block import FIELDS, LAYOUT_KEY, Slot, register_layout_reader
from .kernel.intrinsics import as_f64_ptr
from .published import ROTOR_1P_HZ, ROTOR_4P_HZ, ROTOR_8P_HZ
from .units import G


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


# --- crash pulses -----------------------------------------------------------

EXC_TRIANGLE = 3
EXC_TABLE = 4


def triangular_pulse_acceleration(t, peak: float, duration: float, t_start: float = 0.0):
    """Symmetric triangular floor deceleration pulse (the floor's upward acceleration).

    ``a0(t) = peak * (1 - |2 (t - t_start) / T - 1|)`` for ``t_start <= t <= t_start + T``,
    else 0.  [m/s^2]; the velocity change is ``peak * T / 2``.
    """
    tau = (np.asarray(t, dtype=float) - t_start) / duration
    return np.where((tau >= 0) & (tau <= 1), peak * (1.0 - np.abs(2.0 * tau - 1.0)), 0.0)


def triangular_pulse_velocity(
    t, peak: float, duration: float, sink_rate: float, t_start: float = 0.0
):
    """Floor velocity under :func:`triangular_pulse_acceleration` from ``-sink_rate`` [m/s].

    ``v0 = -V + peak T (tau^2)`` for ``tau <= 1/2`` and
    ``v0 = -V + peak T (1/2 - (1 - tau)^2)`` for ``1/2 < tau <= 1`` (``tau = (t - t0)/T``).
    """
    tau = np.clip((np.asarray(t, dtype=float) - t_start) / duration, 0.0, 1.0)
    rise = peak * duration * tau**2
    fall = peak * duration * (0.5 - (1.0 - tau) ** 2)
    return -sink_rate + np.where(tau <= 0.5, rise, fall)


@dataclass(frozen=True)
class TriangularPulse:
    """Triangular crash pulse: the floor, sinking at ``sink_rate`` [m/s], is stopped
    by a symmetric triangle of peak ``peak`` [m/s^2]; duration ``T = 2 V / peak``."""

    sink_rate: float
    peak: float
    kind = EXC_TRIANGLE

    def __post_init__(self) -> None:
        if not self.sink_rate > 0:
            raise ParameterError(f"sink rate must be positive, got {self.sink_rate} m/s")
        if not self.peak > 0:
            raise ParameterError(f"pulse peak must be positive, got {self.peak} m/s^2")

    @property
    def duration(self) -> float:
        return 2.0 * self.sink_rate / self.peak

    @property
    def end_time(self) -> float:
        return self.duration

    def params(self) -> tuple[float, ...]:
        return (self.peak, self.duration, 0.0, self.sink_rate)

    def acceleration(self, t):
        return triangular_pulse_acceleration(t, self.peak, self.duration)

    def velocity(self, t):
        return triangular_pulse_velocity(t, self.peak, self.duration, self.sink_rate)

    def initial_velocity(self) -> float:
        return -self.sink_rate


class TabulatedPulse:
    """A measured or designed floor acceleration ``accel`` [m/s^2] at times ``time`` [s].

    Resampled once, linearly, onto a uniform grid of step ``dt`` (the model's
    timestep or finer) so the compiled callback interpolates in O(1).  The
    floor starts at ``-sink_rate`` with ``sink_rate = integral(a0 dt)`` (it ends
    at rest) and the run's time starts at the table's first time.
    """

    kind = EXC_TABLE

    def __init__(self, time, accel, dt: float) -> None:
        time = np.asarray(time, dtype=float)
        accel = np.asarray(accel, dtype=float)
        if time.ndim != 1 or time.shape != accel.shape or time.size < 2:
            raise ParameterError("a pulse table needs at least two (time, accel) rows")
        if not np.all(np.isfinite(time)) or not np.all(np.isfinite(accel)):
            raise ParameterError("the pulse table has non-finite values")
        if np.any(np.diff(time) <= 0):
            raise ParameterError("pulse times must increase strictly")
        if not dt > 0:
            raise ParameterError(f"resampling step must be positive, got {dt}")
        self.t0 = float(time[0])
        n = int(np.ceil((time[-1] - time[0]) / dt)) + 1
        grid = self.t0 + dt * np.arange(n)
        a = np.interp(grid, time, accel, right=0.0)
        v = np.concatenate([[0.0], np.cumsum(0.5 * dt * (a[1:] + a[:-1]))])
        self.sink_rate = float(v[-1])
        if not self.sink_rate > 0:
            raise ParameterError(
                "the pulse's velocity change must be positive (floor stopped upward)"
            )
        self.dt = float(dt)
        self.table = np.ascontiguousarray(np.column_stack([a, v - self.sink_rate]))
        self.end_time = float(time[-1])
        self.peak = float(accel.max())
        self._time, self._accel = time, accel

    def params(self) -> tuple[float, ...]:
        return (float(self.table.ctypes.data), float(self.table.shape[0]), self.t0, self.dt)

    def acceleration(self, t):
        t = np.asarray(t, dtype=float)
        grid = self.t0 + self.dt * np.arange(self.table.shape[0])
        return np.interp(t, grid, self.table[:, 0], left=0.0, right=0.0)

    def velocity(self, t):
        grid = self.t0 + self.dt * np.arange(self.table.shape[0])
        return np.interp(
            np.asarray(t, dtype=float), grid, self.table[:, 1], left=-self.sink_rate, right=0.0
        )

    def initial_velocity(self) -> float:
        return -self.sink_rate


# --- cockpit vibration: rotor harmonics plus band-limited random -------------


def _harmonic_arrays(t, frequencies_hz, amplitudes, phases_rad):
    """``t``, ``f_i``, ``A_i`` and ``phi_i`` (default 0) as float arrays."""
    f = np.atleast_1d(np.asarray(frequencies_hz, dtype=float))
    a = np.atleast_1d(np.asarray(amplitudes, dtype=float))
    p = np.zeros_like(f) if phases_rad is None else np.atleast_1d(np.asarray(phases_rad, float))
    return np.asarray(t, dtype=float), f, a, p


def harmonics_acceleration(t, frequencies_hz, amplitudes, phases_rad=None):
    """Sum of floor-acceleration harmonics.

    ``a0(t) = sum_i A_i sin(2 pi f_i t + phi_i)``

    Args:
        t: time [s].
        frequencies_hz: ``f_i`` [Hz].
        amplitudes: peak amplitudes ``A_i`` [m/s^2].
        phases_rad: ``phi_i`` [rad] (default 0).

    Returns:
        floor acceleration [m/s^2].
    """
    t, f, a, p = _harmonic_arrays(t, frequencies_hz, amplitudes, phases_rad)
    out = np.zeros_like(t)
    for fi, ai, pi in zip(f, a, p, strict=True):
        out = out + ai * np.sin(2.0 * np.pi * fi * t + pi)
    return out


def harmonics_velocity(t, frequencies_hz, amplitudes, phases_rad=None):
    """Zero-mean floor velocity of :func:`harmonics_acceleration` [m/s].

    ``v0(t) = -sum_i A_i / (2 pi f_i) cos(2 pi f_i t + phi_i)``; ``d v0/dt = a0``.
    """
    t, f, a, p = _harmonic_arrays(t, frequencies_hz, amplitudes, phases_rad)
    out = np.zeros_like(t)
    for fi, ai, pi in zip(f, a, p, strict=True):
        w = 2.0 * np.pi * fi
        out = out - ai / w * np.cos(w * t + pi)
    return out


def random_from_psd(n: int, dt: float, frequency_hz, psd, seed: int):
    """Stationary random floor acceleration and velocity with a one-sided PSD.

    Random-phase spectral synthesis on the DFT grid of ``n`` samples
    (``df = 1/(n dt)``): bin ``k`` at ``f_k = k df`` gets the amplitude
    ``sqrt(2 G(f_k) df)`` and a phase uniform in ``[0, 2 pi)`` drawn from
    ``numpy.random.default_rng(seed)``, so

    ``a0(t) = sum_k sqrt(2 G(f_k) df) cos(2 pi f_k t + phi_k)``   [m/s^2]
    ``v0(t) = sum_k sqrt(2 G(f_k) df) / (2 pi f_k) sin(2 pi f_k t + phi_k)``   [m/s]

    with ``G`` linearly interpolated from (``frequency_hz`` [Hz], ``psd``
    [(m/s^2)^2/Hz]) and zero outside.  The signal is periodic over ``n dt``, its
    mean square is ``sum_k G(f_k) df`` (the PSD's integral) and its PSD is ``G``
    at every bin.  Same ``seed``, bit-identical output.

    Returns:
        (acceleration, velocity) at ``t = i dt``, ``i = 0..n-1``.
    """
    if n < 4:
        raise ParameterError(f"a random signal needs at least 4 samples, got {n}")
    fk = np.fft.rfftfreq(n, dt)
    df = 1.0 / (n * dt)
    g = np.interp(fk, np.asarray(frequency_hz, float), np.asarray(psd, float), left=0, right=0)
    g[0] = 0.0  # no mean
    if n % 2 == 0:
        g[-1] = 0.0  # the Nyquist bin has no phase freedom
    rng = np.random.default_rng(seed)
    phase = rng.uniform(0.0, 2.0 * np.pi, fk.size)
    amp = np.sqrt(2.0 * g * df)
    spec = 0.5 * n * amp * np.exp(1j * phase)  # irfft(spec)[i] = sum amp cos(2 pi f t + phase)
    accel = np.fft.irfft(spec, n)
    with np.errstate(divide="ignore", invalid="ignore"):
        vspec = np.where(fk > 0, spec / (2j * np.pi * np.where(fk > 0, fk, 1.0)), 0.0)
    vel = np.fft.irfft(vspec, n)
    return accel, vel


def read_psd_csv(path) -> tuple[np.ndarray, np.ndarray]:
    """A floor PSD file: CSV with the header ``frequency_hz,psd_g2_per_hz``.

    Returns (frequency [Hz], PSD [g^2/Hz]) as given; clear errors for a file
    that is missing, malformed, non-finite, negative or not strictly sorted.
    """
    data = read_table_csv(Path(path), ("frequency_hz", "psd_g2_per_hz"), "PSD file", min_rows=2)
    f, g = data[:, 0], data[:, 1]
    if not (np.all(np.isfinite(f)) and np.all(np.isfinite(g))):
        raise ParameterError(f"PSD file {path} has non-finite values")
    if np.any(np.diff(f) <= 0):
        raise ParameterError(f"PSD file {path}: frequencies must increase strictly (unsorted)")
    if f[0] < 0:
        raise ParameterError(f"PSD file {path}: frequencies must be >= 0 Hz")
    if np.any(g < 0):
        raise ParameterError(f"PSD file {path}: the PSD must be >= 0 g^2/Hz")
    return f, g


@dataclass(frozen=True)
class Harmonic:
    """One floor harmonic: ``amplitude_m_s2`` peak [m/s^2] at ``frequency_hz`` [Hz],
    phase ``phase_rad`` [rad] (``a0 = A sin(2 pi f t + phi)``)."""

    frequency_hz: float
    amplitude_m_s2: float
    phase_rad: float = 0.0

    def __post_init__(self) -> None:
        if not (math.isfinite(self.frequency_hz) and self.frequency_hz > 0):
            raise ParameterError(f"harmonic frequency must be positive, got {self.frequency_hz} Hz")
        if not (math.isfinite(self.amplitude_m_s2) and self.amplitude_m_s2 > 0):
            raise ParameterError(
                f"harmonic amplitude must be positive, got {self.amplitude_m_s2} m/s^2"
            )


@dataclass(frozen=True)
class CockpitSpectrum:
    """A cockpit floor vibration: harmonics plus stationary random vibration.

    Attributes:
        harmonics: the discrete components (e.g. rotor blade-passage harmonics).
        psd_frequency_hz, psd_m2_s4_per_hz: one-sided PSD of the random part,
            linearly interpolated and zero outside [Hz], [(m/s^2)^2/Hz]; empty: none.
        seed: seed of the random phases.
        name: label for the run's configuration.
    """

    harmonics: tuple[Harmonic, ...] = ()
    psd_frequency_hz: tuple[float, ...] = ()
    psd_m2_s4_per_hz: tuple[float, ...] = ()
    seed: int = 0
    name: str = "custom"

    def __post_init__(self) -> None:
        f = np.asarray(self.psd_frequency_hz, float)
        g = np.asarray(self.psd_m2_s4_per_hz, float)
        if f.shape != g.shape:
            raise ParameterError("the PSD needs one value per frequency")
        if f.size == 1:
            raise ParameterError("a PSD needs at least two frequencies")
        if f.size:
            if not (np.all(np.isfinite(f)) and np.all(np.isfinite(g))):
                raise ParameterError("the PSD has non-finite values")
            if np.any(np.diff(f) <= 0):
                raise ParameterError("PSD frequencies must increase strictly")
            if np.any(g < 0):
                raise ParameterError("the PSD must be >= 0")
        if not self.harmonics and not (g.size and np.any(g > 0)):
            raise ParameterError("the cockpit vibration has neither harmonics nor a random part")
        if not (isinstance(self.seed, (int, np.integer)) and self.seed >= 0):
            raise ParameterError(f"the seed must be a non-negative integer, got {self.seed}")

    @classmethod
    def flat_band(
        cls, psd_m2_s4_per_hz: float, band_hz: tuple[float, float], **kw
    ) -> CockpitSpectrum:
        """Flat PSD ``psd`` [(m/s^2)^2/Hz] over ``band_hz`` = (F1, F2) [Hz] (plus ``kw``)."""
        f1, f2 = band_hz
        if not psd_m2_s4_per_hz > 0:
            raise ParameterError(f"the random PSD must be positive, got {psd_m2_s4_per_hz}")
        if not (f1 >= 0 and f2 > f1):
            raise ParameterError(f"the random band needs 0 <= F1 < F2, got {f1}:{f2} Hz")
        eps = 1e-9 * f2  # vertical band edges for the linear interpolation
        f = (max(f1 - eps, 0.0), f1, f2, f2 + eps) if f1 > 0 else (f1, f2, f2 + eps)
        g0 = psd_m2_s4_per_hz
        g = (0.0, g0, g0, 0.0) if f1 > 0 else (g0, g0, 0.0)
        return cls(psd_frequency_hz=f, psd_m2_s4_per_hz=g, **kw)

    @property
    def max_frequency_hz(self) -> float:
        fh = max((h.frequency_hz for h in self.harmonics), default=0.0)
        g = np.asarray(self.psd_m2_s4_per_hz, float)
        fp = float(np.asarray(self.psd_frequency_hz)[g > 0].max()) if np.any(g > 0) else 0.0
        return max(fh, fp)

    def psd(self, frequency_hz) -> np.ndarray:
        """The random part's one-sided PSD at ``frequency_hz`` [(m/s^2)^2/Hz]."""
        if not self.psd_frequency_hz:
            return np.zeros_like(np.asarray(frequency_hz, float))
        return np.interp(
            frequency_hz, self.psd_frequency_hz, self.psd_m2_s4_per_hz, left=0.0, right=0.0
        )

    def describe(self) -> dict:
        """Every number of the excitation, for the run's configuration (SI)."""
        return {
            "name": self.name,
            "harmonics": [
                {
                    "frequency_hz": h.frequency_hz,
                    "amplitude_m_s2": h.amplitude_m_s2,
                    "phase_rad": h.phase_rad,
                }
                for h in self.harmonics
            ],
            "psd_frequency_hz": list(self.psd_frequency_hz),
            "psd_m2_s4_per_hz": list(self.psd_m2_s4_per_hz),
            "seed": int(self.seed),
        }

    def sample(self, duration_s: float, dt: float) -> SampledFloor:
        """The floor motion over ``[-dt, duration_s + dt]`` on the grid ``dt`` [s], for the kernel.

        Refuses a component at or above the Nyquist frequency ``1/(2 dt)``.
        """
        if not (duration_s > 0 and dt > 0):
            raise ParameterError("duration and time step must be positive")
        nyquist = 0.5 / dt
        if self.max_frequency_hz >= nyquist:
            raise ParameterError(
                f"excitation content up to {self.max_frequency_hz:g} Hz is at or above the "
                f"Nyquist frequency {nyquist:g} Hz of the {dt:g} s time step"
            )
        n = math.ceil(duration_s / dt) + 3
        t = dt * (np.arange(n) - 1.0)  # one lead sample before t = 0 (see SampledFloor)
        a = np.zeros(n)
        v = np.zeros(n)
        if self.harmonics:
            fh = [h.frequency_hz for h in self.harmonics]
            ah = [h.amplitude_m_s2 for h in self.harmonics]
            ph = [h.phase_rad for h in self.harmonics]
            a += harmonics_acceleration(t, fh, ah, ph)
            v += harmonics_velocity(t, fh, ah, ph)
        if self.psd_frequency_hz:
            ar, vr = random_from_psd(
                n, dt, self.psd_frequency_hz, self.psd_m2_s4_per_hz, int(self.seed)
            )
            a += ar
            v += vr
        return SampledFloor(a, v, dt, start_s=-dt)


class SampledFloor:
    """A floor motion given as samples ``accel`` [m/s^2] and ``vel`` [m/s] at ``t = i dt``.

    The kernel's table excitation (``EXC_TABLE``, the one the crash pulse files
    use): the callback interpolates the two columns linearly at the step
    times, which fall on the samples when ``dt`` is the model's time step.
    After the last sample the floor is at rest.  The run starts at ``t = 0``;
    the first sample is at ``start_s`` (<= 0).  The kernel's table returns
    zero acceleration at or before the table's first time (right for a crash
    pulse that starts from rest), so :meth:`CockpitSpectrum.sample` starts
    the table one step early: the floor's value at ``t = 0`` is then imposed.
    """

    kind = EXC_TABLE
    t0 = 0.0

    def __init__(self, accel, vel, dt: float, start_s: float = 0.0) -> None:
        accel = np.asarray(accel, dtype=float)
        vel = np.asarray(vel, dtype=float)
        if accel.ndim != 1 or accel.shape != vel.shape or accel.size < 2:
            raise ParameterError("a sampled floor needs at least two (accel, vel) samples")
        if not (np.all(np.isfinite(accel)) and np.all(np.isfinite(vel))):
            raise ParameterError("the sampled floor has non-finite values")
        if not dt > 0:
            raise ParameterError(f"sample step must be positive, got {dt}")
        if not start_s <= 0:
            raise ParameterError(f"the samples must start at or before t = 0, got {start_s} s")
        self.dt = float(dt)
        self.start_s = float(start_s)
        self.table = np.ascontiguousarray(np.column_stack([accel, vel]))

    @property
    def time_s(self) -> np.ndarray:
        """Times of the samples [s]."""
        return self.start_s + self.dt * np.arange(self.table.shape[0])

    def params(self) -> tuple[float, ...]:
        return (float(self.table.ctypes.data), float(self.table.shape[0]), self.start_s, self.dt)

    def acceleration(self, t):
        return np.interp(np.asarray(t, float), self.time_s, self.table[:, 0], left=0, right=0)

    def velocity(self, t):
        return np.interp(np.asarray(t, float), self.time_s, self.table[:, 1])

    def initial_velocity(self) -> float:
        return float(self.velocity(0.0))


COCKPIT_PRESETS_DOC = """\
``sh60-illustrative`` (ILLUSTRATIVE, not measured SH-60 data): vertical floor
harmonics at the main rotor's 1P = 4.3 Hz (0.02 g peak), 4P = 17.2 Hz (0.15 g
peak, the dominant blade-passage component) and 8P = 34.4 Hz (0.04 g peak),
all in phase at t = 0, plus flat band-limited random vibration of
2e-5 g^2/Hz from 1 to 80 Hz (0.040 g r.m.s.); g = 9.81 m/s^2."""


def cockpit_preset(name: str, seed: int = 0) -> CockpitSpectrum:
    """A named cockpit vibration (see :data:`COCKPIT_PRESETS_DOC` for every number)."""
    if name != "sh60-illustrative":
        raise ParameterError(f"unknown cockpit preset {name!r}; choose sh60-illustrative")
    # rotor harmonics (docs/physics.md 4: 1P 4.3 Hz, 4 blades): ILLUSTRATIVE amplitudes
    harmonics = (
        Harmonic(ROTOR_1P_HZ, 0.02 * G),
        Harmonic(ROTOR_4P_HZ, 0.15 * G),
        Harmonic(ROTOR_8P_HZ, 0.04 * G),
    )
    return CockpitSpectrum.flat_band(
        2e-5 * G * G, (1.0, 80.0), harmonics=harmonics, seed=seed, name=name
    )


# --- other pulse shapes (sampled into tables) -----------------------------------

TRAPEZOID_RISE_FRACTION = 0.25
"""Rise (and fall) time of :class:`TrapezoidalPulse` as a fraction of its duration."""


def half_sine_pulse_acceleration(t, peak: float, duration: float, t_start: float = 0.0):
    """Half-sine floor deceleration pulse.

    ``a0(t) = peak sin(pi (t - t_start) / T)`` for ``t_start <= t <= t_start + T``,
    else 0.  [m/s^2]; the velocity change is ``2 peak T / pi``.
    """
    tau = (np.asarray(t, dtype=float) - t_start) / duration
    return np.where((tau >= 0) & (tau <= 1), peak * np.sin(np.pi * np.clip(tau, 0, 1)), 0.0)


def trapezoidal_pulse_acceleration(
    t, peak: float, duration: float, rise: float, t_start: float = 0.0
):
    """Symmetric trapezoidal floor deceleration pulse.

    ``a0 = peak s / r`` for ``s = t - t_start < r``, ``peak`` up to ``T - r``, then
    ``peak (T - s) / r`` down to zero at ``T``; 0 outside.  [m/s^2]; ``r`` the rise
    (and fall) time [s], ``r <= T / 2``; the velocity change is ``peak (T - r)``.
    """
    s = np.asarray(t, dtype=float) - t_start
    a = peak * np.clip(np.minimum(s, duration - s) / rise, 0.0, 1.0)
    return np.where((s >= 0) & (s <= duration), a, 0.0)


class HalfSinePulse(TabulatedPulse):
    """Half-sine crash pulse that stops the floor's ``sink_rate`` [m/s] with peak
    ``peak`` [m/s^2]: duration ``T = pi V / (2 peak)``; sampled every ``dt`` [s]."""

    shape = "half-sine"

    def __init__(self, sink_rate: float, peak: float, dt: float) -> None:
        _check_pulse(sink_rate, peak)
        self.duration = math.pi * sink_rate / (2.0 * peak)
        n = int(np.ceil(self.duration / dt)) + 1
        grid = dt * np.arange(n)
        super().__init__(grid, half_sine_pulse_acceleration(grid, peak, self.duration), dt)
        self.peak = float(peak)


class TrapezoidalPulse(TabulatedPulse):
    """Symmetric trapezoidal crash pulse that stops ``sink_rate`` [m/s] at plateau
    ``peak`` [m/s^2], rising and falling over ``rise_fraction`` of its duration:
    ``T = V / (peak (1 - rise_fraction))``; sampled every ``dt`` [s]."""

    shape = "trapezoid"

    def __init__(
        self,
        sink_rate: float,
        peak: float,
        dt: float,
        rise_fraction: float = TRAPEZOID_RISE_FRACTION,
    ) -> None:
        _check_pulse(sink_rate, peak)
        if not 0 < rise_fraction <= 0.5:
            raise ParameterError(
                f"trapezoid rise fraction must be in (0, 0.5], got {rise_fraction}"
            )
        self.duration = sink_rate / (peak * (1.0 - rise_fraction))
        self.rise = rise_fraction * self.duration
        n = int(np.ceil(self.duration / dt)) + 1
        grid = dt * np.arange(n)
        a = trapezoidal_pulse_acceleration(grid, peak, self.duration, self.rise)
        super().__init__(grid, a, dt)
        self.peak = float(peak)


def _check_pulse(sink_rate: float, peak: float) -> None:
    if not sink_rate > 0:
        raise ParameterError(f"sink rate must be positive, got {sink_rate} m/s")
    if not peak > 0:
        raise ParameterError(f"pulse peak must be positive, got {peak} m/s^2")


# --- the kernel's excitation fields and its compiled floor motion ------------------

EXC_NPARAM = dict(FIELDS)["EXC_P"]
"""Most parameters an excitation may have in the kernel."""


def block_fields(excitation) -> dict[int, float]:
    """The kernel's excitation fields: kind, parameters, initial floor velocity [m/s]."""
    p = excitation.params()
    if len(p) > EXC_NPARAM:
        raise ParameterError(f"excitation has {len(p)} parameters; the kernel holds {EXC_NPARAM}")
    fields = {Slot.EXC_KIND: excitation.kind}
    fields.update({Slot.EXC_P + i: v for i, v in enumerate(p)})
    v0 = excitation.initial_velocity() if excitation.kind != EXC_NONE else 0.0
    fields[Slot.S_VFLOOR] = v0
    return fields


@njit(cache=True, error_model="numpy")
def floor_motion(ud, t):
    """Floor acceleration [m/s^2] and velocity [m/s] at ``t`` [s] of the run's excitation
    (its kind and parameters in ``ud``; the log sweep's velocity integrated by
    :func:`advance_floor_velocity`)."""
    kind = int(ud[Slot.EXC_KIND])
    if kind == EXC_SINE:
        amp, f = ud[Slot.EXC_P], ud[Slot.EXC_P + 1]
        w = 2.0 * math.pi * f
        return amp * math.sin(w * t), -amp / w * math.cos(w * t)
    if kind == EXC_LOG_SWEEP:
        return log_sweep_accel(ud, t), ud[Slot.S_VFLOOR]
    if kind == EXC_TRIANGLE:
        peak, duration, t_start, sink = (
            ud[Slot.EXC_P],
            ud[Slot.EXC_P + 1],
            ud[Slot.EXC_P + 2],
            ud[Slot.EXC_P + 3],
        )
        tau = (t - t_start) / duration
        if tau <= 0.0:
            return 0.0, -sink
        if tau >= 1.0:
            return 0.0, -sink + 0.5 * peak * duration
        a = peak * (1.0 - abs(2.0 * tau - 1.0))
        if tau <= 0.5:
            return a, -sink + peak * duration * tau * tau
        return a, -sink + peak * duration * (0.5 - (1.0 - tau) * (1.0 - tau))
    if kind == EXC_TABLE:
        n = int(ud[Slot.EXC_P + 1])
        table = carray(as_f64_ptr(np.int64(ud[Slot.EXC_P])), (2 * n,))
        x = (t - ud[Slot.EXC_P + 2]) / ud[Slot.EXC_P + 3]
        # as TabulatedPulse.acceleration (np.interp): the table's own values at its ends
        if x < 0.0:
            return 0.0, table[1]
        if x > n - 1:
            return 0.0, table[2 * n - 1]
        i = min(int(x), n - 2)
        w = x - i
        return (
            (1.0 - w) * table[2 * i] + w * table[2 * i + 2],
            (1.0 - w) * table[2 * i + 1] + w * table[2 * i + 3],
        )
    return 0.0, 0.0


@njit(cache=True, error_model="numpy")
def log_sweep_accel(ud, t):
    amp, f0, t1, k = ud[Slot.EXC_P], ud[Slot.EXC_P + 1], ud[Slot.EXC_P + 3], ud[Slot.EXC_P + 4]
    if k == 0.0:
        return amp * math.sin(2.0 * math.pi * f0 * t)
    return amp * math.sin(2.0 * math.pi * f0 * t1 / k * (math.exp(k * t / t1) - 1.0))


@njit(cache=True, error_model="numpy")
def advance_floor_velocity(ud, t, a0, v0):
    """Floor velocity of integrated excitations: trapezoid to the next step."""
    if int(ud[Slot.EXC_KIND]) == EXC_LOG_SWEEP:
        dt = ud[Slot.DT]
        ud[Slot.S_VFLOOR] = v0 + 0.5 * dt * (a0 + log_sweep_accel(ud, t + dt))


@njit(cache=True)
def _layout_key():
    return LAYOUT_KEY


register_layout_reader(globals(), _layout_key)
