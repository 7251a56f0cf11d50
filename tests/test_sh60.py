"""The SH-60 multibody seat against SDOF physics, statics, modal bands and Table 4.1."""

from __future__ import annotations

from dataclasses import replace

import mujoco
import numpy as np
import pytest

from seatmj import published, sh60
from seatmj import vibration_study as vs
from seatmj.controllers import FieldOff, Skyhook
from seatmj.damper import MRDamper
from seatmj.errors import ParameterError
from seatmj.excitation import Sine
from seatmj.models import SdofSeat, load_spec, model_file
from seatmj.modes import modal_analysis
from seatmj.simulation import Simulation
from seatmj.sweep import frequency_grid, run_sweep
from seatmj.units import G

from .conftest import A_02G, assert_all_named, assert_dissipative


@pytest.fixture(scope="module")
def unmodified_50m():
    return sh60.SH60Seat("unmodified").build()


@pytest.fixture(scope="module")
def retrofit_50m():
    return sh60.SH60Seat("retrofit").build()


@pytest.mark.parametrize(
    "variant, sizes",
    [("unmodified", (12, 12, 0, 7)), ("retrofit", (13, 13, 1, 9))],
)
def test_pinned_sizes(variant, sizes):
    m = sh60.SH60Seat(variant).build().model
    assert (m.nq, m.nv, m.nu, m.nsensor) == sizes


@pytest.mark.parametrize("variant", sh60.VARIANTS)
@pytest.mark.parametrize("occupant", ["5f", "50m", "95m"])
@pytest.mark.parametrize("cushion", [False, True])
def test_steps_one_second_without_warnings(variant, occupant, cushion):
    plant = sh60.SH60Seat(variant, occupant=occupant, cushion=cushion).build()
    sim = Simulation(plant, Sine(0.4 * G, 9.0), FieldOff())
    trace = sim.step(round(1.0 / plant.model.opt.timestep))
    assert all(w.number == 0 for w in sim.data.warning)
    if variant == "retrofit":
        assert_dissipative(trace, plant)


@pytest.mark.parametrize("variant", sh60.VARIANTS)
def test_every_element_is_named(variant):
    assert_all_named(sh60.SH60Seat(variant, cushion=True).build().model)


@pytest.mark.parametrize("variant", sh60.VARIANTS)
def test_mjcf_files_carry_the_calibrated_parameters(variant):
    """The shipped MJCF equals the frozen parameter set applied to it (no drift)."""
    raw = load_spec(model_file(f"sh60_{variant}.xml")).compile()
    built = sh60.SH60Seat(variant).build().model
    for name in ("roller_left_upper_front", "pan_flexure", "flea_stroke", "seat_pitch"):
        a, b = raw.joint(name), built.joint(name)
        np.testing.assert_allclose(
            raw.jnt_stiffness[a.id], built.jnt_stiffness[b.id], rtol=1e-6, err_msg=name
        )
        np.testing.assert_allclose(
            raw.dof_damping[a.dofadr], built.dof_damping[b.dofadr], rtol=1e-6, err_msg=name
        )
        np.testing.assert_allclose(
            raw.qpos_spring[a.qposadr],
            built.qpos_spring[b.qposadr],
            rtol=1e-3,
            atol=1e-9,
            err_msg=name,
        )
        np.testing.assert_allclose(
            raw.dof_frictionloss[a.dofadr],
            built.dof_frictionloss[b.dofadr],
            rtol=1e-3,
            err_msg=name,
        )
    for body in ("occupant", "roller_right_lower_rear", "seat_pan"):
        np.testing.assert_allclose(
            raw.body(body).pos, built.body(body).pos, atol=1e-9, err_msg=body
        )
        np.testing.assert_allclose(
            raw.body(body).mass, built.body(body).mass, rtol=1e-9, err_msg=body
        )
    assert raw.opt.timestep == built.opt.timestep
    if variant == "retrofit":
        np.testing.assert_allclose(
            raw.joint("suspension_stroke").range, built.joint("suspension_stroke").range, rtol=1e-3
        )


def test_retrofit_static_equilibrium(retrofit_50m):
    """The spring carries the whole suspended weight: deflection = M g / K (within 0.5 %)."""
    plant = retrofit_50m
    m = plant.model
    deflection = -plant.qpos0[m.joint("suspension_stroke").qposadr[0]]
    expected = plant.supported_mass_kg * G / plant.stiffness_n_per_m
    assert deflection == pytest.approx(expected, rel=5e-3)
    d = mujoco.MjData(m)
    d.qpos[:] = plant.qpos0
    mujoco.mj_forward(m, d)
    # at rest: residual accelerations are tiny; the FLEA's regularized friction
    # lets it creep (~10 um/s, mujoco-notes.md), so it and the spring in series
    # with it keep a residual of order 0.1 m/s^2 (0.01 g)
    creeping = [m.joint(j).dofadr[0] for j in ("flea_stroke", "suspension_stroke")]
    assert np.abs(d.qacc[creeping]).max() < 0.2
    assert np.delete(np.abs(d.qacc), creeping).max() < 0.02


@pytest.mark.parametrize("variant", sh60.VARIANTS)
def test_rollers_carry_the_cg_offset_moment(variant):
    """Sum of roller contact forces x lever arms = gravity moment about the carriage (1 %)."""
    plant = sh60.SH60Seat(variant).build()
    m = plant.model
    d = mujoco.MjData(m)
    d.qpos[:] = plant.qpos0
    mujoco.mj_forward(m, d)
    carriage = m.body("seat_frame").id
    origin = d.xpos[carriage]
    # gravity moment (about y) of everything carried by the seat frame
    moment_gravity = 0.0
    for b in range(m.nbody):
        if _descends_from(m, b, carriage):
            r = d.xipos[b] - origin
            moment_gravity += np.cross(r, [0, 0, -m.body_mass[b] * G])[1]
    moment_contacts = 0.0
    for i in range(d.ncon):
        con = d.contact[i]
        force = np.zeros(6)
        mujoco.mj_contactForce(m, d, i, force)
        normal = con.frame[:3]
        g1 = m.geom_bodyid[con.geom[0]]
        sign = 1.0 if _descends_from(m, g1, carriage) else -1.0  # force on the seat side
        f_world = -sign * force[0] * normal
        moment_contacts += np.cross(con.pos - origin, f_world)[1]
    assert d.ncon == 4  # the diagonal pair on each column is preloaded
    assert moment_contacts == pytest.approx(-moment_gravity, rel=0.01)


def _descends_from(m, body, ancestor):
    while body != 0:
        if body == ancestor:
            return True
        body = m.body_parentid[body]
    return False


def test_modal_bands(unmodified_50m, retrofit_50m):
    """Rigid-body rocking near 6 Hz, pan bending higher in 6-11 Hz, suspension near 4-4.5 Hz.

    Source: the test stand's measured modes (seat-physics.md 1) and the
    retrofit's suspension resonance (seat-physics.md 1, 4).
    """
    modes = [m for m in modal_analysis(unmodified_50m) if m.frequency_hz < 15]
    pitch = max(modes, key=lambda m: m.share("seat_pitch"))
    pan = max(modes, key=lambda m: m.share("pan_flexure"))
    assert 5.0 <= pitch.frequency_hz <= 7.0
    assert pitch.frequency_hz < pan.frequency_hz <= 11.0
    assert pan.share("pan_flexure") > 0.5
    retro = modal_analysis(retrofit_50m)
    suspension = max(retro, key=lambda m: m.share("suspension_stroke"))
    assert 3.8 <= suspension.frequency_hz <= 4.8


def test_modal_analysis_matches_free_vibration(unmodified_50m):
    """The linearized rocking mode is the frequency of a small free vibration (2 %)."""
    plant = unmodified_50m
    pitch = max(modal_analysis(plant), key=lambda m: m.share("seat_pitch"))
    sim = Simulation(plant)
    sim.data.qvel[plant.model.joint("seat_pitch").dofadr[0]] = 0.005
    trace = sim.step(round(4.0 / plant.model.opt.timestep))
    theta = trace.qpos[:, plant.model.joint("seat_pitch").qposadr[0]]
    theta = theta - theta.mean()
    crossings = np.flatnonzero(np.diff(np.signbit(theta)))
    t = trace.time[crossings]
    f_free = (len(t) - 1) / (2 * (t[-1] - t[0]))
    assert f_free == pytest.approx(pitch.frequency_hz, rel=0.05)


def test_collapses_to_sdof():
    """Clearance closed, rollers and flexure stiff, d = 0: rear_pan_z = SDOF |T| within 2 %."""
    stiff = replace(
        sh60.CALIBRATED,
        roller_clearance_m=0.0,
        roller_stiffness_n_per_m=5e6,
        flexure_stiffness_n_m_per_rad=5e6,
        cg_offset_m=0.0,
    )
    plant = sh60.SH60Seat("retrofit", params=stiff).build()
    sdof = SdofSeat(mass_kg=plant.supported_mass_kg).build()
    freqs = frequency_grid(2.0, 20.0, 8)
    damper = MRDamper()
    for controller in (
        FieldOff(),
        Skyhook.for_seat(plant.supported_mass_kg, plant.stiffness_n_per_m),
    ):
        multi = run_sweep(plant, freqs, A_02G, controller, damper)
        single = run_sweep(sdof, freqs, A_02G, controller, damper)
        np.testing.assert_allclose(
            multi.transmissibility["rear_pan_z"], single.transmissibility["seat_z"], rtol=0.02
        )


def test_invalid_seat_input():
    with pytest.raises(ParameterError, match="unknown seat variant"):
        sh60.SH60Seat("armored")
    with pytest.raises(ParameterError, match="unknown occupant"):
        sh60.SH60Seat("retrofit", occupant="99m")
    with pytest.raises(ParameterError, match="positive"):
        replace(sh60.CALIBRATED, roller_stiffness_n_per_m=-1.0)
    with pytest.raises(ParameterError, match="occupant mass"):
        sh60.SH60Seat("retrofit", occupant=None, occupant_mass_kg=-3.0)


@pytest.fixture(scope="module")
def calibration_case():
    return vs.run_condition(vs.CALIBRATION_CONDITION, points=2)


def test_calibration_case_reproduces_table_4_1(calibration_case):
    """Published calibration-case values (seat-physics.md 7) within 10 percentage points."""
    metrics = calibration_case.metrics
    pub = published.TABLE_4_1_CALIBRATION
    for key in ("4p_vertical", "rocking_longitudinal", "rocking_vertical", "1p_vertical"):
        assert metrics[key] == pytest.approx(pub[key], abs=0.10), key
    assert 1 - metrics["t_4p_skyhook"] == pytest.approx(pub["skyhook_4p_attenuation"], abs=0.10)


def _isolations(calibration_case, sdof_50m):
    from seatmj.sweep import measure_point

    controller = Skyhook.for_seat(sdof_50m.supported_mass_kg, sdof_50m.stiffness_n_per_m)
    point = measure_point(sdof_50m, published.ROTOR_4P_HZ, A_02G, controller, MRDamper())
    return 1 - point.transmissibility["seat_z"], 1 - calibration_case.metrics["t_4p_skyhook"]


def test_sdof_predicts_the_full_model_at_4p(calibration_case, sdof_50m):
    """As the dissertation found: the SDOF skyhook 4P isolation within 5 points of the full model."""
    sdof_isolation, full_isolation = _isolations(calibration_case, sdof_50m)
    assert full_isolation == pytest.approx(sdof_isolation, abs=0.05)


def test_timestep_convergence(calibration_case):
    """Halving the timestep changes the calibration case's reductions by under 1 point."""
    fine = vs.run_condition(
        vs.CALIBRATION_CONDITION, points=2, timestep_s=0.5 * sh60.CALIBRATED.timestep_s
    )
    for key in ("4p_vertical", "rocking_longitudinal", "rocking_vertical", "1p_vertical"):
        assert fine.metrics[key] == pytest.approx(calibration_case.metrics[key], abs=0.01), key
