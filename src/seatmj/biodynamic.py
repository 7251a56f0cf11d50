"""The lumped biodynamic occupant of Table 1.1 (Eqs. 1.5-1.14): its parameters, the
seat-pelvis interface force, and its forces compiled for the kernel's step.

:class:`BiodynamicOccupant` holds the occupant model's parameters and writes them
into the run's block (the ``BIO*`` fields of :mod:`seatmj.kernel.block`);
:func:`biodynamic_forces` applies the elements' forces between seat (piston dof)
and pelvis, torso, viscera and head every step and returns the lumbar load;
:func:`interface_force_n` is the readable seat-pelvis element for the results.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from . import kernel
from .errors import ParameterError
from .kernel.block import BIO_CHAIN, LAYOUT_KEY, Slot, register_layout_reader
from .occupants import CUSHION_N_PER_M, CUSHION_N_S_PER_M

# --- the occupant's parameters (Table 1.1) ---------------------------------------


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

    def block_fields(self, dofs: tuple[int, int, int, int]) -> dict[int, float]:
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


# --- compiled for the kernel's step ------------------------------------------------


@njit(cache=True, error_model="numpy")
def biodynamic_forces(ud, qvel, qpos, qfrc_applied):
    """Eqs. 1.5-1.14 between seat (piston dof) and pelvis, torso, viscera, head.

    All bodies ride vertical slides in the floor frame; forces go to
    ``qfrc_applied``.  Returns the lumbar load: the compression force of the
    pelvis-upper torso element (K3, C3).  Eq. 1.13 is read with its branches
    swapped (docs/physics.md 5): the polynomial below 0.04 m of compression,
    77,044 N/m beyond.
    """
    i1 = int(ud[Slot.PISTON_DOF])
    i2, i3, i4, i5 = (
        int(ud[Slot.BIO_DOF]),
        int(ud[Slot.BIO_DOF + 1]),
        int(ud[Slot.BIO_DOF + 2]),
        int(ud[Slot.BIO_DOF + 3]),
    )
    chain = int(ud[Slot.BIO]) == BIO_CHAIN
    if chain:
        # relative slides: pelvis on the seat pan, torso on the pelvis, viscera and
        # head on the torso (qpos = dof indices: the seat has only 1-dof joints)
        z1, w1 = 0.0, 0.0
        z2, w2 = qpos[i2], qvel[i2]
        z3, w3 = z2 + qpos[i3], w2 + qvel[i3]
        z4, w4 = z3 + qpos[i4], w3 + qvel[i4]
        z5, w5 = z3 + qpos[i5], w3 + qvel[i5]
    else:
        z1 = qpos[int(ud[Slot.PISTON_QPOS])]
        z2, z3, z4, z5 = qpos[i2], qpos[i3], qpos[i4], qpos[i5]
        w1, w2, w3, w4, w5 = qvel[i1], qvel[i2], qvel[i3], qvel[i4], qvel[i5]
    m2, m3, m4, m5 = ud[Slot.BIO_M], ud[Slot.BIO_M + 1], ud[Slot.BIO_M + 2], ud[Slot.BIO_M + 3]
    # seat - pelvis: tissue K2 (nonlinear) in series with the cushion K2c
    d12 = z2 - z1
    k2 = ud[Slot.BIO_K2_COEF] * d12 * d12
    c2 = 2.0 * ud[Slot.BIO_ZETA] * math.sqrt(m2 * k2)
    k2t = k2 * ud[Slot.BIO_K2C] / (k2 + ud[Slot.BIO_K2C]) if k2 > 0.0 else 0.0
    c2t = c2 * ud[Slot.BIO_C2C] / (c2 + ud[Slot.BIO_C2C]) if c2 > 0.0 else 0.0
    f12 = k2t * d12 + c2t * (w2 - w1)  # on the seat (+), on the pelvis (-)
    if ud[Slot.BIO_UNILATERAL] > 0.0 and f12 > 0.0:
        f12 = 0.0  # the occupant lifts off the cushion: the interface cannot pull
    # pelvis - upper torso: the lumbar element
    d3 = z2 - z3
    if d3 < ud[Slot.BIO_K3_LIMIT]:
        k3 = ud[Slot.BIO_K3] + ud[Slot.BIO_K3 + 1] * d3 + ud[Slot.BIO_K3 + 2] * d3 * d3
    else:
        k3 = ud[Slot.BIO_K3_BEYOND]
    c3 = 2.0 * ud[Slot.BIO_ZETA + 1] * math.sqrt(m3 * k3)
    f23 = k3 * (z3 - z2) + c3 * (w3 - w2)  # on the pelvis (+), on the torso (-)
    # torso - viscera and torso - head
    k4, k5 = ud[Slot.BIO_K4], ud[Slot.BIO_K5]
    f34 = k4 * (z3 - z4) + 2.0 * ud[Slot.BIO_ZETA + 2] * math.sqrt(m4 * k4) * (
        w3 - w4
    )  # on viscera (+)
    f35 = k5 * (z5 - z3) + 2.0 * ud[Slot.BIO_ZETA + 3] * math.sqrt(m5 * k5) * (
        w5 - w3
    )  # on torso (+)
    if chain:  # joint-space forces of the elements along each relative slide
        qfrc_applied[i2] += -f12
        qfrc_applied[i3] += -f23
        qfrc_applied[i4] += f34
        qfrc_applied[i5] += -f35
    else:
        qfrc_applied[i1] += f12
        qfrc_applied[i2] += -f12 + f23
        qfrc_applied[i3] += -f23 - f34 + f35
        qfrc_applied[i4] += f34
        qfrc_applied[i5] += -f35
    return -f23


@njit(cache=True)
def _layout_key():
    return LAYOUT_KEY


register_layout_reader(globals(), _layout_key)
