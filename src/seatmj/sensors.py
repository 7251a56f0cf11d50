"""What a real seat controller measures: accelerometers, a stroke sensor, a sampled
controller and a current amplifier (``--sensors ideal|realistic``).

With ``ideal`` sensors (the default, so published comparisons hold) a control law
reads the model's true stroke and velocities at every integration step and the
current it asks for reaches the coil at once.  With ``realistic`` sensors the
compiled kernel (:func:`estimate`, below) runs the law as a sampled
controller:

* **sample and hold** at ``sample_rate_hz`` (1 kHz): the law and its estimators
  run once per sample period ``T``; the demand is held in between;
* **accelerometers** (seat and floor) read the mean acceleration over the
  period (the integrating front end of a sampled sensor) plus a constant bias
  and white noise of density ``rho``, so ``sigma = rho sqrt(f_s / 2)`` per sample;
* **absolute velocities** (seat, floor) come from the accelerometer through
  ``H(s) = s / (s + w_c)^2``: a first-order high-pass at ``w_c`` followed by a
  leaky integrator at the same corner.  A plain leaky integrator ``1/(s + w_c)``
  would turn the bias ``b`` into a constant velocity error ``b / w_c`` (78 mm/s
  for 25 mg at 0.5 Hz, larger than the 4P piston velocity); this one passes no
  DC.  Its phase lead ``2 atan(w_c / w)`` is 13 deg at 1P (4.3 Hz) and 3.3 deg
  at 4P (17.2 Hz) with the 0.5 Hz corner;
* **relative velocity** (stroke rate) is the stroke sensor's sample, with
  noise, differenced over the period and low-passed (first order) at
  ``lp_corner_hz``;
* **current amplifier**: the current the law asks for reaches the coil through
  a first-order lag ``amplifier_tau_s`` (on top of the damper's own force lag,
  Eq. 3.3, which stays a damper parameter).

The noise is a deterministic 48-bit generator seeded per run (``seed``): the
same inputs give bit-identical results.  :func:`ideal_limit` is the realistic
pipeline with zero noise and bias, a sample every step, no filtering and no
amplifier lag: it must reproduce ``ideal`` (``tests/test_sensors.py``).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np
from numba import njit

from .errors import ParameterError
from .kernel.block import LAYOUT_KEY, FaultSlot, register_layout_reader
from .kernel.block import SENSOR_NAMES as SENSOR_NAMES  # the law inputs, in kernel order
from .units import G

SENSOR_MODELS = ("ideal", "realistic")


SAMPLE_RATE_HZ = 1000.0
"""Controller sample rate [Hz] (a typical digital controller's)."""

ACCEL_NOISE_DENSITY_UG = 430.0
"""Accelerometer noise density [ug/sqrt(Hz)]: the ADXL345's z axis (Analog Devices
ADXL345 data sheet, "Noise performance", Fig. 52: 290 ug/sqrt(Hz) x/y, 430 z), a
typical low-cost MEMS part; low-noise parts reach 75-80 ug/sqrt(Hz) (ADXL356/357)
and 22.5 (ADXL355)."""

ACCEL_BIAS_MG = 75.0
"""Accelerometer bias (0 g offset) [mg]: the typical z-axis 0 g output of the same
class of MEMS part (Analog Devices ADXL350 data sheet, Table 1: Z axis +-75 mg typ).
Both accelerometers get it with the same sign (the high-pass removes it from the
velocities; the floor acceleration reading keeps it)."""

HIGH_PASS_CORNER_HZ = 0.5
"""Corner of the velocity estimators' high-pass and leaky integrator [Hz] (seatmj's
choice: a factor 4 below the 2 Hz bottom of the test sweep and 8 below the
suspension mode, so the phase error at 1P is 13 deg and at 4P 3.3 deg)."""

LOW_PASS_CORNER_HZ = 100.0
"""Corner of the stroke-rate low-pass [Hz] (seatmj's choice: 10 deg of phase lag at
4P, and the differenced stroke noise cut by ~2 against the 500 Hz Nyquist band)."""

STROKE_NOISE_M = 5e-6
"""Stroke sensor noise per sample [m] (seatmj's estimate, no data sheet: about 0.01 %
of a 65 mm vibration stroke, the order of a conditioned LVDT's resolution)."""

AMPLIFIER_TAU_S = 1e-3
"""Current amplifier time constant [s] (seatmj's estimate: a current-mode PWM drive
with ~160 Hz bandwidth into the damper coil; the dissertation's measured 7-8 ms is
the whole device's response and stays the damper's own lag, Eq. 3.3)."""


@dataclass(frozen=True)
class SensorModel:
    """The sensors and electronics a control law works through.

    Attributes:
        kind: ``ideal`` (true state, every step, no lag) or ``realistic``.
        sample_rate_hz: controller sample rate [Hz]; ``inf``: every step.
        accel_noise_density_ug: accelerometer noise density [ug/sqrt(Hz)].
        accel_bias_mg: accelerometer bias [mg] (1 mg = 9.81e-3 m/s^2).
        high_pass_hz: velocity estimators' corner [Hz]; 0: a pure integrator.
        low_pass_hz: stroke-rate low-pass corner [Hz]; ``inf``: none.
        stroke_noise_m: stroke sensor noise per sample [m].
        amplifier_tau_s: current amplifier lag [s]; 0: none.
        seed: noise generator seed (non-negative integer).
    """

    kind: str = "ideal"
    sample_rate_hz: float = SAMPLE_RATE_HZ
    accel_noise_density_ug: float = ACCEL_NOISE_DENSITY_UG
    accel_bias_mg: float = ACCEL_BIAS_MG
    high_pass_hz: float = HIGH_PASS_CORNER_HZ
    low_pass_hz: float = LOW_PASS_CORNER_HZ
    stroke_noise_m: float = STROKE_NOISE_M
    amplifier_tau_s: float = AMPLIFIER_TAU_S
    seed: int = 0

    def __post_init__(self) -> None:
        if self.kind not in SENSOR_MODELS:
            raise ParameterError(
                f"unknown sensor model {self.kind!r}; choose one of {', '.join(SENSOR_MODELS)}"
            )
        if not self.sample_rate_hz > 0 or math.isnan(self.sample_rate_hz):
            raise ParameterError(f"sample rate must be positive, got {self.sample_rate_hz} Hz")
        for name in ("accel_noise_density_ug", "stroke_noise_m", "amplifier_tau_s"):
            v = getattr(self, name)
            if not (v >= 0 and math.isfinite(v)):
                raise ParameterError(f"{name} must be finite and >= 0, got {v}")
        if not math.isfinite(self.accel_bias_mg):
            raise ParameterError(f"accelerometer bias must be finite, got {self.accel_bias_mg}")
        if not (0 <= self.high_pass_hz < math.inf):
            raise ParameterError(
                f"high-pass corner must be >= 0 and finite, got {self.high_pass_hz}"
            )
        if not self.low_pass_hz > 0 or math.isnan(self.low_pass_hz):
            raise ParameterError(f"low-pass corner must be positive, got {self.low_pass_hz} Hz")
        if not (isinstance(self.seed, int) and 0 <= self.seed < 2**63):
            raise ParameterError(f"sensor seed must be a non-negative integer, got {self.seed!r}")

    @property
    def realistic(self) -> bool:
        return self.kind == "realistic"

    def period_s(self, dt: float) -> float:
        """Sample period [s] on a model with step ``dt`` (never shorter than a step)."""
        return dt if math.isinf(self.sample_rate_hz) else max(1.0 / self.sample_rate_hz, dt)

    def accel_sigma(self, dt: float) -> float:
        """Accelerometer noise per sample [m/s^2]: ``rho sqrt(f_s / 2)``."""
        return self.accel_noise_density_ug * 1e-6 * G * math.sqrt(0.5 / self.period_s(dt))

    def to_dict(self) -> dict:
        return asdict(self)


IDEAL = SensorModel("ideal")
REALISTIC = SensorModel("realistic")


def sensor_model(name: str, seed: int = 0) -> SensorModel:
    """The preset ``ideal`` or ``realistic`` sensor model (with the noise ``seed``)."""
    return SensorModel(name, seed=seed)


def ideal_limit(seed: int = 0) -> SensorModel:
    """The realistic pipeline with zero noise, infinite bandwidth and no lag."""
    return SensorModel(
        "realistic",
        sample_rate_hz=math.inf,
        accel_noise_density_ug=0.0,
        accel_bias_mg=0.0,
        high_pass_hz=0.0,
        low_pass_hz=math.inf,
        stroke_noise_m=0.0,
        amplifier_tau_s=0.0,
        seed=seed,
    )


# --- compiled: the sensor model at one controller sample (the kernel's step) ----------


@njit(cache=True, error_model="numpy")
def _uniform(ud, i):
    """A uniform number in (0, 1] from the 48-bit LCG (drand48's constants) in ud[i]."""
    x = np.uint64(ud[i])
    x = (x * np.uint64(25214903917) + np.uint64(11)) & np.uint64(281474976710655)
    ud[i] = float(x)  # < 2^48: exact in a double
    return (float(x) + 1.0) / 281474976710656.0


@njit(cache=True, error_model="numpy")
def _normal_pair(ud, fb):
    """Two independent standard normal numbers (Box-Muller), deterministic per run."""
    r = math.sqrt(-2.0 * math.log(_uniform(ud, fb + FaultSlot.FS_RNG)))
    phi = 2.0 * math.pi * _uniform(ud, fb + FaultSlot.FS_RNG)
    return r * math.cos(phi), r * math.sin(phi)


@njit(cache=True, error_model="numpy")
def estimate(ud, fb, t, stroke, rate, v_seat, v0, a0):
    """Realistic sensors at one controller sample (seatmj.sensors has the model).

    Returns the law's inputs ``(stroke, rate, abs_vel, floor_vel, floor_accel)``:
    accelerometers read the mean acceleration over the sample period plus bias and
    noise; each velocity is the accelerometer high-passed and integrated by a leaky
    integrator at the same corner (``s / (s + w_c)^2``: the bias does not pass);
    the stroke rate is the noisy stroke differentiated and low-passed.
    """
    e = fb + FaultSlot.FS_EST
    b_s, b_f = ud[fb + FaultSlot.FS_BIAS_SEAT], ud[fb + FaultSlot.FS_BIAS_FLOOR]
    if ud[fb + FaultSlot.FS_INIT] == 0.0:  # filters start settled on the true state
        ud[fb + FaultSlot.FS_INIT] = 1.0
        ud[e], ud[e + 1], ud[e + 2], ud[e + 3] = v_seat, v0, b_s, b_f
        ud[e + 4], ud[e + 5], ud[e + 6], ud[e + 7] = 0.0, 0.0, v_seat, v0
        ud[e + 8], ud[e + 9] = stroke, rate
        ud[fb + FaultSlot.FS_T_LAST] = t
        return stroke, rate, v_seat, v0, a0 + b_f
    h = t - ud[fb + FaultSlot.FS_T_LAST]
    ud[fb + FaultSlot.FS_T_LAST] = t
    n1, n2 = _normal_pair(ud, fb)
    n3, n4 = _normal_pair(ud, fb)
    sig = ud[fb + FaultSlot.FS_ACC_SIGMA]
    alpha = ud[fb + FaultSlot.FS_HP]
    acc_s = (v_seat - ud[e]) / h + b_s + sig * n1
    acc_f = (v0 - ud[e + 1]) / h + b_f + sig * n2
    hp_s = alpha * (ud[e + 4] + acc_s - ud[e + 2])
    hp_f = alpha * (ud[e + 5] + acc_f - ud[e + 3])
    vs = alpha * ud[e + 6] + h * hp_s
    vf = alpha * ud[e + 7] + h * hp_f
    x = stroke + ud[fb + FaultSlot.FS_X_SIGMA] * n3
    vr = ud[e + 9] + ud[fb + FaultSlot.FS_LP] * ((x - ud[e + 8]) / h - ud[e + 9])
    ud[e], ud[e + 1], ud[e + 2], ud[e + 3] = v_seat, v0, acc_s, acc_f
    ud[e + 4], ud[e + 5], ud[e + 6], ud[e + 7] = hp_s, hp_f, vs, vf
    ud[e + 8], ud[e + 9] = x, vr
    return x, vr, vs, vf, a0 + b_f + sig * n4


@njit(cache=True)
def _layout_key():
    return LAYOUT_KEY


register_layout_reader(globals(), _layout_key)
