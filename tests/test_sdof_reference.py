"""The MuJoCo SDOF seat against an independent scipy integration of Eq. 1.16.

The reference is written here from the equation, not from seatmj's kernel:

    M x'' = -K x - F_MR(I, x') - F_f tanh(x'/w) - M a0(t),   x = z_s - z_0

with the same damper law (Eq. 4.3, fits 4.1/4.2, v_eps = 0.1 m/s), the
skyhook current from the damper's inverse, and scipy's adaptive integrators
at tight tolerances.  MuJoCo must agree within 2 % on |T| (the budget: the
first-order floor-frame error, <0.5 % below 20 Hz, and the settling
tolerances of both).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from seatmj.damper import MRDamper
from seatmj.laws import FieldOff, Skyhook
from seatmj.metrics import single_bin_dft
from seatmj.simulation import FRICTION_WIDTH_M_PER_S
from seatmj.sweep import measure_point

from .conftest import A_02G, assert_dissipative


def reference_transmissibility(mass, stiffness, damper, law, friction_n, amp, f, settle_periods):
    w = 2 * math.pi * f

    def a0(t):
        return amp * math.sin(w * t)

    def v0(t):
        return -amp / w * math.cos(w * t)

    def force(t, v):
        if law == "skyhook":
            c_sky = 2.0 * math.sqrt(stiffness / mass) * mass  # Eq. 4.5, zeta_sky = 1
            vs = v + v0(t)
            desired = c_sky * vs if vs * v >= 0 else 0.0
            current = damper.current_for_force(desired, v)
        else:
            current = 0.0
        f_mr = float(damper.force(current, v))
        return f_mr + friction_n * math.tanh(v / FRICTION_WIDTH_M_PER_S)

    def rhs(t, y):
        x, v = y
        return [v, (-stiffness * x - force(t, v)) / mass - a0(t)]

    period = 1.0 / f
    t_end = (settle_periods + 4) * period
    method = "Radau" if friction_n > 0 else "RK45"
    sol = solve_ivp(
        rhs,
        (0, t_end),
        [0.0, 0.0],
        method=method,
        rtol=1e-9,
        atol=1e-12,
        max_step=period / 200,
        dense_output=True,
    )
    assert sol.success
    t = np.linspace(settle_periods * period, t_end, 4001)[:-1]
    acc = np.array([rhs(ti, sol.sol(ti))[1] + a0(ti) for ti in t])
    return abs(single_bin_dft(acc, t, f)) / amp


@pytest.mark.parametrize("frequency", [3.0, 4.5, 8.0, 17.2])
def test_skyhook_matches_scipy(frequency, sdof_50m):
    plant = sdof_50m
    m, k = plant.supported_mass_kg, plant.stiffness_n_per_m
    damper = MRDamper()
    point = measure_point(plant, frequency, A_02G, Skyhook.for_seat(m, k), damper)
    settle = max(8, math.ceil(point.settle_time_s * frequency))
    ref = reference_transmissibility(m, k, damper, "skyhook", 0.0, A_02G, frequency, settle)
    assert point.transmissibility["seat_z"] == pytest.approx(ref, rel=0.02)
    assert_dissipative(point.window, plant)


@pytest.mark.parametrize("frequency", [4.4, 17.2])
def test_coulomb_friction_matches_scipy(frequency, sdof_95m):
    """Fig. 2.4 design case: zeta 0.15 viscous + 80 N friction, 95th male."""
    plant = sdof_95m
    m, k = plant.supported_mass_kg, plant.stiffness_n_per_m
    damper = MRDamper().with_off_state(2 * 0.15 * math.sqrt(k * m), 0.0)
    point = measure_point(plant, frequency, A_02G, FieldOff(), damper, friction_n=80.0)
    settle = max(8, math.ceil(point.settle_time_s * frequency))
    ref = reference_transmissibility(m, k, damper, "off", 80.0, A_02G, frequency, settle)
    assert point.transmissibility["seat_z"] == pytest.approx(ref, rel=0.02)
