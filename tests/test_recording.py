"""rerun recordings: read back with rerun's own reader and checked against the CSV files."""

from __future__ import annotations

import csv
import math

import mujoco
import numpy as np
import pytest

from seatmj import cli
from seatmj.recording import (
    CRASH_RATE_HZ,
    SWEEP_RATE_HZ,
    decimation,
    entity_paths,
    mujoco_to_rerun_quat,
    read_scalars,
)
from seatmj.sh60 import SH60Seat


def _csv(path):
    with open(path) as fh:
        rows = list(csv.reader(fh))
    header, body = rows[0], np.array(rows[1:], dtype=float)
    return {name: body[:, i] for i, name in enumerate(header)}


def test_quaternion_convention():
    """MuJoCo (w, x, y, z) -> rerun (x, y, z, w), checked on a rotation about y."""
    half = 0.5 * 0.3
    q_mj = np.array([math.cos(half), 0.0, math.sin(half), 0.0])
    np.testing.assert_allclose(
        mujoco_to_rerun_quat(q_mj), [0.0, math.sin(half), 0.0, math.cos(half)]
    )
    # and MuJoCo's own quaternion of a pitched body matches that ordering
    m = mujoco.MjModel.from_xml_string(
        "<mujoco><worldbody><body name='b'><joint type='hinge' axis='0 1 0'/>"
        "<geom size='.1'/></body></worldbody></mujoco>"
    )
    d = mujoco.MjData(m)
    d.qpos[0] = 0.3
    mujoco.mj_kinematics(m, d)
    np.testing.assert_allclose(d.xquat[1], q_mj, atol=1e-12)


@pytest.fixture(scope="module")
def sweep_recording(tmp_path_factory):
    out = tmp_path_factory.mktemp("sweep")
    rrd = out / "run.rrd"
    assert (
        cli.main(
            [
                "sweep",
                "--seat",
                "retrofit",
                "--control",
                "skyhook",
                "--occupant",
                "50m",
                "--frequencies",
                "4.3",
                "17.2",
                "--out",
                str(out),
                "--rrd",
                str(rrd),
                "--quiet",
            ]
        )
        == 0
    )
    return out, rrd


def test_sweep_recording_paths_counts_and_values(sweep_recording):
    out, rrd = sweep_recording
    paths = entity_paths(rrd)
    model = SH60Seat("retrofit").build().model
    for b in range(1, model.nbody):
        assert f"/world/{model.body(b).name}" in paths
    for ch in ("rear_pan_z", "front_pan_z", "seat_top_x", "base_z"):
        assert f"/sweep/transmissibility/{ch}" in paths
        assert f"/sweep/point_0/{ch}" in paths and f"/sweep/point_1/{ch}" in paths
        assert f"/signals/channels/{ch}" in paths
    for p in (
        "/signals/floor_accel",
        "/signals/damper/force",
        "/signals/damper/desired",
        "/signals/damper/current",
        "/signals/stroke",
        "/signals/rollers/roller_left_upper_rear",
    ):
        assert p in paths, p
    series = read_scalars(rrd)
    table = _csv(out / "sweep.csv")
    for ch in ("rear_pan_z", "seat_top_x"):
        idx, values = series[f"/sweep/transmissibility/{ch}"]
        np.testing.assert_allclose(values, table[ch], rtol=1e-8)
        np.testing.assert_array_equal(idx, [0, 1])
    # the steady-state window of each point, decimated to the documented rate
    step = decimation(model.opt.timestep, SWEEP_RATE_HZ)
    import json

    stats = json.loads((out / "sweep.json").read_text())
    assert stats["frequency_hz"] == [4.3, 17.2]
    t, _ = series["/sweep/point_1/rear_pan_z"]
    n_window = round(max(4, math.ceil(0.5 * 17.2)) / (17.2 * model.opt.timestep))
    assert len(t) == math.ceil(n_window / step)
    np.testing.assert_allclose(np.diff(t), step * model.opt.timestep, rtol=1e-6)


@pytest.fixture(scope="module")
def crash_recording(tmp_path_factory):
    out = tmp_path_factory.mktemp("crash")
    rrd = out / "drop.rrd"
    assert (
        cli.main(
            [
                "crash",
                "--seat",
                "retrofit",
                "--occupant",
                "50m",
                "--pulse",
                "minor",
                "--out",
                str(out),
                "--rrd",
                str(rrd),
                "--quiet",
            ]
        )
        == 0
    )
    return out, rrd


def test_crash_recording_matches_the_csv(crash_recording):
    out, rrd = crash_recording
    paths = entity_paths(rrd)
    for p in (
        "/signals/stroke",
        "/signals/stroking_force",
        "/signals/spring_cap/travel",
        "/signals/spring_cap/bottomed",
        "/signals/lumbar_load",
        "/signals/floor_accel",
        "/world/seat_frame",
        "/world/spring_cap",
    ):
        assert p in paths, p
    table = _csv(out / "crash.csv")
    series = read_scalars(rrd)
    step = decimation(1e-4, CRASH_RATE_HZ)
    for entity, column in (
        ("/signals/stroke", "stroke_m"),
        ("/signals/spring_cap/travel", "spring_cap_travel_m"),
        ("/signals/stroking_force", "damper_force_n"),
    ):
        t, values = series[entity]
        assert len(t) == math.ceil(len(table["time_s"]) / step)
        np.testing.assert_allclose(t, table["time_s"][::step], atol=1e-9)
        np.testing.assert_allclose(values, table[column][::step], rtol=1e-6, atol=1e-6)


def test_view_without_display_is_one_clear_line(crash_recording, monkeypatch, capsys):
    _, rrd = crash_recording
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    assert cli.main(["view", str(rrd)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "no display" in err[0]
    assert cli.main(["view", str(rrd.with_name("missing.rrd"))]) == 2
