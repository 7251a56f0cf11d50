"""The dissertation's SDOF design numbers that the physics reproduces (docs/physics.md 4).

Tolerances: the published values are read off figures and text to two
significant digits, so a reduction is held within 3-4 percentage points and a
transmissibility peak within 2 %.  The numbers that do *not* reproduce (Fig.
2.4 with 80 N friction; Fig. 2.4 at zeta 1.0) are reported by
``experiments/sdof_design.py`` and the README, not tested as if they did.
"""

from __future__ import annotations

import math

import pytest

from seatmj import published
from seatmj.damper import MRDamper
from seatmj.laws import Skyhook
from seatmj.metrics import sdof_peak_transmissibility
from seatmj.models import SdofSeat
from seatmj.sdof_studies import peak_transmissibility, reduction_at_4p
from seatmj.sweep import measure_point

from .conftest import A_02G, assert_dissipative


def test_95th_male_resonance_and_static_deflection():
    seat = SdofSeat.for_occupant("95m")
    assert seat.mass_kg == pytest.approx(93.3, abs=0.1)  # docs/physics.md 4: M ~ 93.3 kg
    assert seat.natural_frequency_hz == pytest.approx(published.SDOF_95M_RESONANCE_HZ, abs=0.05)
    assert seat.mass_kg * 9.81 / seat.stiffness_n_per_m == pytest.approx(0.013, abs=0.0005)


@pytest.mark.parametrize("zeta", sorted(published.SDOF_PEAK_T))
def test_peak_transmissibility(zeta):
    simulated, f_peak = peak_transmissibility("95m", zeta)
    assert simulated == pytest.approx(published.SDOF_PEAK_T[zeta], rel=0.02)
    t_peak, r_peak = sdof_peak_transmissibility(zeta)
    assert simulated == pytest.approx(t_peak, rel=0.01)
    f_n = SdofSeat.for_occupant("95m").natural_frequency_hz
    assert f_peak == pytest.approx(r_peak * f_n, rel=0.02)


@pytest.mark.parametrize("zeta", [0.15, 0.20, 0.50])
def test_fig_2_4_without_friction(zeta):
    published_value = published.FIG_2_4_REDUCTION_4P[zeta][0]
    assert reduction_at_4p("95m", zeta, 0.0) == pytest.approx(published_value, abs=0.03)


def test_fig_4_7_skyhook_reductions(sdof_50m):
    plant = sdof_50m
    controller = Skyhook.for_seat(plant.supported_mass_kg, plant.stiffness_n_per_m)
    for key, f in (("4p", published.ROTOR_4P_HZ), ("8p", published.ROTOR_8P_HZ)):
        point = measure_point(plant, f, A_02G, controller, MRDamper())
        reduction = 1 - point.transmissibility["seat_z"]
        assert reduction == pytest.approx(published.FIG_4_7_REDUCTION[key], abs=0.03), key
        assert_dissipative(point.window, plant)


def test_piston_velocity_at_resonance(sdof_95m):
    """Piston velocity amplitude at resonance equals linear theory a0 / (2 zeta omega_n)."""
    plant = sdof_95m
    m, k = plant.supported_mass_kg, plant.stiffness_n_per_m
    damper = MRDamper().with_off_state(2 * 0.15 * math.sqrt(k * m), 0.0)
    from seatmj.laws import FieldOff

    f_n = math.sqrt(k / m) / (2 * math.pi)
    point = measure_point(plant, f_n, A_02G, FieldOff(), damper)
    v = point.window.qvel[:, plant.ports.piston_dof]
    v_amp = 0.5 * (v.max() - v.min())
    # linear theory: X = a0 / (w^2 * 2 zeta) at r = 1 -> v = a0 / (2 zeta w)
    assert v_amp == pytest.approx(A_02G / (2 * 0.15 * 2 * math.pi * f_n), rel=0.02)
