"""Occupant presets (seat-physics.md section 6) and effective seat masses.

The SDOF seat carries the *effective occupied seat mass* (dissertation 1.16):
the stroking seat, 71 % of the occupant's body mass (the rest is carried by
the floor through the legs) and the body-worn equipment.
"""

from __future__ import annotations

from dataclasses import dataclass

from .errors import ParameterError

SEAT_STROKING_MASS_KG = 11.5
"""Stroking part of the unarmored SH-60 crew seat [kg] (seat-physics.md 1)."""

CUSHION_N_PER_M, CUSHION_N_S_PER_M = 37.7e3, 159.0
"""The seat cushion under the occupant (Table 1.1, K2c [N/m] and C2c [N s/m])."""

BODY_FRACTION_ON_SEAT = 0.71
"""Fraction of body mass carried by the seat pan (seat-physics.md 4, 5)."""

EQUIPMENT_KG = 13.6
"""Body-worn equipment [kg] (seat-physics.md 4, 6)."""


@dataclass(frozen=True)
class Occupant:
    """A seat occupant.

    Attributes:
        name: preset key (``5f``, ``50m``, ``95m``) or ``custom``.
        body_mass_kg: whole-body mass [kg].
        dead_weight_kg: mass placed on the seat on the test stand [kg]:
            71 % of body mass plus equipment (seat-physics.md table 6).
    """

    name: str
    body_mass_kg: float
    dead_weight_kg: float

    def __post_init__(self) -> None:
        if not self.body_mass_kg > 0 or not self.dead_weight_kg > 0:
            raise ParameterError(
                f"occupant {self.name!r}: masses must be positive, got body "
                f"{self.body_mass_kg} kg, dead weight {self.dead_weight_kg} kg"
            )

    @property
    def effective_seat_mass_kg(self) -> float:
        """SDOF effective occupied seat mass M [kg]: seat + 71 % body + equipment."""
        return SEAT_STROKING_MASS_KG + BODY_FRACTION_ON_SEAT * self.body_mass_kg + EQUIPMENT_KG


OCCUPANTS: dict[str, Occupant] = {
    # body masses and test-stand dead weights: seat-physics.md table, section 6
    "5f": Occupant("5f", body_mass_kg=46.62, dead_weight_kg=46.7),
    "50m": Occupant("50m", body_mass_kg=77.55, dead_weight_kg=68.5),
    "95m": Occupant("95m", body_mass_kg=96.15, dead_weight_kg=83.0),
}


def get_occupant(name: str) -> Occupant:
    """Return the occupant preset ``name``; raise a clear error for an unknown one."""
    try:
        return OCCUPANTS[name]
    except KeyError:
        raise ParameterError(
            f"unknown occupant {name!r}; choose one of {', '.join(OCCUPANTS)}"
        ) from None
