"""Property-based fuzzing of the command line and the pulse files (issue 15).

Every numeric option of ``sweep``, ``crash`` and ``modes`` and generated pulse CSVs
(empty, wrong header, non-numeric, NaN, unsorted, one row, huge values, NUL bytes).
The only outcomes allowed: a result (exit 0 with its complete JSON), or exit 2 with
one line naming the problem and *no* JSON.  Anything else -- a traceback, another
exit code, two lines, a JSON left by a failed run -- fails the test.

Fixed seed (``derandomize``), bounded examples, no example database: the suite is
the same on every run and stays well under the 2 minutes CI allows.  The cheap
valid ranges keep each simulated example short (one SDOF frequency, the lumped
MREA seat on a short pulse); every other value is an arbitrary float or text.
"""

from __future__ import annotations

import io
import json
import math
import tempfile
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

import pytest

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from seatmj import cli  # noqa: E402

FUZZ = settings(
    max_examples=30,
    deadline=None,
    derandomize=True,
    database=None,
    suppress_health_check=list(HealthCheck),
)

ODD_TEXT = ["nan", "inf", "-inf", "0", "-0", "1e999", "-1e999", "abc", "", "1,5", " ", "0x10"]


def number(lo: float, hi: float, integer: bool = False):
    """Option text: a cheap valid value in [lo, hi], any float at all, or odd text."""
    valid = st.integers(int(lo), int(hi)) if integer else st.floats(lo, hi)
    wild = st.integers(-(10**30), 10**30) if integer else st.floats(allow_nan=True)
    return st.one_of(valid.map(repr), wild.map(repr), st.sampled_from(ODD_TEXT))


def run(argv: list[str], out: Path, marker: str):
    """Run the CLI in-process; check the outcome contract; the JSON payload or None."""
    err = io.StringIO()
    with redirect_stderr(err), redirect_stdout(io.StringIO()):
        try:
            code = cli.main(argv)
        except SystemExit as exc:  # argparse's own errors
            code = exc.code
    text = err.getvalue()
    assert "Traceback" not in text, (argv, text)
    if code == 0:
        payload = json.loads((out / marker).read_text())
        assert payload, argv
        return payload
    assert code == 2, (argv, code, text)
    lines = text.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("seatmj: error:"), (argv, text)
    assert not (out / marker).exists(), f"a failed run left {marker}: {argv}"
    return None


SWEEP_OPTIONS = {
    "--mass": number(40.0, 120.0),
    "--current": number(0.0, 1.5),
    "--hook-zeta": number(0.1, 3.0),
    "--zeta": number(0.05, 1.0),
    "--friction": number(0.0, 80.0),
    "--amplitude-g": number(0.1, 0.4),
    "--frequencies": number(8.0, 25.0),
    "--timestep": number(5e-5, 2e-4),
    "--sensor-seed": number(0, 2**31, integer=True),
}
FAULT_KINDS = ["power-loss", "sensor-nan", "sensor-stuck", "sensor-dropout"]
SENSOR_NAMES = ["stroke", "stroke_rate", "abs_vel", "floor_vel", "floor_accel", "bogus"]


@st.composite
def fault_text(draw):
    kind = draw(st.sampled_from(FAULT_KINDS))
    t = draw(number(0.0, 0.5))
    text = f"{kind}@{t}"
    if kind != "power-loss" or draw(st.booleans()):
        text += ":" + draw(st.sampled_from(SENSOR_NAMES))
    if kind == "sensor-dropout" or draw(st.integers(0, 4)) == 0:
        text += ":" + draw(number(0.001, 0.2))
    return text


def fault_and_sensor_args(draw) -> list[str]:
    """Maybe a fault, maybe realistic sensors: shared by the sweep and crash strategies."""
    args = []
    if draw(st.booleans()):
        args.append(f"--fault={draw(fault_text())}")
    if draw(st.booleans()):
        args.append("--sensors=realistic")
    return args


@st.composite
def sweep_argv(draw):
    chosen = draw(st.lists(st.sampled_from(sorted(SWEEP_OPTIONS)), max_size=3, unique=True))
    argv = ["sweep", "--seat", "sdof", "--control", draw(st.sampled_from(["off", "skyhook"]))]
    if "--mass" not in chosen:
        argv += ["--occupant", "50m"]
    if "--frequencies" not in chosen:
        argv += ["--frequencies", "17.2"]
    for opt in chosen:
        argv.append(f"{opt}={draw(SWEEP_OPTIONS[opt])}")
    return [*argv, *fault_and_sensor_args(draw), "--quiet"]


@FUZZ
@given(argv=sweep_argv())
def test_sweep_options_give_a_result_or_one_clear_line(argv):
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "o"
        payload = run([*argv, "--out", str(out)], out, "sweep.json")
        if payload is not None:
            t = payload["transmissibility"]["seat_z"]
            assert all(x is not None and math.isfinite(x) for x in t), argv


@FUZZ
@given(fmin=number(2.0, 10.0), fmax=number(10.0, 20.0), points=number(2, 3, integer=True))
def test_sweep_grid_options(fmin, fmax, points):
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "o"
        argv = ["sweep", "--occupant", "50m", f"--fmin={fmin}", f"--fmax={fmax}"]
        run([*argv, f"--points={points}", "--quiet", "--out", str(out)], out, "sweep.json")


CRASH_OPTIONS = {
    "--sink-rate": number(4.0, 8.0),
    "--peak-g": number(20.0, 60.0),
    "--tau-ms": number(0.0, 20.0),
    "--stroke-m": number(0.1, 0.3),
    "--cla-z": number(5.0, 50.0),
    "--sensor-seed": number(0, 2**31, integer=True),
}


@st.composite
def crash_argv(draw):
    chosen = draw(st.lists(st.sampled_from(sorted(CRASH_OPTIONS)), max_size=3, unique=True))
    control = "cla" if "--cla-z" in chosen else draw(st.sampled_from(["vlea", "passive"]))
    argv = ["crash", "--seat", "mrea", "--occupant-model", "lumped", "--control", control]
    if "--sink-rate" in chosen or "--peak-g" in chosen:  # a user pulse needs both
        chosen = sorted({*chosen, "--sink-rate", "--peak-g"})
    else:
        argv += ["--pulse", "minor"]
    for opt in chosen:
        argv.append(f"{opt}={draw(CRASH_OPTIONS[opt])}")
    return [*argv, *fault_and_sensor_args(draw), "--quiet"]


@FUZZ
@given(argv=crash_argv())
def test_crash_options_give_a_result_or_one_clear_line(argv):
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "o"
        payload = run([*argv, "--out", str(out)], out, "crash.json")
        if payload is not None:
            assert math.isfinite(payload["stroke_used_m"]), argv


@settings(FUZZ, max_examples=15)
@given(mass=number(40.0, 120.0), fmax=number(10.0, 60.0))
def test_modes_options(mass, fmax):
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "o"
        argv = ["modes", "--seat", "sdof", f"--mass={mass}", f"--fmax={fmax}", "--out", str(out)]
        run(argv, out, "modes.json")


# --- pulse files -------------------------------------------------------------------

CELL = st.one_of(
    st.floats(allow_nan=True).map(repr),
    st.sampled_from(["", "x", "nan", "inf", "1e999", "\x00", "1;2", '"3"']),
)


@st.composite
def pulse_csv(draw):
    """A pulse file: often well formed (a short triangle, maybe shuffled), else broken."""
    shape = draw(
        st.sampled_from(["triangle", "shuffled", "one-row", "empty", "header", "cells", "bytes"])
    )
    header = "time_s,accel_g\n"
    n = draw(st.integers(3, 40))
    dur = draw(st.floats(0.02, 0.08))
    peak = draw(st.floats(10.0, 40.0))
    rows = [(dur * i / (n - 1), peak * (1 - abs(2 * i / (n - 1) - 1))) for i in range(n)]
    if shape == "shuffled":
        rows = draw(st.permutations(rows))
    if shape == "one-row":
        rows = rows[:1]
    body = "".join(f"{t!r},{a!r}\n" for t, a in rows)
    if shape == "empty":
        return b""
    if shape == "header":
        return (
            draw(st.sampled_from(["time,accel\n", "accel_g,time_s\n", "\ufeff" + header])) + body
        ).encode()
    if shape == "cells":
        k = draw(st.integers(1, 6))
        extra = "".join(f"{draw(CELL)},{draw(CELL)}\n" for _ in range(k))
        return (header + body + extra).encode()
    if shape == "bytes":
        return header.encode() + draw(st.binary(max_size=64))
    return (header + body).encode()


@settings(FUZZ, max_examples=40)
@given(content=pulse_csv())
def test_pulse_files_give_a_result_or_one_clear_line(content):
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "pulse.csv"
        path.write_bytes(content)
        out = Path(tmp) / "o"
        argv = ["crash", "--seat", "mrea", "--occupant-model", "lumped", "--control", "vlea"]
        payload = run(
            [*argv, "--pulse-file", str(path), "--quiet", "--out", str(out)], out, "crash.json"
        )
        if payload is not None:
            assert math.isfinite(payload["stroke_used_m"])


# --- what the fuzzing found: inputs that ran (near) forever or exhausted memory ------


@pytest.mark.parametrize(
    "argv",
    [
        ["sweep", "--occupant", "50m", "--frequencies=1e-300"],  # a block of 4e303 steps
        ["sweep", "--occupant", "50m", "--frequencies=1e6"],  # above 1/(20 dt)
        ["sweep", "--occupant", "50m", "--points=1000000000"],  # 8 GB of frequencies
        ["sweep", "--occupant", "50m", "--frequencies=17.2", "--timestep=1e-300"],
        ["sweep", "--occupant", "50m", "--frequencies=17.2", "--amplitude-g=inf"],
        ["modes", "--seat", "sdof", "--mass=inf"],  # LinAlgError before the check
        ["crash", "--sink-rate=1e30", "--peak-g=20"],  # a 1e29 s pulse
        ["crash", "--sink-rate=12", "--peak-g=1e-9"],
        ["crash", "--pulse", "minor", "--stroke-m=inf"],
    ],
)
def test_unbounded_inputs_are_refused(argv):
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "o"
        marker = f"{argv[0]}.json"
        assert run([*argv, "--out", str(out)], out, marker) is None


def test_a_pulse_file_spanning_days_is_refused():
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "pulse.csv"
        path.write_text("time_s,accel_g\n0,0\n0.02,30\n1e5,0\n")
        out = Path(tmp) / "o"
        argv = ["crash", "--pulse-file", str(path), "--quiet", "--out", str(out)]
        assert run(argv, out, "crash.json") is None
