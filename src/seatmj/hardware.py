"""Published data of the SH-60 crew seat and its MR retrofit (docs/physics.md 1), SI.

One home for each number the seat's hardware fixes, with its provenance in the
field's metadata (:mod:`seatmj.parameters`); the SDOF seat, the multibody
seat, the crash seats and the CLI defaults read them from here, and the MJCF
files that carry them for standalone loading are tested against them
(``tests/test_provenance.py``).  This module imports no MuJoCo or numba, so the
CLI can take its defaults from it.
"""

from __future__ import annotations

from dataclasses import dataclass

from .parameters import parameter, provenance_view
from .units import MM, N_PER_MM


@dataclass(frozen=True)
class SeatHardware:
    """Published data of the SH-60 crew seat and its MR retrofit.

    Attributes:
        stroking_mass_kg: stroking part of the unarmored seat (bucket) [kg].
        suspension_stiffness_n_per_m: retrofit coil springs, both columns [N/m].
        available_stroke_m: FLEA / MREA crash stroke [m].
        handover_floor_g: floor input at which the spring caps bottom [g].
        pitch_mode_hz: the unmodified seat's rigid-body pitch mode [Hz].
    """

    stroking_mass_kg: float = parameter(
        11.5, "kg", "published", "the unarmored crew seat's stroking part (docs/physics.md 1.1)"
    )
    suspension_stiffness_n_per_m: float = parameter(
        70.0 * N_PER_MM, "N/m", "published", "70 N/mm for the seat (docs/physics.md 1.2)"
    )
    available_stroke_m: float = parameter(
        292 * MM, "m", "published", "292 mm (11.5 in) of FLEA stroke (docs/physics.md 1.1)"
    )
    handover_floor_g: float = parameter(
        2.0,
        "g",
        "published",
        "the spring caps bottom at about 2 g base input (docs/physics.md 1.2)",
    )
    pitch_mode_hz: float = parameter(
        6.0, "Hz", "published", "rigid pitch of the bucket near 6 Hz (docs/physics.md 1.1)"
    )


SH60_HARDWARE = SeatHardware()
"""The SH-60 seat's published data."""

HARDWARE_PARAMETERS = provenance_view(SeatHardware)
"""``{name: Provenance}`` of :class:`SeatHardware`."""

SEAT_STROKING_MASS_KG = SH60_HARDWARE.stroking_mass_kg
"""Stroking part of the unarmored SH-60 crew seat [kg]."""

SUSPENSION_STIFFNESS_N_PER_M = SH60_HARDWARE.suspension_stiffness_n_per_m
"""Seat suspension spring, both columns together [N/m]."""

AVAILABLE_STROKE_M = SH60_HARDWARE.available_stroke_m
"""Available crash stroke of the SH-60 seat [m]."""
