"""Writing one run into its ``mjData.userdata``: ports, parameters, initial state, log.

Every field the compiled step reads is written here, once per run, in the slots
of :mod:`seatmj.kernel.userdata` (the fault and sensor block by
:func:`seatmj.faults.encode`).
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from ..damper import MREA, MRDamper, lag_coefficient
from ..errors import CallbackError
from ..excitation import EXC_NONE
from ..laws import Law
from .abi import check_layout, layout
from .userdata import (
    DMP_FITS,
    DMP_MREA,
    FIELDS,
    FLOOR_BODY,
    FLOOR_DOF,
    LAW_MAX_PARAMS,
    LOG_WIDTH,
    MAGIC_VALUE,
    SENSOR_NAMES,
    Slot,
    refresh_stale_caches,
    userdata_size,
)

_EXC_NPARAM = dict(FIELDS)["EXC_P"]


def encode_law(ud: np.ndarray, law: Law, damper, timestep_s: float) -> None:
    """The law's block: its callback's address, its kind of output, the inputs it reads
    and its parameter block ``p``."""
    p = law.block(damper, timestep_s)
    if len(p) > LAW_MAX_PARAMS:
        raise CallbackError(
            f"control law {law.name} has {len(p)} parameters; the kernel holds {LAW_MAX_PARAMS}"
        )
    ud[Slot.LAW_STEP] = float(law.step_address())
    ud[Slot.LAW_OBSERVER] = float(law.observer_address())
    ud[Slot.LAW_CRASH] = 1.0 if law.crash else 0.0
    ud[Slot.LAW_CURRENT] = 1.0 if law.output == "current" else 0.0
    ud[Slot.LAW_SENSORS] = sum(1 << SENSOR_NAMES.index(s) for s in law.inputs)
    ud[Slot.LAW_P : Slot.LAW_P + len(p)] = p


@dataclass(frozen=True)
class KernelPorts:
    """Where the kernel reads and writes in one model (indices, not names).

    Attributes:
        piston_qpos: qpos address of the damper's stroke joint.
        piston_dof: dof address of the damper's stroke joint (piston velocity).
        seat_dof: dof whose velocity, plus the floor's, is the seat's absolute
            vertical velocity (skyhook).
        damper_actuator: actuator the damper force is written to (gear +1 on
            the piston joint: it receives ``-F``); -1 for a seat without one.
        seat_dof2: a second dof added to the seat's vertical velocity (the
            FLEA in series with the suspension); -1 for none.
        stroke_sign: stroke (compression) = stroke_sign * qpos[piston]; -1 for
            a seat that strokes down its z slide.
        friction_dof: dof that carries the seat's Coulomb friction.
    """

    piston_qpos: int
    piston_dof: int
    seat_dof: int
    damper_actuator: int
    friction_dof: int
    seat_dof2: int = -1
    stroke_sign: float = 1.0
    logged_dof: int = -1

    @classmethod
    def on_joint(
        cls, model: mujoco.MjModel, joint: str, actuator: str | None = None, **kw
    ) -> KernelPorts:
        """Ports of a seat whose one slide ``joint`` is the piston, the seat's own dof
        and the friction dof; ``actuator`` names the damper's (None: no damper)."""
        j = model.joint(joint)
        dof = int(j.dofadr[0])
        act = model.actuator(actuator).id if actuator is not None else -1
        return cls(int(j.qposadr[0]), dof, dof, act, dof, **kw)


def encode(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    ports: KernelPorts,
    excitation,
    controller: Law,
    damper: MRDamper,
    friction_n: float = 0.0,
    friction_width: float = 1e-3,
    extra: dict[int, float] | None = None,
) -> None:
    """Write one run's parameters and initial state into ``data.userdata``.

    ``extra`` holds model-specific entries (end stop, biodynamic occupant)
    by userdata index, as the plant builder provides them.
    """
    ud = data.userdata
    need = userdata_size(model.nbody, model.nv)
    if ud.size < need:
        raise CallbackError(f"model has nuserdata={ud.size}; the kernel needs {need}")
    check_layout(layout(), model, data)
    refresh_stale_caches()
    ud[:] = 0.0
    ud[Slot.MAGIC] = MAGIC_VALUE
    ud[Slot.NQ], ud[Slot.NV], ud[Slot.NU], ud[Slot.NBODY] = (
        model.nq,
        model.nv,
        model.nu,
        model.nbody,
    )
    ud[Slot.DT] = model.opt.timestep
    ud[Slot.EXC_KIND] = excitation.kind
    p = excitation.params()
    if len(p) > _EXC_NPARAM:
        raise CallbackError(f"excitation has {len(p)} parameters; the kernel holds {_EXC_NPARAM}")
    ud[Slot.EXC_P : Slot.EXC_P + len(p)] = p
    encode_law(ud, controller, damper, model.opt.timestep)
    if isinstance(damper, MREA):
        ud[Slot.DMP_KIND] = DMP_MREA
        ud[Slot.MREA_CP] = damper.cp
        ud[Slot.MREA_TAU] = damper.tau_s
        ud[Slot.V_EPS], ud[Slot.I_MAX] = damper.v_eps, min(damper.fy_max_n, 1e30)
    else:
        ud[Slot.DMP_KIND] = DMP_FITS
        n = damper.n_dampers
        ud[Slot.FY3 : Slot.FY0 + 1] = [n * c for c in damper.fy_coeffs]
        ud[Slot.CP3 : Slot.CP0 + 1] = [n * c for c in damper.cp_coeffs]
        ud[Slot.V_EPS], ud[Slot.I_MAX] = damper.v_eps, damper.current_max
    ud[Slot.LAG_A] = lag_coefficient(damper.tau_s, model.opt.timestep)
    ud[Slot.FRIC_F], ud[Slot.FRIC_W] = friction_n, friction_width
    ud[Slot.PISTON_QPOS], ud[Slot.PISTON_DOF] = ports.piston_qpos, ports.piston_dof
    ud[Slot.SEAT_DOF], ud[Slot.DAMPER_ACT], ud[Slot.FRIC_DOF] = (
        ports.seat_dof,
        ports.damper_actuator,
        ports.friction_dof,
    )
    ud[Slot.SEAT_DOF2] = ports.seat_dof2
    ud[Slot.STROKE_SIGN] = ports.stroke_sign
    ud[Slot.LOGGED_DOF] = ports.logged_dof if ports.logged_dof >= 0 else ports.piston_dof
    for index, value in (extra or {}).items():
        ud[index] = value
    ud[Slot.S_VFLOOR] = excitation.initial_velocity() if excitation.kind != EXC_NONE else 0.0
    ud[Slot.FLOOR_MODE] = floor_mode(model)
    if ud[Slot.FLOOR_MODE] == FLOOR_DOF:
        ud[Slot.FLOOR_COEF : Slot.FLOOR_COEF + model.nv] = floor_dof_coefficients(model)
    else:
        ud[Slot.FLOOR_COEF : Slot.FLOOR_COEF + model.nbody] = model.body_mass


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
    data.userdata[Slot.LOG_PTR] = float(log.ctypes.data)
    data.userdata[Slot.LOG_CAP] = log.shape[0]
    data.userdata[Slot.LOG_N] = 0


def detach_log(data: mujoco.MjData) -> None:
    data.userdata[Slot.LOG_PTR] = 0.0
    data.userdata[Slot.LOG_CAP] = 0
    data.userdata[Slot.LOG_N] = 0
