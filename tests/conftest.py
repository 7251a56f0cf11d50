"""Shared fixtures and checks for the seatmj tests."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from seatmj import cli, kernel
from seatmj.models import SdofSeat
from seatmj.units import G


@pytest.fixture(autouse=True)
def no_leftover_callback():
    """Fail any test that leaves a MuJoCo control callback installed."""
    assert mujoco.get_mjcb_control() is None, "a callback was installed before the test"
    yield
    leftover = mujoco.get_mjcb_control()
    if leftover is not None:
        mujoco.set_mjcb_control(None)
        pytest.fail(f"test left mjcb_control installed: {leftover!r}")


@pytest.fixture(scope="session", autouse=True)
def compiled_kernel():
    """Compile the kernel once, before any thread needs it."""
    return kernel.compiled_callback()


@pytest.fixture(scope="session")
def sdof_50m():
    return SdofSeat.for_occupant("50m").build()


@pytest.fixture(scope="session")
def sdof_95m():
    return SdofSeat.for_occupant("95m").build()


A_02G = 0.2 * G
"""The test stand's floor amplitude, 0.2 g [m/s^2] (docs/physics.md 6)."""


def assert_dissipative(trace, plant, atol: float = 1e-9) -> None:
    """Semi-active check: the damper power F v is >= 0 at every step of ``trace``."""
    v = trace.qvel[:, plant.ports.piston_dof]
    force = trace.column("damper_force")
    power = force * v
    worst = power.min()
    assert worst >= -atol, f"damper injected power: min F*v = {worst} W"
    assert np.all(np.isfinite(power))


_NAMED_OBJECTS = [
    (mujoco.mjtObj.mjOBJ_BODY, "nbody", 1),  # body 0 is the world
    (mujoco.mjtObj.mjOBJ_JOINT, "njnt", 0),
    (mujoco.mjtObj.mjOBJ_GEOM, "ngeom", 0),
    (mujoco.mjtObj.mjOBJ_SITE, "nsite", 0),
    (mujoco.mjtObj.mjOBJ_SENSOR, "nsensor", 0),
    (mujoco.mjtObj.mjOBJ_ACTUATOR, "nu", 0),
    (mujoco.mjtObj.mjOBJ_TENDON, "ntendon", 0),
    (mujoco.mjtObj.mjOBJ_LIGHT, "nlight", 0),
    (mujoco.mjtObj.mjOBJ_CAMERA, "ncam", 0),
]


def assert_all_named(model: mujoco.MjModel) -> None:
    """Every body, joint, geom, site, sensor, actuator, tendon, light and camera has a name."""
    for obj, count, first in _NAMED_OBJECTS:
        for i in range(first, getattr(model, count)):
            assert mujoco.mj_id2name(model, obj, i), f"unnamed {obj.name} #{i}"


def run_cli(capsys, *args):
    """(exit code, stdout, stderr lines) of ``seatmj *args``."""
    try:
        code = cli.main([str(a) for a in args])
    except SystemExit as exc:  # argparse: bad arguments
        code = exc.code
    out, err = capsys.readouterr()
    return code, out, err.strip().splitlines()
