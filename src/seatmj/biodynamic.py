"""The biodynamic occupant's forces, compiled for the kernel's step (Eqs. 1.5-1.14).

The occupant model's parameters (``seatmj.crash.BiodynamicOccupant``) are written
into the run's userdata (the ``BIO*`` fields of :mod:`seatmj.kernel.userdata`);
:func:`biodynamic_forces` applies the elements' forces between seat (piston dof)
and pelvis, torso, viscera and head every step and returns the lumbar load.
"""

from __future__ import annotations

import math

from numba import njit

from .kernel.userdata import BIO_CHAIN, LAYOUT_KEY, Slot, register_layout_reader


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
