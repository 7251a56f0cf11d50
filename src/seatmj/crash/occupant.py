"""The lumped biodynamic occupant of Table 1.1 and its seat-pelvis interface force."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import kernel
from ..errors import ParameterError
from ..occupants import CUSHION_N_PER_M, CUSHION_N_S_PER_M

# --- biodynamic occupant (Table 1.1) -------------------------------------------

TABLE_1_1_BODY_MASS_KG = 88.9
"""Body mass the Table 1.1 segment masses represent (63.1 kg = 71 %) [kg]."""
TORSO_EQUIPMENT_KG = 11.0
HELMET_KG = 2.25


@dataclass(frozen=True)
class BiodynamicOccupant:
    """Lumped biodynamic occupant of Eqs. 1.5-1.14 with Table 1.1's values (SI).

    Masses M2-M5 (pelvis, upper torso, viscera, head) scale with body mass /
    88.9 kg; 11 kg of equipment ride the upper torso and a 2.25 kg helmet the
    head; stiffnesses do not scale (docs/physics.md 5).
    """

    body_mass_kg: float = TABLE_1_1_BODY_MASS_KG
    torso_equipment_kg: float = TORSO_EQUIPMENT_KG
    helmet_kg: float = HELMET_KG
    k2c: float = CUSHION_N_PER_M  # cushion [N/m]
    c2c: float = CUSHION_N_S_PER_M  # cushion [N s/m]
    k4: float = 2.84e3  # torso-viscera [N/m]
    k5: float = 202.3e3  # torso-head [N/m]
    zeta: tuple[float, float, float, float] = (0.25, 0.11, 0.5, 0.1)  # zeta2..zeta5
    k2_coef: float = 8.1075e7  # K2 = coef (z2 - z1)^2 [N/m^3]
    k3_poly: tuple[float, float, float] = (3.78e6, 1.09e7, -2.69e7)  # K3(d3) [N/m]
    k3_limit_m: float = 0.04
    k3_beyond: float = 77044.0
    unilateral: bool = True  # seat-occupant interface in compression only (lifts off)

    def __post_init__(self) -> None:
        if not self.body_mass_kg > 0:
            raise ParameterError(f"body mass must be positive, got {self.body_mass_kg} kg")
        if not self.k2c > 0:
            raise ParameterError(f"cushion stiffness must be positive, got {self.k2c} N/m")
        if not self.c2c > 0:
            raise ParameterError(f"cushion damping must be positive, got {self.c2c} N s/m")

    @property
    def masses(self) -> tuple[float, float, float, float]:
        s = self.body_mass_kg / TABLE_1_1_BODY_MASS_KG
        return (29.0 * s, 21.8 * s + self.torso_equipment_kg, 6.8 * s, 5.5 * s + self.helmet_kg)

    def userdata(self, dofs: tuple[int, int, int, int]) -> dict[int, float]:
        ud = {kernel.BIO: 1.0}
        for i, (dof, m) in enumerate(zip(dofs, self.masses, strict=True)):
            ud[kernel.BIO_DOF + i] = dof
            ud[kernel.BIO_M + i] = m
        ud.update({kernel.BIO_K2C: self.k2c, kernel.BIO_C2C: self.c2c})
        ud.update({kernel.BIO_K4: self.k4, kernel.BIO_K5: self.k5})
        for i, z in enumerate(self.zeta):
            ud[kernel.BIO_ZETA + i] = z
        ud[kernel.BIO_K2_COEF] = self.k2_coef
        for i, c in enumerate(self.k3_poly):
            ud[kernel.BIO_K3 + i] = c
        ud[kernel.BIO_K3_LIMIT] = self.k3_limit_m
        ud[kernel.BIO_K3_BEYOND] = self.k3_beyond
        ud[kernel.BIO_UNILATERAL] = 1.0 if self.unilateral else 0.0
        return ud


def interface_force_n(z1, w1, z2, w2, m2, k2c, c2c, k2_coef, zeta2) -> np.ndarray:
    """Force of the seat-pelvis element (tissue ``K2 = k2_coef d^2`` in series with
    the cushion ``k2c, c2c``) on the seat [N], compression negative, two-sided as
    Eq. 1.6 prints it: the readable twin of the kernel's, before the unilateral clip.
    ``z``/``w`` seat (1) and pelvis (2) positions [m] and velocities [m/s]."""
    d = np.asarray(z2, dtype=float) - np.asarray(z1, dtype=float)
    k2 = k2_coef * d * d
    c2 = 2.0 * zeta2 * np.sqrt(m2 * k2)
    k2t = np.divide(k2 * k2c, k2 + k2c, out=np.zeros_like(k2), where=k2 > 0)
    c2t = np.divide(c2 * c2c, c2 + c2c, out=np.zeros_like(c2), where=c2 > 0)
    return k2t * d + c2t * (np.asarray(w2) - np.asarray(w1))
