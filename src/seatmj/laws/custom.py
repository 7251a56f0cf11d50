"""A user's own control law, from a Python file, compiled with numba.

The function has one of two signatures (SI units; ``p`` a float64 array of the
law's parameters in the order given)::

    def force(t, rel_vel, abs_vel, stroke, p):            # vibration
        ...  # desired damper force [N], signed as the built-in laws'

    def load(t, stroke, rate, floor_accel, floor_vel, p):  # crash
        ...  # desired stroking load [N] (the kernel signs it against the piston)

``t`` [s]; ``rel_vel`` the piston velocity [m/s]; ``abs_vel`` the seat's
absolute vertical velocity [m/s]; ``stroke`` the compression [m] (> 0
stroking); ``rate`` its rate [m/s]; ``floor_accel`` [m/s^2] and ``floor_vel``
[m/s] the floor's absolute vertical motion, up positive.  The output then goes
through the same lag, damper inversion and semi-active limits as a built-in
law's.  See docs/custom_law.md.

Safe state (an input it reads faulty, :mod:`seatmj.faults`): a vibration law's is
field off; a crash law's is a constant yield, the one its function declares as
its attribute ``safe_yield_n`` [N] (``load.safe_yield_n = 8000.0`` after the
``def``), else seatmj's default for a crash law (:meth:`seatmj.laws.Law.safe_state`).

From the command line: ``--control path/to/file.py:function`` with
``--control-param NAME=VALUE`` (repeatable, order kept); in Python
:func:`custom`.
"""

from __future__ import annotations

import hashlib
import importlib.util
import inspect
import linecache
import math
import os
import re
import threading
from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar

import numpy as np
from numba import carray, cfunc, njit
from numba.core.dispatcher import Dispatcher

from ..errors import ParameterError
from ..kernel.block import LAW_MAX_PARAMS
from .base import (
    CONSTANT_YIELD,
    CRASH,
    FAMILIES,
    LAW_SIGNATURE,
    VIBRATION,
    ControlInputs,
    Law,
    SafeState,
)

ARGUMENTS = {
    VIBRATION: ("t", "rel_vel", "abs_vel", "stroke", "p"),
    CRASH: ("t", "stroke", "rate", "floor_accel", "floor_vel", "p"),
}
"""The user function's arguments per family."""
_INPUTS = {
    VIBRATION: ("stroke", "stroke_rate", "abs_vel"),
    CRASH: ("stroke", "stroke_rate", "floor_vel", "floor_accel"),
}

SAFE_YIELD_ATTRIBUTE = "safe_yield_n"
"""The attribute of a user's crash-law function that declares its safe yield [N]."""

_COMPILED: dict = {}
_LOCK = threading.Lock()


def is_custom_spec(text) -> bool:
    """True for ``path/to/file.py:function``."""
    if not isinstance(text, str):
        return False
    path, sep, function = text.rpartition(":")
    return bool(sep) and path.endswith(".py") and bool(function)


def parse_control_params(texts) -> tuple[tuple[str, float], ...]:
    """``("NAME=VALUE", ...)`` -> ``((NAME, value), ...)`` in the order given."""
    out = []
    for text in texts or ():
        name, sep, value = str(text).partition("=")
        name = name.strip()
        if not sep or not name:
            raise ParameterError(f"--control-param must be NAME=VALUE, got {text!r}")
        try:
            number = float(value)
        except ValueError:
            raise ParameterError(f"--control-param {name}: {value!r} is not a number") from None
        out.append((name, number))
    return tuple(out)


def _load_function(path: Path, function: str):
    if not path.is_file():
        raise ParameterError(f"control law file {path} does not exist")
    digest = hashlib.sha1(str(path.resolve()).encode()).hexdigest()[:12]
    spec = importlib.util.spec_from_file_location(f"seatmj_user_law_{digest}", path)
    if spec is None or spec.loader is None:
        raise ParameterError(f"control law file {path} is not a Python file")
    module = importlib.util.module_from_spec(spec)
    try:
        spec.loader.exec_module(module)
    except Exception as exc:  # the user's file: any error it raises is reported
        raise ParameterError(
            f"control law file {path} failed to load: {type(exc).__name__}: {exc}"
        ) from None
    fn = getattr(module, function, None)
    if fn is None:
        raise ParameterError(f"control law file {path} has no function {function!r}")
    declared = getattr(fn, SAFE_YIELD_ATTRIBUTE, None)
    if isinstance(fn, Dispatcher):
        fn = fn.py_func
        declared = getattr(fn, SAFE_YIELD_ATTRIBUTE, declared)
    if not inspect.isfunction(fn):
        raise ParameterError(f"{path}:{function} is not a function")
    return fn, declared


def _check_safe_yield(value, family: str, where: str) -> float | None:
    """A declared safe yield [N]: a finite number >= 0, of a crash law (None: none)."""
    if value is None:
        return None
    if family != CRASH:
        raise ParameterError(
            f"{where}: {SAFE_YIELD_ATTRIBUTE} applies to a crash law (a vibration law's "
            "safe state is field off)"
        )
    ok = isinstance(value, (int, float)) and not isinstance(value, bool)
    if not (ok and math.isfinite(value) and value >= 0):
        raise ParameterError(
            f"{where}: {SAFE_YIELD_ATTRIBUTE} must be a finite yield >= 0 N, got {value!r}"
        )
    return float(value)


def _check_arguments(fn, family: str, where: str) -> None:
    want = ARGUMENTS[family]
    params = list(inspect.signature(fn).parameters.values())
    plain = all(p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD) for p in params)
    if len(params) != len(want) or not plain:
        raise ParameterError(
            f"{where}: a {family} law takes {len(want)} arguments ({', '.join(want)}), "
            f"got ({', '.join(p.name for p in params)})"
        )


def _compile(fn, family: str, n: int, where: str):
    """The user's function compiled (index checks on ``p``) and the law's C callback: an
    adapter from the kernel's uniform signature to the user's.  An exception inside the
    compiled law (``p`` read beyond its ``n`` values) returns NaN: the kernel stops the
    run with a non-finite-force error."""
    try:
        user = njit(boundscheck=True, error_model="numpy")(fn)
        if family == VIBRATION:

            def adapter(t, stroke, rate, rel_vel, abs_vel, floor_vel, floor_accel, p):
                try:
                    return float(user(t, rel_vel, abs_vel, stroke, carray(p, (n,))))
                except Exception:
                    return math.nan
        else:

            def adapter(t, stroke, rate, rel_vel, abs_vel, floor_vel, floor_accel, p):
                try:
                    return float(user(t, stroke, rate, floor_accel, floor_vel, carray(p, (n,))))
                except Exception:
                    return math.nan

        return user, cfunc(LAW_SIGNATURE, error_model="numpy")(adapter)
    except Exception as exc:  # numba's typing and lowering errors: one line naming it
        reason = _numba_reason(exc, inspect.getsourcefile(fn))
        raise ParameterError(f"{where}: numba cannot compile it: {reason}") from None


_NUMBA_LOCATION = re.compile(r'^File "(?P<file>[^"]*)", line (?P<line>\d+)')


def _numba_reason(exc: Exception, source_file: str | None) -> str:
    """numba's error as one line: its reason, then the user's line and its code.

    numba words it as ``Failed in ... pipeline``, the reason, ``File "...", line N:``
    (the user's file, or seatmj's adapter), the source (often elided) and ``During:``;
    the pipeline and ``During`` lines say nothing to a user, the line in their file
    does (read from the file itself).
    """
    lines = [s.strip() for s in str(exc).splitlines() if s.strip()]
    reason = next(
        (t for t in lines if not t.startswith(("Failed in", "During:", "File ", "^", "<"))),
        type(exc).__name__,
    )
    where = ""
    own = os.path.realpath(source_file) if source_file else None
    for text in lines:
        found = _NUMBA_LOCATION.match(text)
        if found and own and os.path.realpath(found["file"]) == own:
            code = linecache.getline(own, int(found["line"])).strip()
            where = f" (line {found['line']}: {code})" if code else f" (line {found['line']})"
            break
    return f"{reason.rstrip('. ')}{where}"


def _trial(user, family: str, values: tuple[float, ...], where: str) -> None:
    """Call the compiled law once (at rest, t = 0) so an error shows before any run."""
    p = np.asarray(values, dtype=np.float64)
    try:
        user(*(0.0,) * (len(ARGUMENTS[family]) - 1), p)
    except IndexError:
        raise ParameterError(
            f"{where}: it reads p beyond the {len(values)} parameter(s) given (--control-param)"
        ) from None
    except Exception as exc:  # the user's code: any error it raises is reported
        raise ParameterError(f"{where}: fails at rest: {type(exc).__name__}: {exc}") from None


@dataclass(frozen=True)
class CustomLaw(Law):
    """A user's law: ``path:function`` of ``family`` with named parameters.

    Attributes:
        path: the Python file.
        function: the function's name in it.
        family: ``vibration`` (a desired force [N]) or ``crash`` (a stroking load [N]).
        param_names: the parameters' names, in the order of ``p``.
        param_values: their values (SI).
    """

    path: str
    function: str
    family: str = VIBRATION
    param_names: tuple[str, ...] = ()
    param_values: tuple[float, ...] = ()
    summary: ClassVar[str] = "a user's law: path/to/file.py:function (docs/custom_law.md)"

    def __post_init__(self) -> None:
        where = f"control law {self.name}"
        if self.family not in FAMILIES:
            raise ParameterError(f"{where}: family must be one of {', '.join(FAMILIES)}")
        if len(self.param_names) != len(self.param_values):
            raise ParameterError(
                f"{where}: {len(self.param_names)} names for {len(self.param_values)} values"
            )
        if len(self.param_values) > LAW_MAX_PARAMS:
            raise ParameterError(
                f"{where}: {len(self.param_values)} parameters; the kernel holds {LAW_MAX_PARAMS}"
            )
        for name in self.param_names:
            if not str(name).isidentifier():
                raise ParameterError(f"{where}: parameter name {name!r} is not an identifier")
        if len(set(self.param_names)) != len(self.param_names):
            raise ParameterError(f"{where}: parameter names repeat: {', '.join(self.param_names)}")
        for name, value in zip(self.param_names, self.param_values, strict=True):
            if not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ParameterError(
                    f"{where}: parameter {name} must be a finite number, got {value!r}"
                )
        object.__setattr__(self, "param_values", tuple(float(v) for v in self.param_values))
        _trial(self._compiled()[1], self.family, self.param_values, f"control law {self.name}")

    @property
    def name(self) -> str:
        return f"{self.path}:{self.function}"

    @property
    def inputs(self) -> tuple[str, ...]:
        return _INPUTS[self.family]

    def params(self) -> tuple[float, ...]:
        return self.param_values

    def safe_state(self) -> SafeState:
        """A crash law's declared ``safe_yield_n`` (its function's attribute), else the
        default of :meth:`Law.safe_state`; a vibration law's: field off."""
        declared = self._compiled()[3]
        if declared is None:
            return super().safe_state()
        return SafeState(CONSTANT_YIELD, declared, f"declared by {self.name} (safe_yield_n)")

    def describe(self) -> dict:
        """What the JSON records: the law, its family and its named parameters."""
        return {
            "custom": self.name,
            "family": self.family,
            "params": dict(zip(self.param_names, self.param_values, strict=True)),
        }

    def _compiled(self):
        path = Path(self.path)
        key = (
            str(path.resolve()),
            _mtime(path),
            self.function,
            self.family,
            len(self.param_values),
        )
        with _LOCK:
            if key not in _COMPILED:
                where = f"control law {self.name}"
                fn, declared = _load_function(path, self.function)
                _check_arguments(fn, self.family, where)
                safe = _check_safe_yield(declared, self.family, where)
                compiled = _compile(fn, self.family, len(self.param_values), where)
                _COMPILED[key] = (fn, *compiled, safe)
            return _COMPILED[key]

    def step_address(self) -> int:
        return self._compiled()[2].address

    def evaluate(self, inputs: ControlInputs, p=None) -> float:
        fn = self._compiled()[0]
        p = np.asarray(self.params() if p is None else p, dtype=np.float64)
        if self.family == VIBRATION:
            return float(fn(inputs.time, inputs.v_rel, inputs.v_seat, inputs.stroke, p))
        return float(
            fn(inputs.time, inputs.stroke, inputs.stroke_rate, inputs.a_floor, inputs.v_floor, p)
        )


def _mtime(path: Path) -> float:
    try:
        return path.stat().st_mtime_ns
    except OSError:
        return -1


def custom(spec: str, function: str | None = None, family: str = VIBRATION, params=()) -> CustomLaw:
    """A user's law: ``custom("file.py:force")`` or ``custom("file.py", "force")``;
    ``params`` a mapping or ``(name, value)`` pairs, in the order of ``p``."""
    if function is None:
        if not is_custom_spec(spec):
            raise ParameterError(f"a custom law is path/to/file.py:function, got {spec!r}")
        spec, _, function = str(spec).rpartition(":")
    pairs = tuple(params.items()) if isinstance(params, dict) else tuple(params)
    names_ = tuple(str(n) for n, _ in pairs)
    values = tuple(v for _, v in pairs)
    return CustomLaw(str(spec), function, family, names_, values)
