"""The laws package: one registry, each law's compiled function, its C callback and its
plain-Python original agree; the CLI's choices come from the registry."""

from __future__ import annotations

import ctypes

import numpy as np
import pytest

from seatmj import cli, laws
from seatmj.errors import ParameterError
from seatmj.laws.base import LAW_ARGS, callback_address

EXAMPLE_PARAMS = {
    "off": (),
    "constant": (0.5,),
    "skyhook": (4700.0,),
    "groundhook": (4700.0,),
    "passive": (),
    "constant-yield": (5900.0,),
    "vlea": (10_000.0,),
    "vpea": (11_000.0, 8_000.0, 11_000.0),
    "cla": (500.0, 10_000.0),
}
STATELESS = sorted(EXAMPLE_PARAMS)

_DOUBLE_P = ctypes.POINTER(ctypes.c_double)
_LAW_C = ctypes.CFUNCTYPE(ctypes.c_double, *(ctypes.c_double,) * 7, _DOUBLE_P)


def test_registry_holds_every_law_once_by_family():
    assert laws.names("vibration") == ("off", "constant", "skyhook", "groundhook")
    assert laws.names("crash") == (
        "passive",
        "constant-yield",
        "vlea",
        "vpea",
        "cla",
        "stroke-target",
    )
    for name, cls in laws.REGISTRY.items():
        assert cls.name == name and cls.family in laws.FAMILIES
        assert cls.step.py_func.__code__.co_varnames[: len(LAW_ARGS)] == LAW_ARGS
        assert set(cls.inputs) <= set(laws.INPUTS)


@pytest.mark.parametrize("name", STATELESS)
def test_compiled_law_its_callback_and_its_python_function_agree(name):
    """The njit function, the C callback the kernel calls and ``.py_func`` give the same
    output (bit for bit: the same arithmetic) over random inputs."""
    cls = laws.REGISTRY[name]
    law = cls(*EXAMPLE_PARAMS[name])
    p = np.array(law.params() or (0.0,), dtype=np.float64)
    c_law = _LAW_C(law.step_address())
    rng = np.random.default_rng(5)
    for _ in range(300):
        t, stroke, rate, abs_vel, floor_vel = rng.uniform(-1.0, 1.0, 5) * (1, 0.3, 8, 2, 12)
        floor_accel = rng.uniform(-50.0, 500.0)
        args = (abs(t), stroke, rate, rate, abs_vel, floor_vel, floor_accel)
        expected = cls.step.py_func(*args, p)
        assert cls.step(*args, p) == expected
        assert c_law(*args, p.ctypes.data_as(_DOUBLE_P)) == expected


def test_callbacks_are_built_once_per_law():
    assert callback_address(laws.Skyhook.step) == laws.Skyhook(1.0).step_address()
    assert laws.Skyhook(1.0).step_address() != laws.Groundhook(1.0).step_address()
    assert laws.Skyhook(1.0).observer_address() == 0
    assert laws.StrokeTarget(80.0, 0.25).observer_address() != 0


def test_unknown_law_names_the_choices():
    with pytest.raises(ParameterError, match="choose one of off, constant, skyhook, groundhook"):
        laws.get("magic", "vibration")
    with pytest.raises(ParameterError, match="unknown control 'vlea'"):
        laws.get("vlea", "vibration")  # a crash law is not a vibration law


def test_two_laws_cannot_share_a_name():
    with pytest.raises(TypeError, match="two laws named 'skyhook'"):

        class _Again(laws.VibrationLaw):
            name = "skyhook"


@pytest.mark.parametrize("command, family", [("sweep", "vibration"), ("crash", "crash")])
def test_cli_control_help_lists_the_registered_laws(command, family, capsys):
    with pytest.raises(SystemExit):
        cli.main([command, "--help"])
    text = " ".join(capsys.readouterr().out.split())
    for name in laws.names(family):
        assert f"{name}: {laws.REGISTRY[name].summary}" in text
    assert "path/to/file.py:function" in text


def test_every_law_owns_its_safe_state():
    """Issue 20 item 5.2: the safe state is the law's (``Law.safe_state``), for every law
    of the registry: field off for the vibration laws; for the crash laws a constant
    yield, their published load (VLEA F_L, the CLA and stroke-target caps, the VPEA's
    lowest, notch, load; constant yield its own yield; passive none), and for a crash
    law that declares none seatmj's stated default, ``CONSTANT_YIELD_N``."""
    from seatmj.laws.base import CONSTANT_YIELD, FIELD_OFF, Law
    from seatmj.laws.load_limiting import CONSTANT_YIELD_N
    from seatmj.units import G

    expected = {
        "passive": 0.0,
        "constant-yield": 5900.0,
        "vlea": 10_000.0,
        "vpea": 8_000.0,
        "cla": 10_000.0,
    }
    for name, cls in laws.REGISTRY.items():
        if name == "stroke-target":
            law = cls(80.0, 0.2)
            want = laws.ALPHA_VLEA * G * 80.0  # 14.5 g of the mass
        else:
            law = cls(*EXAMPLE_PARAMS[name])
            want = expected.get(name, 0.0)
        state = law.safe_state()
        assert state.kind == (CONSTANT_YIELD if law.crash else FIELD_OFF), name
        assert state.yield_n == pytest.approx(want, rel=1e-12), name
        assert state.source, name
        assert state.to_dict()["safe_yield_n"] == (want if law.crash else None)

    class Undeclared(Law, register=False):  # a crash law that declares no safe state
        family = "crash"

    assert Undeclared().safe_state().yield_n == CONSTANT_YIELD_N == 5900.0
    assert "CONSTANT_YIELD_N" in Undeclared().safe_state().source
