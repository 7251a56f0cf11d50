"""Issue 10's crash speed-ups change no number: the DRI's compiled recursion is
``scipy.signal.lsim``'s, and the stroke-target bisection's early stop asks the
same question of the same prediction."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.signal import lsim

from seatmj.crash import MreaSeat, stroke_target_for
from seatmj.criteria import DRI_OMEGA_RAD_S, DRI_ZETA, dri_response
from seatmj.damper import MREA
from seatmj.errors import ParameterError
from seatmj.laws import stroke_target


@pytest.mark.parametrize("seed", [0, 1, 2])
@pytest.mark.parametrize("dt, t0", [(2e-5, 0.0), (1e-4, 0.37)])
def test_dri_response_is_lsims(seed, dt, t0):
    """Reference: scipy.signal.lsim (first-order hold), to rounding."""
    rng = np.random.default_rng(seed)
    t = t0 + dt * np.arange(5000)
    a = 100.0 * np.cumsum(rng.normal(size=t.size))
    w, z = DRI_OMEGA_RAD_S, DRI_ZETA
    _, ref, _ = lsim(([1.0], [1.0, 2 * z * w, w * w]), a, t - t[0])
    np.testing.assert_allclose(dri_response(t, a), ref, rtol=0, atol=1e-12 * np.abs(ref).max())


def test_dri_refuses_unequal_steps():
    t = np.array([0.0, 1e-4, 3e-4, 4e-4])
    with pytest.raises(ParameterError, match="equally spaced"):
        dri_response(t, np.ones(4))


def test_early_stop_gives_the_same_answer_as_the_full_prediction():
    """``_stroke_beyond(.., limit) > limit`` iff ``_predicted_stroke(..) > limit``, over
    random states and loads (so the law's bisection takes the same branches)."""
    seat = MreaSeat("50m")
    law = stroke_target_for(seat)
    cp = MREA().cp
    m_s = law.params()[4]
    m_o = law.mass_kg - m_s
    rng = np.random.default_rng(3)
    for _ in range(200):
        u, d, w = rng.uniform(0, 8), rng.uniform(-0.01, 0.05), rng.uniform(-3, 3)
        floor = stroke_target._triangle_ahead(
            rng.uniform(0, 500), rng.uniform(0, 13), rng.uniform(-2e4, 2e4)
        )
        model = (
            m_s,
            m_o,
            law.cushion_n_per_m,
            law.cushion_n_s_per_m,
            cp,
            rng.uniform(0, law.cap),
            rng.choice([0.0, 0.02]),
        )
        load = rng.uniform(0, law.cap)
        full = stroke_target._predicted_stroke(load, u, d, w, floor, model)
        limit = full * rng.uniform(0.5, 1.5)
        assert (stroke_target._stroke_beyond(load, u, d, w, floor, model, limit) > limit) == (
            full > limit
        )
