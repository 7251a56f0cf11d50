"""A sweep point's start near its periodic steady state: the linearized seat's
response at the drive frequency (``SweepSettings.start = "linear"``).

From rest, a stepped-sine point spends 8-13 s simulated letting the SH-60 seat's
lightly damped rocking modes decay.  Started from the steady state of the seat
linearized about its static equilibrium, only the difference between the
nonlinear and the linear steady state has to decay.

**Linearization** (:func:`forced_linearization`): the same as
:func:`seatmj.modes.modal_analysis` (``mujoco.mjd_transitionFD`` of the
discrete-time step about ``plant.qpos0``, rollers rolling:
:func:`seatmj.modes.linearization_model`), giving ``x+ = A x + B u`` on the
state ``x = (qpos tangent, qvel, act)``; the floor-frame forcing column
``b_floor`` (the kernel's ``-m_b a0`` at every body's centre of mass, per unit
``a0``, by central differences of one step) and the damper actuator's column
``b_damper`` (per newton of the damper's resisting force ``F``, the kernel
writing ``ctrl = -F``; ``mjd_transitionFD``'s control column).

**Steady state** (:func:`linear_steady_state`): with ``a0 = Im(A0 z^k)``,
``z = exp(i w dt)``, the discrete-time system's periodic response is
``x_k = Im(X z^k)``, ``X = (z I - A - c_eq b_damper e_v^T)^-1 b_floor A0``, ``e_v``
picking the piston velocity.  The MR damper, which the linearization does not
see (its force comes from the control callback), enters as a complex
equivalent damping ``c_eq = F1 / V``: the fundamental ``F1`` of the law's force
over one period of the harmonic piston velocity ``V`` and seat velocity
(describing function, :func:`damper_fundamental`: field off and constant
current, the Bingham ``tanh`` force; skyhook, the switched desired force
through the damper's lag, clipped to the semi-active range), iterated to a
fixed point from the force's slope at v = 0 (``damper_linear_damping``).
Where that linear response would load a roller contact's normal force by more
than ``LIFT_OFF_RATIO`` of its static value (:func:`contact_load_ratio`) the
sweep starts the point from rest instead: near lift-off the seat can rattle and
has more than one periodic response, and the start would pick the branch.  The
state at the point's start ``t0`` is ``Im(X exp(i w t0))``, the tangent
displacement mapped back to ``qpos`` by ``mujoco.mj_integratePos``.

What it leaves out: the rollers' friction (it slips in the sweeps: a force of
fixed size, not a stiffness) and their clearance, the damper's lag state and
the skyhook law's switching transient.  None of it is assumed: the sweep's
settling rule still decides when the point is done; a worse start only costs
time.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from .errors import SimulationError
from .laws import ConstantCurrent, FieldOff, Skyhook
from .models import Plant
from .modes import _check_warnings, damper_linear_damping, linearization_model

FORCE_EPS = 1e-4
"""Central-difference step of the floor-forcing column [m/s^2] (a velocity change of
~1e-8 m/s per step, like ``mjd_transitionFD``'s state step; the damper's column is
``mjd_transitionFD``'s control column)."""
DF_SAMPLES = 64
"""Phases per period in the describing function [-]."""
DF_ITERATIONS = 40
"""Most fixed-point iterations of the equivalent damping [-]."""
DF_RTOL = 1e-4
"""Relative change of the equivalent damping that ends the iteration [-]."""
LIFT_OFF_RATIO = 0.5
"""Largest :func:`contact_load_ratio` at which a point starts from the linear steady
state; above it the point starts from rest [-].  Where the linear response comes
near lifting a roller off its column the nonlinear seat can have more than one
periodic response (rattle across the clearance), and a start near the linear one
can settle on another branch than the start from rest (by up to 27 points on a
Table 4.1 entry, front-pan |T| 0.33 against 1.80 at 6 Hz): on the whole Table 4.1
without this guard (``benchmarks/bench_table41.py --conditions all --variants
new,new-linear``) the points that did so had ratios 0.79-1.09, while others up to
16 did not; 0.5 keeps a margin (38 % of the table's grid points start from rest).
With it every entry is within 0.003 point of the start from rest."""


@dataclass(frozen=True)
class ForcedLinearization:
    """The seat's discrete-time linearization with its forcing columns."""

    model: mujoco.MjModel
    qpos0: np.ndarray
    a: np.ndarray  # (2 nv + na)^2 transition matrix
    b_floor: np.ndarray  # response to a unit floor acceleration [1 / (m/s^2)]
    b_damper: np.ndarray | None  # response to a unit damper force [1 / N]; None: no damper
    piston_dof: int
    damper_actuator: int
    seat_dofs: tuple[int, ...]  # the law's seat velocity: their qvel plus the floor's

    @property
    def nv(self) -> int:
        return self.model.nv


def forced_linearization(
    plant: Plant, eps: float = 1e-8, rollers: str = "rolling"
) -> ForcedLinearization:
    """Linearize ``plant`` about its static equilibrium with its forcing columns.

    Steps MuJoCo without the control callback: call it outside any run
    (:func:`seatmj.sweep.run_sweep` calls it before its threads start)."""
    m = linearization_model(plant.model, rollers)
    if not np.all(np.isfinite(plant.qpos0)):
        raise SimulationError(f"the {plant.name} seat has no finite static equilibrium")
    d = mujoco.MjData(m)
    d.qpos[:] = plant.qpos0
    mujoco.mj_forward(m, d)
    nv, na = m.nv, m.na
    n = 2 * nv + na
    a = np.zeros((n, n))
    b = np.zeros((n, m.nu)) if m.nu else None
    mujoco.mjd_transitionFD(m, d, eps, True, a, b, None, None)
    _check_warnings(d, plant.name)
    masses = m.body_mass.copy()

    def floor(data: mujoco.MjData, s: float) -> None:
        data.xfrc_applied[:, 2] = -masses * s
        data.xfrc_applied[0, 2] = 0.0

    b_floor = _step_column(m, d, floor)
    ports = plant.ports
    b_damper = None
    if ports.damper_actuator >= 0 and b is not None:
        b_damper = -b[:, ports.damper_actuator]  # ctrl = -F
    seat = [ports.seat_dof] + ([ports.seat_dof2] if ports.seat_dof2 >= 0 else [])
    if not (np.all(np.isfinite(a)) and np.all(np.isfinite(b_floor))):
        raise SimulationError(f"the {plant.name} seat's linearization is not finite")
    return ForcedLinearization(
        m,
        plant.qpos0.copy(),
        a,
        b_floor,
        b_damper,
        ports.piston_dof,
        ports.damper_actuator,
        tuple(seat),
    )


def _step_column(m: mujoco.MjModel, d0: mujoco.MjData, apply, h: float = FORCE_EPS) -> np.ndarray:
    """Central difference of one step's next state (tangent, qvel, act) in an input."""
    nv = m.nv
    out = []
    for s in (h, -h):
        d = mujoco.MjData(m)
        mujoco.mj_copyData(d, m, d0)
        apply(d, s)
        mujoco.mj_step(m, d)
        _check_warnings(d, "linearized")
        dq = np.zeros(nv)
        mujoco.mj_differentiatePos(m, dq, 1.0, d0.qpos, d.qpos)
        out.append(np.concatenate([dq, d.qvel, d.act]))
    return (out[0] - out[1]) / (2.0 * h)


def damper_fundamental(
    controller, damper, v_piston: complex, v_seat: complex, omega: float
) -> complex | None:
    """Complex amplitude (``f(t) = Im(F1 e^{i w t})``) of the damper's resisting force's
    fundamental for harmonic piston and absolute seat velocities; None: a law this
    describing function does not know (the caller keeps the slope at v = 0)."""
    theta = 2.0 * np.pi * np.arange(DF_SAMPLES) / DF_SAMPLES
    rot = np.exp(1j * theta)
    v = np.imag(v_piston * rot)
    if isinstance(controller, FieldOff | ConstantCurrent):
        current = controller.current_a if isinstance(controller, ConstantCurrent) else 0.0
        force = damper.force(min(current, damper.current_max), v)
    elif isinstance(controller, Skyhook):
        vs = np.imag(v_seat * rot)
        desired = np.where(vs * v >= 0.0, controller.c_sky * vs, 0.0)
        if damper.tau_s > 0:  # the first-order lag on the periodic desired force
            k = np.fft.fftfreq(DF_SAMPLES, 1.0 / DF_SAMPLES)
            desired = np.real(
                np.fft.ifft(np.fft.fft(desired) / (1.0 + 1j * k * omega * damper.tau_s))
            )
        lo = np.abs(damper.force(0.0, v))
        hi = np.abs(damper.force(damper.current_max, v))
        active = desired * v > 0.0
        force = np.sign(v) * np.where(active, np.clip(np.abs(desired), lo, hi), lo)
    else:
        return None
    return complex(2j / DF_SAMPLES * np.sum(force * np.conj(rot)))


def linear_steady_state(
    lin: ForcedLinearization,
    frequency_hz: float,
    amplitude: float,
    controller=None,
    damper=None,
    t0: float = 0.0,
) -> tuple[tuple[np.ndarray, np.ndarray, np.ndarray], dict]:
    """The linearized seat's periodic state at ``t0`` under ``a0 = A sin(2 pi f t)``
    (``seatmj.excitation.Sine``), floor frame: ``((qpos, qvel, act), info)``, info
    holding the equivalent damping ``c_eq`` [N s/m, complex] and its iterations."""
    m = lin.model
    nv = m.nv
    n = lin.a.shape[0]
    w = 2.0 * np.pi * frequency_hz
    z = np.exp(1j * w * m.opt.timestep)
    base = z * np.eye(n) - lin.a
    rhs = lin.b_floor * amplitude
    c_eq = 0j
    iterations = 0
    if lin.b_damper is not None and damper is not None:
        current = getattr(controller, "current_a", 0.0)
        c_eq = complex(damper_linear_damping(damper, min(current, damper.current_max)))
    iv = nv + lin.piston_dof
    v0 = amplitude / (1j * w)  # the floor's zero-mean velocity, Im(v0 e^{i w t})

    def solve(c: complex) -> np.ndarray:
        mat = base.astype(complex)
        if c:
            mat[:, iv] -= c * lin.b_damper  # x+ = A x + b_damper F, F = c v
        return np.linalg.solve(mat, rhs)

    x = solve(c_eq)
    if lin.b_damper is not None and damper is not None:
        while iterations < DF_ITERATIONS:
            iterations += 1
            vp = x[iv]
            if abs(vp) < 1e-12:
                break
            vs = v0 + sum(x[nv + j] for j in lin.seat_dofs)
            f1 = damper_fundamental(controller, damper, vp, vs, w)
            if f1 is None:
                break
            c_new = f1 / vp
            change = abs(c_new - c_eq) / max(abs(c_new), 1e-9)
            c_eq = 0.5 * (c_eq + c_new)
            x = solve(c_eq)
            if change < DF_RTOL:
                break
    x0 = np.imag(x * np.exp(1j * w * t0))
    qpos = lin.qpos0.copy()
    mujoco.mj_integratePos(m, qpos, x0[:nv].copy(), 1.0)
    qvel = x0[nv : 2 * nv].copy()
    act = x0[2 * nv :].copy()
    if not (np.all(np.isfinite(qpos)) and np.all(np.isfinite(qvel))):
        raise SimulationError("the linearized steady state is not finite")
    return (qpos, qvel, act), {"c_eq": c_eq, "iterations": iterations, "amplitude": x}


def contact_load_ratio(lin: ForcedLinearization, info: dict, amplitude: float) -> float:
    """Largest ratio, over the contacts closed at the equilibrium, of the linearized
    steady state's normal-force amplitude to the static normal force [-]: at 1 or more
    the linear response would lift a roller off its column (the seat would rattle
    across the clearance, which no linearization holds); 0 without contacts.

    The normal forces are the constraint forces of ``mj_forward`` on the
    linearization model, differenced along the steady state's in-phase and
    quadrature directions (state, floor forcing and equivalent damper force)."""
    m = lin.model
    nv = m.nv
    d0 = mujoco.MjData(m)
    d0.qpos[:] = lin.qpos0
    mujoco.mj_forward(m, d0)
    rows = [int(d0.contact[i].efc_address) for i in range(d0.ncon)]
    rows = [r for r in rows if r >= 0]
    if not rows:
        return 0.0
    f0 = np.abs(np.array([d0.efc_force[r] for r in rows]))
    x = info["amplitude"]
    c_eq = info["c_eq"]
    iv = nv + lin.piston_dof
    scale = 1e-6 / max(float(np.max(np.abs(x[:nv]))), 1e-12)
    masses = m.body_mass.copy()
    masses[0] = 0.0

    def normal(dx: np.ndarray, a0: float, force: float) -> np.ndarray:
        d = mujoco.MjData(m)
        d.qpos[:] = lin.qpos0
        mujoco.mj_integratePos(m, d.qpos, dx[:nv].copy(), 1.0)
        d.qvel[:] = dx[nv : 2 * nv]
        d.act[:] = dx[2 * nv :]
        d.xfrc_applied[:, 2] = -masses * a0
        if lin.b_damper is not None and lin.damper_actuator >= 0:
            d.ctrl[lin.damper_actuator] = -force
        mujoco.mj_forward(m, d)
        if d.ncon != d0.ncon:
            return np.full(len(rows), np.nan)
        return np.array([d.efc_force[r] for r in rows])

    parts = []
    for part, a0 in ((np.real, amplitude), (np.imag, 0.0)):
        dx = scale * part(x)
        force = scale * float(part(c_eq * x[iv]))
        plus = normal(dx, scale * a0, force)
        minus = normal(-dx, -scale * a0, -force)
        parts.append((plus - minus) / (2.0 * scale))
    amp = np.hypot(parts[0], parts[1])
    if not np.all(np.isfinite(amp)):
        return math.inf
    return float(np.max(amp / np.maximum(f0, 1e-12)))


__all__ = [
    "ForcedLinearization",
    "contact_load_ratio",
    "damper_fundamental",
    "forced_linearization",
    "linear_steady_state",
]
