"""The crash laws by name, built for a seat (the laws themselves: :mod:`seatmj.laws`)."""

from __future__ import annotations

from .. import laws
from ..laws import Controller, StrokeTarget
from .seats import MreaSeat

# --- crash controllers by name ----------------------------------------------------

CONSTANT_YIELD_N = laws.load_limiting.CONSTANT_YIELD_N


def build_crash_controller(
    name: str, seat: MreaSeat, cla_z: float | None = None, params=()
) -> Controller:
    """A Chapter 3 law (or the stroke-target law) by name for ``seat``, or a user's
    ``path/to/file.py:function`` with its ``(name, value)`` parameters."""
    if laws.is_custom_spec(name):
        return laws.custom(name, family=laws.CRASH, params=params)
    return laws.get(name, laws.CRASH).for_seat(seat, cla_z=cla_z)


STROKE_TARGET_FRACTION = laws.stroke_target.STROKE_TARGET_FRACTION


def stroke_target_for(
    seat: MreaSeat,
    fraction: float = STROKE_TARGET_FRACTION,
    weight_error: float = 0.0,
    cushion: tuple[float, float] | None = None,
) -> StrokeTarget:
    """The stroke-target law for ``seat`` (:meth:`seatmj.laws.StrokeTarget.for_seat`)."""
    return StrokeTarget.for_seat(
        seat, fraction=fraction, weight_error=weight_error, cushion=cushion
    )
