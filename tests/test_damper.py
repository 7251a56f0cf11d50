"""The MR damper model: fits (Eqs. 4.1, 4.2), Bingham force (4.3), inverse, limits, lag (3.3)."""

from __future__ import annotations

import numpy as np
import pytest

from seatmj import kernel
from seatmj.damper import MRDamper, current_for_force, lag_coefficient
from seatmj.errors import ParameterError
from seatmj.excitation import NoExcitation
from seatmj.laws import FieldOff, Skyhook
from seatmj.units import N_S_PER_MM


def test_fits_match_published_coefficients():
    # Eq. 4.1 and 4.2 evaluated by hand at 0, 1 and 1.5 A (per damper)
    d = MRDamper(n_dampers=1)
    assert d.yield_force(0.0) == pytest.approx(36.0)
    assert d.yield_force(1.0) == pytest.approx(65 - 218 + 269 + 36)
    assert d.yield_force(1.5) == pytest.approx(65 * 3.375 - 218 * 2.25 + 269 * 1.5 + 36)
    assert d.viscous(0.0) == pytest.approx(0.45 * N_S_PER_MM)
    assert d.viscous(1.0) == pytest.approx((0.37 - 1.28 + 1.59 + 0.45) * N_S_PER_MM)


def test_two_dampers_double_the_force():
    one, two = MRDamper(n_dampers=1), MRDamper(n_dampers=2)
    v = np.linspace(-0.5, 0.5, 11)
    np.testing.assert_allclose(two.force(0.7, v), 2 * one.force(0.7, v), rtol=1e-15)


def test_bingham_limit_of_tanh():
    # far above v_eps, tanh -> sign: F -> Cp v + Fy sign(v) (Eq. 1.1)
    d = MRDamper()
    v = 3.0
    assert d.force(1.0, v) == pytest.approx(d.viscous(1.0) * v + d.yield_force(1.0), rel=1e-10)


@pytest.mark.parametrize("velocity", [-0.3, -0.02, 1e-4, 0.01, 0.05, 0.4])
def test_inverse_is_identity_over_range(velocity, sdof_50m):
    """force(current_for_force(F, v), v) == F for every F between off and on state."""
    d = MRDamper()
    sim_ud = _kernel_block(sdof_50m, d)
    f_off, f_on = d.force(0.0, velocity), d.force(d.current_max, velocity)
    for f in np.linspace(f_off, f_on, 25)[1:-1]:
        i_ref = d.current_for_force(f, velocity)
        i_fast = current_for_force(sim_ud, f, velocity, np.tanh(velocity / d.v_eps))
        assert 0.0 <= i_ref <= d.current_max
        assert d.force(i_ref, velocity) == pytest.approx(f, rel=1e-10)
        assert d.force(i_fast, velocity) == pytest.approx(f, rel=1e-10)
        assert i_fast == pytest.approx(i_ref, abs=1e-11)


def test_semi_active_limits(sdof_50m):
    d = MRDamper()
    ud = _kernel_block(sdof_50m, d)
    v = 0.1
    # force against the dissipative direction -> off state
    assert d.current_for_force(-50.0, v) == 0.0
    th = np.tanh(v / d.v_eps)
    assert current_for_force(ud, -50.0, v, th) == 0.0
    # below the off-state force -> off; above the on-state force -> on
    assert d.current_for_force(0.5 * d.force(0.0, v), v) == 0.0
    assert d.current_for_force(2.0 * d.force(1.5, v), v) == d.current_max
    assert current_for_force(ud, 2.0 * d.force(1.5, v), v, th) == d.current_max


def test_invalid_damper_parameters():
    with pytest.raises(ParameterError, match="v_eps"):
        MRDamper(v_eps=0.0)
    with pytest.raises(ParameterError, match="n_dampers"):
        MRDamper(n_dampers=0)
    with pytest.raises(ParameterError, match="non-decreasing"):
        MRDamper(fy_coeffs=(0.0, 0.0, -10.0, 36.0))
    with pytest.raises(ParameterError, match="tau"):
        MRDamper(tau_s=-0.01)


@pytest.mark.parametrize("tau", [0.0, 0.007, 0.02])
def test_lag_step_response(tau, sdof_50m):
    """A step in desired force follows f (1 - exp(-t/tau)) exactly (Eq. 3.3)."""
    plant = sdof_50m
    dt = plant.model.opt.timestep
    d = MRDamper(tau_s=tau)
    ud = _kernel_block(plant, d, controller=Skyhook(1000.0))
    qpos = np.zeros(plant.model.nq)
    qvel = np.full(plant.model.nv, 0.2)  # v_seat = v_rel = 0.2 m/s: desired 200 N at once
    ctrl = np.zeros(plant.model.nu)
    qfrc = np.zeros(plant.model.nv)
    xfrc = np.zeros(6 * plant.model.nbody)
    filtered = []
    for k in range(400):
        kernel.control_step(k * dt, qpos, qvel, ctrl, qfrc, xfrc, ud, np.zeros(plant.model.nv))
        filtered.append(ud[kernel.S_FILT])
    t = (np.arange(400) + 1) * dt
    expected = 200.0 * (1 - np.exp(-t / tau)) if tau > 0 else np.full_like(t, 200.0)
    np.testing.assert_allclose(filtered, expected, rtol=1e-12, atol=1e-9)
    assert lag_coefficient(tau, dt) == pytest.approx(1 - np.exp(-dt / tau) if tau else 1.0)


def _kernel_block(plant, damper, controller=None):
    return kernel.encode(plant.model, plant.ports, NoExcitation(), controller or FieldOff(), damper)
