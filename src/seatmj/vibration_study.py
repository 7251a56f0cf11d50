"""The Chapter 4 vibration study on the multibody seat (Table 4.1, Figs. 4.10-4.17).

For one condition (occupant, amplitude, cushion) the study sweeps the four
configurations (unmodified; retrofit field off, constant 0.5 A, skyhook) over
the same frequencies, finds the unmodified seat's second rocking mode (the
peak of its front-pan vertical transmissibility in the 6-11 Hz band), measures
every configuration there too, and forms the reductions
``1 - T_skyhook / T_unmodified`` of Table 4.1.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import SimulationError
from .metrics import reduction
from .modes import modal_analysis
from .published import ROTOR_1P_HZ, ROTOR_4P_HZ
from .runners import SweepJob, build_plant, run_sweep_job
from .sweep import SweepResult, SweepSettings, frequency_grid

CONFIGURATIONS = {
    # name: (seat, control)
    "unmodified": ("unmodified", None),
    "field_off": ("retrofit", "off"),
    "constant_0.5A": ("retrofit", "constant"),
    "skyhook": ("retrofit", "skyhook"),
}

CONDITIONS = {
    # key: (occupant, amplitude [g], cushion)
    "5f_0.2g": ("5f", 0.2, False),
    "50m_0.2g": ("50m", 0.2, False),
    "95m_0.2g": ("95m", 0.2, False),
    "50m_0.4g": ("50m", 0.4, False),
    "50m_cushion_0.2g": ("50m", 0.2, True),
}
CALIBRATION_CONDITION = "50m_0.2g"

ROCKING_BAND_HZ = (6.0, 11.0)


@dataclass
class ConditionResult:
    """Sweeps of the four configurations for one condition, and Table 4.1's entries."""

    condition: str
    sweeps: dict[str, SweepResult]
    rocking_mode_hz: float
    metrics: dict[str, float]


def pan_bending_mode_hz(plant) -> float:
    """Linear estimate of the second rocking mode: the mode with the largest
    seat-pan flexure share in the 6-11 Hz band (widened to 5-14 Hz if empty)."""
    modes = modal_analysis(plant, fmax_hz=20.0)
    for lo, hi in (ROCKING_BAND_HZ, (5.0, 14.0)):
        band = [m for m in modes if lo <= m.frequency_hz <= hi]
        if band:
            return max(band, key=lambda m: m.share("pan_flexure")).frequency_hz
    raise SimulationError("the unmodified seat has no pan-bending mode below 14 Hz")


def peak_of(result: SweepResult, channel: str = "front_pan_z") -> float:
    """Frequency of the largest |T| of ``channel``, refined by a parabola in log f [Hz]."""
    f = result.frequency_hz
    t = result.transmissibility[channel]
    i = int(np.argmax(t))
    if 0 < i < len(f) - 1:
        a, b, _ = np.polyfit(np.log(f[i - 1 : i + 2]), t[i - 1 : i + 2], 2)
        if a < 0:
            return float(np.clip(np.exp(-b / (2 * a)), f[i - 1], f[i + 1]))
    return float(f[i])


def run_condition(
    condition: str,
    points: int = 24,
    settings: SweepSettings = SweepSettings(),
    progress: bool = False,
    seat_params=None,
    timestep_s: float | None = None,
) -> ConditionResult:
    occupant, amplitude_g, cushion = CONDITIONS[condition]
    grid = _with_points(frequency_grid(2.0, 20.0, points), [ROTOR_1P_HZ, ROTOR_4P_HZ])

    def _job(seat: str, control=None, freqs=(1.0,)) -> SweepJob:
        return SweepJob(
            seat=seat,
            occupant=occupant,
            control=control,
            cushion=cushion,
            amplitude_g=amplitude_g,
            frequencies_hz=tuple(float(f) for f in freqs),
            seat_params=seat_params,
            timestep_s=timestep_s,
        )

    def sweep(name: str, freqs) -> SweepResult:
        seat, control = CONFIGURATIONS[name]
        return run_sweep_job(_job(seat, control, freqs), settings=settings, progress=progress)

    first = sweep("unmodified", grid)
    # the second rocking mode as the test stand saw it: the front-pan peak of the
    # unmodified seat near its linear pan-bending mode (the response is nonlinear)
    guess = pan_bending_mode_hz(build_plant(_job(seat="unmodified")))
    local = sweep("unmodified", guess * np.array([0.92, 0.96, 1.0, 1.04, 1.08]))
    f2 = peak_of(local)
    freqs = _with_points(grid, [f2])
    sweeps = {"unmodified": _merge(_merge(first, local), sweep("unmodified", [f2]))}
    for name in ("field_off", "constant_0.5A", "skyhook"):
        sweeps[name] = sweep(name, freqs)
    unmod, sky = sweeps["unmodified"], sweeps["skyhook"]

    def red(channel: str, f: float) -> float:
        return float(reduction(sky.at(channel, f), unmod.at(channel, f)))

    metrics = {
        "4p_vertical": red("rear_pan_z", ROTOR_4P_HZ),
        "rocking_longitudinal": red("seat_top_x", f2),
        "rocking_vertical": red("front_pan_z", f2),
        "1p_vertical": red("rear_pan_z", ROTOR_1P_HZ),
        "rocking_mode_hz": f2,
        "t_4p_skyhook": sky.at("rear_pan_z", ROTOR_4P_HZ),
    }
    return ConditionResult(condition, sweeps, f2, metrics)


def _with_points(grid, extra, rtol: float = 0.02) -> np.ndarray:
    """``grid`` with ``extra`` frequencies inserted, dropping grid points within ``rtol``."""
    grid = np.asarray(grid, dtype=float)
    keep = [f for f in grid if all(abs(f - e) > rtol * e for e in extra)]
    return np.unique(np.concatenate([keep, extra]))


def _merge(a: SweepResult, b: SweepResult) -> SweepResult:
    """One sweep result from two runs of the same configuration."""
    f = np.concatenate([a.frequency_hz, b.frequency_hz])
    order = np.argsort(f, kind="stable")
    keep = order[np.concatenate([[True], np.diff(f[order]) > 0])]
    stats = {
        "steps": a.stats["steps"] + b.stats["steps"],
        "wall_s": a.stats["wall_s"] + b.stats["wall_s"],
        "timestep_s": a.stats["timestep_s"],
        "model_file": a.stats["model_file"],
    }
    return SweepResult(
        config={**a.config, "frequencies_hz": f[keep].tolist()},
        frequency_hz=f[keep],
        transmissibility={
            c: np.concatenate([a.transmissibility[c], b.transmissibility[c]])[keep]
            for c in a.transmissibility
        },
        points=[(a.points + b.points)[i] for i in keep],
        stats=stats,
    )
