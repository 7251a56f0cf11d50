"""The control callback: floor excitation, control law and damper, once per step.

One compiled function serves every run.  MuJoCo's ``mjcb_control`` is a single
process-global pointer, so nothing run-specific may live in the callback:
each run writes its parameters (excitation, controller, damper, indices) and
its state (lag filter, floor velocity, a step log) into its own
``mjData.userdata``.  Two ``MjData`` with different controllers can then step
under the same callback, even in two threads, without seeing each other.

Each call, at time ``t``, the callback

1. evaluates the floor acceleration ``a0(t)`` and velocity ``v0(t)``;
2. imposes the floor motion by the *floor frame* method: the model is
   simulated relative to the floor and every body gets the inertial force
   ``-m_b a0(t)`` at its centre of mass (``xfrc_applied``).  This is exact
   (an accelerating frame is a uniform field, like gravity) and per-``MjData``;
3. runs the control law on the measured stroke and velocities, applies the
   first-order lag to the desired force, turns it into a current (semi-active
   limits included) and writes the damper force to the damper actuator;
4. adds the seat's Coulomb friction, if any, to ``qfrc_applied``;
5. appends a row to the run's step log.

Two implementations: the compiled ``numba`` one (``cfunc``; ~1 % over a bare
step) and :func:`reference_callback`, a plain-Python one written with the
readable controller and damper objects.  ``tests/test_kernel.py`` holds the
two to the same trajectories.

Compiled code cannot raise.  The kernel writes an error code into
``userdata[ERR]`` instead (non-finite force, log overflow) and leaves the
damper force at zero; the runner checks it after every batch of steps and
raises :class:`~seatmj.errors.SimulationError`.
"""

from __future__ import annotations

import ctypes
import math
import threading
from dataclasses import dataclass

import mujoco
import numpy as np
from numba import carray, cfunc, njit, types
from numba.extending import intrinsic

from .controllers import (
    CTL_CONSTANT_CURRENT,
    CTL_GROUNDHOOK,
    CTL_SKYHOOK,
    ControlInputs,
    Controller,
)
from .damper import MRDamper, lag_coefficient
from .errors import CallbackError
from .excitation import EXC_LOG_SWEEP, EXC_NONE, EXC_SINE

# --- userdata layout ---------------------------------------------------------
# header
MAGIC = 0  # MAGIC_VALUE marks a userdata block written by encode()
ERR = 1  # error code written by the kernel (0: ok)
NQ, NV, NU, NBODY = 2, 3, 4, 5
DT = 6  # timestep [s]
# excitation: kind then up to 6 parameters (see seatmj.excitation)
EXC_KIND, EXC_P = 7, 8
# controller: kind then up to 8 parameters (see seatmj.controllers)
CTL_KIND, CTL_P = 14, 15
# damper: seat-level cubic coefficients (already times n_dampers)
FY3, FY2, FY1, FY0 = 23, 24, 25, 26  # [N]
CP3, CP2, CP1, CP0 = 27, 28, 29, 30  # [N s/m]
V_EPS, I_MAX, LAG_A = 31, 32, 33  # [m/s], [A], lag coefficient [-]
FRIC_F, FRIC_W = 34, 35  # Coulomb friction force [N] and tanh width [m/s]
# model indices
PISTON_QPOS, PISTON_DOF, SEAT_DOF, DAMPER_ACT, FRIC_DOF = 36, 37, 38, 39, 40
# state
S_FILT = 41  # lagged desired force [N]
S_VFLOOR = 42  # floor velocity (integrated excitations) [m/s]
# step log
LOG_PTR, LOG_CAP, LOG_N = 43, 44, 45
FLOOR_MODE = 46  # FLOOR_BODY: xfrc_applied per body; FLOOR_DOF: constant qfrc per dof
FLOOR_COEF = 48  # FLOOR_BODY: nbody masses [kg]; FLOOR_DOF: nv coefficients [kg]
HEADER_SIZE = FLOOR_COEF
FLOOR_BODY, FLOOR_DOF = 0, 1
MAGIC_VALUE = 7.3575e12  # an unlikely double: the kernel leaves other data alone

EXC_NPARAM = CTL_KIND - EXC_P
CTL_NPARAM = FY3 - CTL_P

ERR_OK = 0
ERR_NONFINITE = 1
ERR_LOG_FULL = 2
ERROR_MESSAGES = {
    ERR_NONFINITE: "the control law produced a non-finite force (the run diverged)",
    ERR_LOG_FULL: "the step log overflowed (internal error: batch larger than the log)",
}

# step log columns
LOG_COLUMNS = ("time", "floor_accel", "floor_vel", "desired_force", "current", "damper_force")
LOG_WIDTH = len(LOG_COLUMNS)


def userdata_size(nbody: int, nv: int) -> int:
    """``nuserdata`` a model with ``nbody`` bodies and ``nv`` dofs needs for the kernel."""
    return HEADER_SIZE + max(nbody, nv)


# --- the law, written once for the compiled kernel ---------------------------


@njit(cache=True, error_model="numpy")
def _floor_motion(ud, t):
    kind = int(ud[EXC_KIND])
    if kind == EXC_SINE:
        amp, f = ud[EXC_P], ud[EXC_P + 1]
        w = 2.0 * math.pi * f
        return amp * math.sin(w * t), -amp / w * math.cos(w * t)
    if kind == EXC_LOG_SWEEP:
        return _log_sweep_accel(ud, t), ud[S_VFLOOR]
    return 0.0, 0.0


@njit(cache=True, error_model="numpy")
def _log_sweep_accel(ud, t):
    amp, f0, t1, k = ud[EXC_P], ud[EXC_P + 1], ud[EXC_P + 3], ud[EXC_P + 4]
    if k == 0.0:
        return amp * math.sin(2.0 * math.pi * f0 * t)
    return amp * math.sin(2.0 * math.pi * f0 * t1 / k * (math.exp(k * t / t1) - 1.0))


@njit(cache=True, error_model="numpy")
def _damper_force(ud, current, v, th):
    """n [Cp(I) v + Fy(I) th] with ``th = tanh(v / v_eps)`` computed once by the caller."""
    cp = ((ud[CP3] * current + ud[CP2]) * current + ud[CP1]) * current + ud[CP0]
    fy = ((ud[FY3] * current + ud[FY2]) * current + ud[FY1]) * current + ud[FY0]
    return cp * v + fy * th


@njit(cache=True, error_model="numpy")
def _current_for_force(ud, force, v, th):
    """Safeguarded Newton on the monotone cubic; semi-active limits included.

    ``th = tanh(v / v_eps)``.  With ``s = |v|`` and ``|th|`` the delivered
    magnitude is the cubic ``c3 I^3 + c2 I^2 + c1 I + c0`` (``c_k = Cp_k s +
    Fy_k |th|``), increasing on the valid range.
    """
    if force * v <= 0.0:
        return 0.0
    speed = abs(v)
    ath = abs(th)
    i_max = ud[I_MAX]
    c3 = ud[CP3] * speed + ud[FY3] * ath
    c2 = ud[CP2] * speed + ud[FY2] * ath
    c1 = ud[CP1] * speed + ud[FY1] * ath
    c0 = ud[CP0] * speed + ud[FY0] * ath - abs(force)
    if c0 >= 0.0:
        return 0.0
    if ((c3 * i_max + c2) * i_max + c1) * i_max + c0 <= 0.0:
        return i_max
    lo, hi = 0.0, i_max
    x = 0.5 * i_max
    for _ in range(60):
        g = ((c3 * x + c2) * x + c1) * x + c0
        if g > 0.0:
            hi = x
        else:
            lo = x
        dg = (3.0 * c3 * x + 2.0 * c2) * x + c1
        step_ok = dg > 0.0
        if step_ok:
            xn = x - g / dg
            step_ok = lo < xn < hi
        if not step_ok:
            xn = 0.5 * (lo + hi)
        if abs(xn - x) <= 1e-14 * (1.0 + x):
            return xn
        x = xn
    return x


@njit(cache=True, error_model="numpy")
def control_step(t, qpos, qvel, ctrl, qfrc_applied, xfrc_applied, ud):
    """One call of the control callback on the arrays of one ``mjData``."""
    nbody = int(ud[NBODY])
    a0, v0 = _floor_motion(ud, t)

    # 2. floor frame: inertial force -m a0 on every body, at its CoM
    if int(ud[FLOOR_MODE]) == FLOOR_DOF:
        for j in range(qvel.shape[0]):
            qfrc_applied[j] = -ud[FLOOR_COEF + j] * a0
    else:
        qfrc_applied[:] = 0.0
        for b in range(1, nbody):
            xfrc_applied[6 * b + 2] = -ud[FLOOR_COEF + b] * a0

    # 3. control law -> desired force or current
    v = qvel[int(ud[PISTON_DOF])]
    v_seat = qvel[int(ud[SEAT_DOF])] + v0
    kind = int(ud[CTL_KIND])
    desired = math.nan
    current = 0.0
    if kind == CTL_CONSTANT_CURRENT:
        current = min(max(ud[CTL_P], 0.0), ud[I_MAX])
    elif kind == CTL_SKYHOOK:
        desired = ud[CTL_P] * v_seat if v_seat * v >= 0.0 else 0.0
    elif kind == CTL_GROUNDHOOK:
        desired = -ud[CTL_P] * v0 if -v0 * v >= 0.0 else 0.0
    th = math.tanh(v / ud[V_EPS])
    if desired == desired:  # a force law: lag, then invert the damper model
        filt = ud[S_FILT] + ud[LAG_A] * (desired - ud[S_FILT])
        ud[S_FILT] = filt
        current = _current_for_force(ud, filt, v, th)
        desired = filt
    force = _damper_force(ud, current, v, th)

    # 4. Coulomb friction of the seat
    fdof = int(ud[FRIC_DOF])
    friction = 0.0
    if ud[FRIC_F] > 0.0:
        friction = ud[FRIC_F] * math.tanh(qvel[fdof] / ud[FRIC_W])

    if not (math.isfinite(force) and math.isfinite(friction) and math.isfinite(a0)):
        ud[ERR] = ERR_NONFINITE
        force = 0.0
        friction = 0.0
    ctrl[int(ud[DAMPER_ACT])] = -force
    qfrc_applied[fdof] -= friction

    # floor velocity of integrated excitations: trapezoid to the next step
    if int(ud[EXC_KIND]) == EXC_LOG_SWEEP:
        dt = ud[DT]
        ud[S_VFLOOR] = v0 + 0.5 * dt * (a0 + _log_sweep_accel(ud, t + dt))

    # 5. step log
    n = int(ud[LOG_N])
    if ud[LOG_PTR] != 0.0:
        if n >= int(ud[LOG_CAP]):
            ud[ERR] = ERR_LOG_FULL
        else:
            log = carray(_as_f64_ptr(np.int64(ud[LOG_PTR])), (int(ud[LOG_CAP]) * LOG_WIDTH,))
            row = n * LOG_WIDTH
            log[row] = t
            log[row + 1] = a0
            log[row + 2] = v0
            log[row + 3] = desired
            log[row + 4] = current
            log[row + 5] = force
            ud[LOG_N] = n + 1


@intrinsic
def _as_f64_ptr(typingctx, address):
    """Reinterpret an integer address as a ``double*`` (LLVM inttoptr)."""
    sig = types.CPointer(types.float64)(types.int64)

    def codegen(context, builder, signature, args):
        return builder.inttoptr(args[0], context.get_value_type(signature.return_type))

    return sig, codegen


# --- mjData field offsets ----------------------------------------------------

_POINTER_FIELDS = ("qpos", "qvel", "ctrl", "qfrc_applied", "xfrc_applied", "userdata")


@dataclass(frozen=True)
class DataLayout:
    """Byte offsets of the ``mjData`` fields the kernel reads."""

    time: int
    qpos: int
    qvel: int
    ctrl: int
    qfrc_applied: int
    xfrc_applied: int
    userdata: int


def _words(address: int, nwords: int) -> np.ndarray:
    return np.ctypeslib.as_array((ctypes.c_uint64 * nwords).from_address(address)).copy()


_PROBE_XML = """
<mujoco>
  <size nuserdata="3"/>
  <worldbody>
    <body name="probe"><joint name="probe" type="slide"/><geom size="0.1"/></body>
  </worldbody>
  <actuator><motor name="probe" joint="probe"/></actuator>
</mujoco>
"""


def discover_layout() -> DataLayout:
    """Find the offsets of ``time`` and the array pointers in this MuJoCo build.

    ``time`` is found by writing a sentinel double and scanning for it.  Each
    array pointer is the *last* struct word after ``time`` that holds the
    array's address: an empty array declared just before it holds the same
    address (they share the next allocation), and declaration order puts the
    true field last.  :func:`check_layout` verifies the result on every
    model before it is used.
    """
    model = mujoco.MjModel.from_xml_string(_PROBE_XML)
    data = mujoco.MjData(model)
    base = data._address
    limit = 1 << 17  # words; mjData's header (solver statistics) is ~100k words
    sentinel = 1234.56789012345
    data.time = sentinel
    pattern = np.frombuffer(np.float64(sentinel).tobytes(), dtype=np.uint64)[0]
    words = _words(base, limit)
    hits = np.flatnonzero(words == pattern)
    if hits.size != 1:
        raise CallbackError(f"cannot locate mjData.time ({hits.size} candidates)")
    time_word = int(hits[0])
    window = words[time_word : time_word + 64]
    offsets = {}
    for name in _POINTER_FIELDS:
        address = getattr(data, name).ctypes.data
        found = np.flatnonzero(window == address)
        if found.size == 0:
            raise CallbackError(f"cannot locate mjData.{name} in this MuJoCo build")
        offsets[name] = 8 * (time_word + int(found[-1]))
    layout = DataLayout(time=8 * time_word, **offsets)
    check_layout(layout, model, data)
    return layout


def check_layout(layout: DataLayout, model: mujoco.MjModel, data: mujoco.MjData) -> None:
    """Raise unless every offset of ``layout`` points at ``data``'s own field."""
    base = data._address
    for name in _POINTER_FIELDS:
        array = getattr(data, name)
        if array.size == 0:
            raise CallbackError(f"model has an empty mjData.{name}; the kernel needs it")
        stored = int(_words(base + getattr(layout, name), 1)[0])
        if stored != array.ctypes.data:
            raise CallbackError(f"mjData.{name} offset check failed for this model")
    saved = data.time
    data.time = 0.5
    ok = np.float64(0.5).tobytes() == ctypes.string_at(base + layout.time, 8)
    data.time = saved
    if not ok:
        raise CallbackError("mjData.time offset check failed for this model")


_LAYOUT: DataLayout | None = None
_CFUNC = None
_BUILD_LOCK = threading.Lock()


def layout() -> DataLayout:
    global _LAYOUT
    if _LAYOUT is None:
        _LAYOUT = discover_layout()
    return _LAYOUT


def compiled_callback():
    """The compiled ``mjcb_control`` (a ctypes function pointer), built once per process."""
    with _BUILD_LOCK:
        if _CFUNC is None:
            _build_cfunc()
    return _CFUNC


def _build_cfunc() -> None:
    global _CFUNC
    lay = layout()
    w_time, w_qpos, w_qvel = lay.time // 8, lay.qpos // 8, lay.qvel // 8
    w_ctrl, w_qfrc, w_xfrc, w_ud = (
        lay.ctrl // 8,
        lay.qfrc_applied // 8,
        lay.xfrc_applied // 8,
        lay.userdata // 8,
    )
    nwords = w_ud + 1

    @cfunc(types.void(types.voidptr, types.voidptr), error_model="numpy")
    def _mjcb_control(m_ptr, d_ptr):
        words = carray(d_ptr, (nwords,), np.int64)
        ud_ptr = _as_f64_ptr(words[w_ud])
        if carray(ud_ptr, (1,))[0] != MAGIC_VALUE:
            return  # not a seatmj run: leave this mjData alone
        head = carray(ud_ptr, (HEADER_SIZE,))
        nq, nv, nu, nbody = int(head[NQ]), int(head[NV]), int(head[NU]), int(head[NBODY])
        ud = carray(ud_ptr, (HEADER_SIZE + max(nbody, nv),))
        t = carray(d_ptr, (nwords,), np.float64)[w_time]
        control_step(
            t,
            carray(_as_f64_ptr(words[w_qpos]), (nq,)),
            carray(_as_f64_ptr(words[w_qvel]), (nv,)),
            carray(_as_f64_ptr(words[w_ctrl]), (nu,)),
            carray(_as_f64_ptr(words[w_qfrc]), (nv,)),
            carray(_as_f64_ptr(words[w_xfrc]), (6 * nbody,)),
            ud,
        )

    pointer_type = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_void_p)
    _CFUNC = ctypes.cast(_mjcb_control.address, pointer_type)


# --- encoding a run into userdata --------------------------------------------


@dataclass(frozen=True)
class KernelPorts:
    """Where the kernel reads and writes in one model (indices, not names).

    Attributes:
        piston_qpos: qpos address of the damper's stroke joint.
        piston_dof: dof address of the damper's stroke joint (piston velocity).
        seat_dof: dof whose velocity, plus the floor's, is the seat's absolute
            vertical velocity (skyhook).
        damper_actuator: actuator the damper force is written to (gear +1 on
            the piston joint: it receives ``-F``).
        friction_dof: dof that carries the seat's Coulomb friction.
    """

    piston_qpos: int
    piston_dof: int
    seat_dof: int
    damper_actuator: int
    friction_dof: int


def encode(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    ports: KernelPorts,
    excitation,
    controller: Controller,
    damper: MRDamper,
    friction_n: float = 0.0,
    friction_width: float = 1e-3,
) -> None:
    """Write one run's parameters and initial state into ``data.userdata``."""
    ud = data.userdata
    need = userdata_size(model.nbody, model.nv)
    if ud.size < need:
        raise CallbackError(f"model has nuserdata={ud.size}; the kernel needs {need}")
    check_layout(layout(), model, data)
    ud[:] = 0.0
    ud[MAGIC] = MAGIC_VALUE
    ud[NQ], ud[NV], ud[NU], ud[NBODY] = model.nq, model.nv, model.nu, model.nbody
    ud[DT] = model.opt.timestep
    ud[EXC_KIND] = excitation.kind
    p = excitation.params()
    if len(p) > EXC_NPARAM:
        raise CallbackError(f"excitation has {len(p)} parameters; the kernel holds {EXC_NPARAM}")
    ud[EXC_P : EXC_P + len(p)] = p
    ud[CTL_KIND] = controller.kind
    p = controller.params()
    if len(p) > CTL_NPARAM:
        raise CallbackError(f"controller has {len(p)} parameters; the kernel holds {CTL_NPARAM}")
    ud[CTL_P : CTL_P + len(p)] = p
    n = damper.n_dampers
    ud[FY3 : FY0 + 1] = [n * c for c in damper.fy_coeffs]
    ud[CP3 : CP0 + 1] = [n * c for c in damper.cp_coeffs]
    ud[V_EPS], ud[I_MAX] = damper.v_eps, damper.current_max
    ud[LAG_A] = lag_coefficient(damper.tau_s, model.opt.timestep)
    ud[FRIC_F], ud[FRIC_W] = friction_n, friction_width
    ud[PISTON_QPOS], ud[PISTON_DOF] = ports.piston_qpos, ports.piston_dof
    ud[SEAT_DOF], ud[DAMPER_ACT], ud[FRIC_DOF] = (
        ports.seat_dof,
        ports.damper_actuator,
        ports.friction_dof,
    )
    ud[S_VFLOOR] = excitation.initial_velocity() if excitation.kind != EXC_NONE else 0.0
    ud[FLOOR_MODE] = floor_mode(model)
    if ud[FLOOR_MODE] == FLOOR_DOF:
        ud[FLOOR_COEF : FLOOR_COEF + model.nv] = floor_dof_coefficients(model)
    else:
        ud[FLOOR_COEF : FLOOR_COEF + model.nbody] = model.body_mass


def floor_mode(model: mujoco.MjModel) -> int:
    """FLOOR_DOF when every joint is a slide (the CoM Jacobians are then constant)."""
    slide = mujoco.mjtJoint.mjJNT_SLIDE
    return FLOOR_DOF if all(t == slide for t in model.jnt_type) else FLOOR_BODY


def floor_dof_coefficients(model: mujoco.MjModel) -> np.ndarray:
    """``c = sum_b m_b J_com,b,z``: the generalized floor inertial force is ``-a0 c``.

    Exact for slide-only models, whose Jacobians do not depend on the
    configuration; the result equals applying ``-m_b a0`` at every CoM.
    """
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    jacp = np.zeros((3, model.nv))
    coef = np.zeros(model.nv)
    for b in range(1, model.nbody):
        mujoco.mj_jacBodyCom(model, data, jacp, None, b)
        coef += model.body_mass[b] * jacp[2]
    return coef


def attach_log(data: mujoco.MjData, log: np.ndarray) -> None:
    """Point the kernel's step log at ``log`` (C-contiguous float64, LOG_WIDTH columns)."""
    if log.dtype != np.float64 or log.ndim != 2 or log.shape[1] != LOG_WIDTH:
        raise CallbackError("step log must be a float64 array of shape (n, LOG_WIDTH)")
    if not log.flags.c_contiguous:
        raise CallbackError("step log must be C-contiguous")
    data.userdata[LOG_PTR] = float(log.ctypes.data)
    data.userdata[LOG_CAP] = log.shape[0]
    data.userdata[LOG_N] = 0


def detach_log(data: mujoco.MjData) -> None:
    data.userdata[LOG_PTR] = 0.0
    data.userdata[LOG_CAP] = 0
    data.userdata[LOG_N] = 0


# --- the plain-Python reference ----------------------------------------------


class ReferenceCallback:
    """Plain-Python ``mjcb_control`` for one run, written with the readable objects.

    It serves one ``MjData`` only (it refuses any other) and uses the
    controller's :meth:`~seatmj.controllers.Controller.command` and the
    damper's :meth:`~seatmj.damper.MRDamper.current_for_force`.  Exceptions
    raised inside it are kept in :attr:`error` and re-raised by the runner.
    """

    def __init__(self, data, ports, excitation, controller, damper, friction_n, friction_width):
        self.data = data
        self.ports = ports
        self.excitation = excitation
        self.controller = controller
        self.damper = damper
        self.friction_n = friction_n
        self.friction_width = friction_width
        self.error: BaseException | None = None
        self._lag_a = None
        self._filtered = 0.0
        self._v_floor = excitation.initial_velocity() if excitation.kind != EXC_NONE else 0.0
        self.log: np.ndarray | None = None  # set by the runner with attach_log

    def _floor(self, t: float) -> tuple[float, float]:
        exc = self.excitation
        a0 = float(exc.acceleration(t))
        if exc.kind == EXC_SINE:
            w = 2.0 * math.pi * exc.frequency
            return a0, -exc.amplitude / w * math.cos(w * t)
        if exc.kind == EXC_LOG_SWEEP:
            return a0, self._v_floor
        return a0, 0.0

    def __call__(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        if self.error is not None:
            return
        try:
            self._step(model, data)
        except BaseException as exc:  # kept and re-raised by the runner
            self.error = exc
            raise

    def _step(self, model, data) -> None:
        if data is not self.data and data._address != self.data._address:
            raise CallbackError("reference callback called for another simulation's mjData")
        t = data.time
        dt = model.opt.timestep
        if self._lag_a is None:
            self._lag_a = lag_coefficient(self.damper.tau_s, dt)
        a0, v0 = self._floor(t)
        data.xfrc_applied[1:, 2] = -model.body_mass[1:] * a0  # applied at every CoM
        data.qfrc_applied[:] = 0.0
        p = self.ports
        v = data.qvel[p.piston_dof]
        inputs = ControlInputs(
            time=t,
            stroke=data.qpos[p.piston_qpos],
            v_rel=v,
            v_seat=data.qvel[p.seat_dof] + v0,
            v_floor=v0,
            a_floor=a0,
        )
        desired, current = self.controller.command(inputs)
        if not math.isnan(desired):
            self._filtered += self._lag_a * (desired - self._filtered)
            desired = self._filtered
            current = self.damper.current_for_force(desired, v)
        current = min(max(current, 0.0), self.damper.current_max)
        force = float(self.damper.force(current, v))
        friction = 0.0
        if self.friction_n > 0:
            friction = self.friction_n * math.tanh(data.qvel[p.friction_dof] / self.friction_width)
        if not (math.isfinite(force) and math.isfinite(friction)):
            raise FloatingPointError(f"non-finite damper force {force} at t = {t} s")
        data.ctrl[p.damper_actuator] = -force
        data.qfrc_applied[p.friction_dof] -= friction
        if self.excitation.kind == EXC_LOG_SWEEP:
            self._v_floor = v0 + 0.5 * dt * (a0 + float(self.excitation.acceleration(t + dt)))
        ud = data.userdata
        n = int(ud[LOG_N])
        if self.log is not None:
            if n >= self.log.shape[0]:
                raise CallbackError(ERROR_MESSAGES[ERR_LOG_FULL])
            self.log[n] = (t, a0, v0, desired, current, force)
            ud[LOG_N] = n + 1
