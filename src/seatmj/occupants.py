"""Occupant presets (docs/physics.md section 6) and effective seat masses.

The SDOF seat carries the *effective occupied seat mass* (dissertation 1.16):
the stroking seat, the fraction :data:`BODY_FRACTION_ON_SEAT` of the occupant's
body mass (the rest is carried by the floor through the legs) and the body-worn
equipment :data:`EQUIPMENT_KG`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .errors import ParameterError
from .hardware import SEAT_STROKING_MASS_KG
from .parameters import parameter
from .units import G

__all__ = [
    "BODY_FRACTION_ON_SEAT",
    "CRASH_CUSHION",
    "CUSHION_N_PER_M",
    "CUSHION_N_S_PER_M",
    "EQUIPMENT_KG",
    "FOAM_CUSHION",
    "OCCUPANTS",
    "SEAT_STROKING_MASS_KG",
    "CrashCushion",
    "FoamCushion",
    "Occupant",
    "get_occupant",
]


@dataclass(frozen=True)
class CrashCushion:
    """The crash cushion under the occupant (Table 1.1).

    Those biodynamic values "have been generated for high amplitude excitations"
    (dissertation 1.4.2): seatmj uses them for crash only.  Vibration runs use
    :class:`FoamCushion`.

    Attributes:
        stiffness_n_per_m: K2c [N/m].
        damping_n_s_per_m: C2c [N s/m].
    """

    stiffness_n_per_m: float = parameter(
        37.7e3, "N/m", "published", "Table 1.1 K2c: the crash cushion (crash only)"
    )
    damping_n_s_per_m: float = parameter(
        159.0, "N s/m", "published", "Table 1.1 C2c: the crash cushion (crash only)"
    )


CRASH_CUSHION = CrashCushion()
"""Table 1.1's crash cushion."""

CUSHION_N_PER_M, CUSHION_N_S_PER_M = (
    CRASH_CUSHION.stiffness_n_per_m,
    CRASH_CUSHION.damping_n_s_per_m,
)
"""The crash cushion's K2c [N/m] and C2c [N s/m] (:data:`CRASH_CUSHION`)."""


@dataclass(frozen=True)
class FoamCushion:
    """The vibration cushion: pre-compressed polyurethane foam under the dead weight.

    Static law (exponential, the usual fit of flexible PU foam in the
    densifying range)::

        F(x) = F0 (exp(x / x_r) - 1)                               [N]
        k(x) = dF/dx = (F + F0) / x_r                               [N/m]

    so the stiffness rises with compression.  Under the occupant's weight
    ``F = m g`` the tangent stiffness is ``k_t = m g / x_r + k0`` (``k0 = F0 /
    x_r``, the uncompressed stiffness); vibration amplitudes are small
    against ``x_r``, so seatmj linearizes the foam there (a slide with that
    stiffness, preloaded to carry ``m g``).  Damping is a loss factor ``eta``
    made viscous at the cushion's own frequency under the occupant:
    ``c = eta k_t / omega_c = eta sqrt(k_t m)``.

    Attributes:
        ref_compression_m: x_r [m].
        initial_stiffness_n_per_m: k0 = F0 / x_r [N/m].
        loss_factor: eta [-].
    """

    ref_compression_m: float = parameter(
        5.0e-3,
        "m",
        "estimate",
        (
            "exponential foam law length: with the dead weight it puts the cushion's "
            "tangent stiffness at 80-220 kN/m for the 50th male (a 5.5-9 Hz dead-mass-on-"
            "foam resonance), 'much stiffer than the 70 N/mm suspension spring at "
            "vibration amplitudes' (dissertation 1.4.2); seat-foam dynamic stiffness of "
            "order 10^5 N/m under a seated load (Griffin, Handbook of Human Vibration, "
            "1990, ch. 9 seat cushions; resonance with a rigid mass typically 5-10 Hz)"
        ),
        range=(0.003, 0.008),
    )
    initial_stiffness_n_per_m: float = parameter(
        10.0e3,
        "N/m",
        "estimate",
        (
            "uncompressed foam stiffness F0/x_r of a 50-80 mm seat cushion (the low-load "
            "linear-elastic range of flexible PU foam, Gibson & Ashby, Cellular Solids, "
            "1997)"
        ),
        range=(3000.0, 30000.0),
        zero_ok=True,
    )
    loss_factor: float = parameter(
        0.25,
        "-",
        "estimate",
        (
            "flexible polyurethane seat foam: the range is the loss factor measured on "
            "foam seat cushions (damping ratio half of it; Griffin 1990; Gibson & Ashby "
            "1997 for the viscoelastic loss of PU foams)"
        ),
        range=(0.15, 0.4),
    )

    def __post_init__(self) -> None:
        if not (self.ref_compression_m > 0 and self.initial_stiffness_n_per_m >= 0):
            raise ParameterError("foam cushion: x_r must be positive and k0 >= 0")
        if not 0 <= self.loss_factor < 2:
            raise ParameterError(f"foam loss factor must be in [0, 2), got {self.loss_factor}")

    def stiffness_n_per_m(self, mass_kg: float) -> float:
        """Tangent stiffness under the dead weight ``mass_kg`` [N/m]."""
        return mass_kg * G / self.ref_compression_m + self.initial_stiffness_n_per_m

    def damping_n_s_per_m(self, mass_kg: float) -> float:
        """Viscous equivalent of the loss factor at the cushion's frequency [N s/m]."""
        return self.loss_factor * math.sqrt(self.stiffness_n_per_m(mass_kg) * mass_kg)

    def compression_m(self, mass_kg: float) -> float:
        """Static compression under ``mass_kg`` [m] (inverse of the foam law)."""
        f0 = self.initial_stiffness_n_per_m * self.ref_compression_m
        if f0 == 0:
            return math.inf
        return self.ref_compression_m * math.log1p(mass_kg * G / f0)


FOAM_CUSHION = FoamCushion()
"""The vibration cushion's estimates (their provenance: the fields' metadata)."""

BODY_FRACTION_ON_SEAT = 0.71
"""Fraction of body mass carried by the seat pan (docs/physics.md 4, 5)."""

EQUIPMENT_KG = 13.6
"""Body-worn equipment [kg] (docs/physics.md 4, 6)."""


@dataclass(frozen=True)
class Occupant:
    """A seat occupant.

    Attributes:
        name: preset key (``5f``, ``50m``, ``95m``) or ``custom``.
        body_mass_kg: whole-body mass [kg].
        dead_weight_kg: mass placed on the seat on the test stand [kg]:
            the seated share of body mass plus equipment (docs/physics.md 6).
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
        """SDOF effective occupied seat mass M [kg]: seat + seated share of the body
        + equipment."""
        return SEAT_STROKING_MASS_KG + BODY_FRACTION_ON_SEAT * self.body_mass_kg + EQUIPMENT_KG


OCCUPANTS: dict[str, Occupant] = {
    # body masses and test-stand dead weights: docs/physics.md, table of section 6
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
