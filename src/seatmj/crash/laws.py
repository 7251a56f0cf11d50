"""The crash laws by name, built for a seat."""

from __future__ import annotations

from ..controllers import (
    CRASH_CONTROLLERS,
    Cla,
    ConstantYield,
    Controller,
    Passive,
    StrokeTarget,
    Vlea,
    Vpea,
)
from ..errors import ParameterError
from ..occupants import CUSHION_N_PER_M, CUSHION_N_S_PER_M, SEAT_STROKING_MASS_KG
from .seats import MreaSeat

# --- crash controllers by name ----------------------------------------------------

CONSTANT_YIELD_N = 5900.0
"""Chapter 2 constant-yield case: 5.9 kN over 2.5 N s/mm (docs/physics.md 7)."""


def build_crash_controller(name: str, seat: MreaSeat, cla_z: float | None = None) -> Controller:
    """A Chapter 3 law (or the stroke-target law) by name for ``seat``."""
    mass_kg = seat.seat_mass_kg
    if name == "passive":
        return Passive()
    if name == "constant-yield":
        return ConstantYield(CONSTANT_YIELD_N)
    if name == "vlea":
        return Vlea.for_mass(mass_kg)
    if name == "vpea":
        return Vpea.for_mass(mass_kg)
    if name == "cla":
        if cla_z is None:
            raise ParameterError("the CLA law needs its gain Z (or let the tool tune it)")
        return Cla.for_mass(mass_kg, cla_z)
    if name == "stroke-target":
        return stroke_target_for(seat)
    raise ParameterError(
        f"unknown crash control {name!r}; choose one of {', '.join(CRASH_CONTROLLERS)}"
    )


STROKE_TARGET_FRACTION = 0.98
"""Stroke-target law aims at 98 % of the available stroke (a 2 % margin to the stop)."""


def stroke_target_for(
    seat: MreaSeat,
    fraction: float = STROKE_TARGET_FRACTION,
    weight_error: float = 0.0,
    cushion: tuple[float, float] | None = None,
) -> StrokeTarget:
    """The stroke-target law for ``seat``: aimed at ``fraction`` of its stroke, with the
    seat pan and cushion of its occupant model (one rigid mass for the lumped one).

    ``weight_error``: the weight sensor's relative error (the law believes the
    occupied seat weighs ``(1 + weight_error) M``); ``cushion``: the (stiffness
    [N/m], damping [N s/m]) the law assumes, None: Table 1.1's (a seat cannot
    measure its cushion, so the law keeps the nominal one whatever the seat has).
    """
    if not 0 < fraction <= 1:
        raise ParameterError(f"stroke-target fraction must be in (0, 1], got {fraction}")
    if not -0.5 < weight_error < 0.5:
        raise ParameterError(f"weight error must be within +-50 %, got {weight_error}")
    # what the law assumes: the seat cannot measure its cushion, so Table 1.1's unless told
    k_c, c_c = cushion if cushion is not None else (CUSHION_N_PER_M, CUSHION_N_S_PER_M)
    return StrokeTarget(
        seat.seat_mass_kg * (1.0 + weight_error),
        fraction * seat.stroke_m,
        seat_mass_kg=SEAT_STROKING_MASS_KG if seat.occupant_model == "biodynamic" else None,
        cushion_n_per_m=k_c,
        cushion_n_s_per_m=c_c,
    )
