"""The C-ABI part of the kernel: the run table and the ``mjcb_control`` build.

MuJoCo calls ``mjcb_control(const mjModel*, mjData*)``.  The compiled callback
reads nothing of the ``mjData`` struct itself: each run registers, for the
duration of a batch (:func:`registered`), one row of a process-global run
table with the ``mjData*`` it steps (``MjData._address``), the addresses of
the arrays the step touches (``data.qpos.ctypes.data`` and the like: what the
bindings document, stable for the ``MjData``'s lifetime) and the address of
its run block (:mod:`seatmj.kernel.block`).  The callback finds its row by the
``mjData*`` it is given, runs :func:`seatmj.kernel.step.control_step` on those
arrays, advances the block's clock by one timestep and counts the call.

An ``mjData`` with no row (not a seatmj run) is left alone and not counted: the
run's proof (:meth:`seatmj.simulation.Simulation.step` compares the count with
the steps taken) then fails loudly instead of returning numbers from a run
whose forces were never applied.

Time comes from the block's clock, set from ``mjData.time`` before each batch
and advanced as MuJoCo advances time (``time += timestep``, bit for bit, for
the Euler-family integrators the seat models use: one callback per step).
"""

from __future__ import annotations

import ctypes
import threading
from contextlib import contextmanager

import llvmlite.binding as llvm
import mujoco
import numpy as np
from numba import carray, cfunc, types

from ..errors import CallbackError
from .block import (
    FAULT_BLOCK_SIZE,
    HEADER_SIZE,
    LAYOUT_KEY,
    MAGIC_VALUE,
    Slot,
    refresh_stale_caches,
)
from .intrinsics import RUN_TABLE_SYMBOL, as_f64_ptr, pointer_value, run_table
from .step import control_step

# --- the run table ------------------------------------------------------------------

MAX_RUNS = 256
"""Runs that can step at once in one process (threads of a sweep, a study's runs)."""

# one row per run: the mjData address (0: free), then the array and block addresses
ROW_FIELDS = ("DATA", "QPOS", "QVEL", "CTRL", "QFRC", "XFRC", "QFC", "BLOCK")
ROW_DATA, ROW_QPOS, ROW_QVEL, ROW_CTRL, ROW_QFRC, ROW_XFRC, ROW_QFC, ROW_BLOCK = range(
    len(ROW_FIELDS)
)
ROW_WIDTH = len(ROW_FIELDS)

# word 0 of the table: rows in use are all below this index (the callback scans no further)
_TABLE = np.zeros(1 + MAX_RUNS * ROW_WIDTH, dtype=np.int64)
_TABLE_LOCK = threading.Lock()
_INTEGRATORS = {
    int(mujoco.mjtIntegrator.mjINT_EULER),
    int(mujoco.mjtIntegrator.mjINT_IMPLICIT),
    int(mujoco.mjtIntegrator.mjINT_IMPLICITFAST),
}


def _row(index: int) -> np.ndarray:
    start = 1 + index * ROW_WIDTH
    return _TABLE[start : start + ROW_WIDTH]


def _addresses(data: mujoco.MjData, block: np.ndarray) -> list[int]:
    arrays = (data.qpos, data.qvel, data.ctrl, data.qfrc_applied, data.xfrc_applied)
    arrays += (data.qfrc_constraint,)
    return [int(data._address)] + [int(a.ctypes.data) for a in arrays] + [int(block.ctypes.data)]


def check_block(model: mujoco.MjModel, block: np.ndarray) -> None:
    """Raise unless ``block`` is a run block ``encode`` wrote for ``model``."""
    if block.dtype != np.float64 or block.ndim != 1 or not block.flags.c_contiguous:
        raise CallbackError("a run block must be a C-contiguous float64 vector")
    if block.size < HEADER_SIZE + max(model.nbody, model.nv) + FAULT_BLOCK_SIZE:
        raise CallbackError("the run block is too small for this model")
    if block[Slot.MAGIC] != MAGIC_VALUE:
        raise CallbackError("the run block was not written by kernel.encode")
    if int(model.opt.integrator) not in _INTEGRATORS:
        raise CallbackError(
            "the compiled kernel runs once per step: use the Euler, implicit or implicitfast "
            f"integrator (the model has {mujoco.mjtIntegrator(model.opt.integrator).name})"
        )


@contextmanager
def registered(model: mujoco.MjModel, data: mujoco.MjData, block: np.ndarray):
    """Register ``data`` and its run ``block`` in the run table for the ``with`` block.

    Sets the block's clock to ``data.time``.  The row is written with its key
    (the ``mjData`` address) last and freed with the key first, so the callback
    in another thread never reads a half-written row.

    Raises:
        CallbackError: the block does not fit the model, ``data`` is being
            stepped by another run already, or the table is full.
    """
    check_block(model, block)
    row_values = _addresses(data, block)
    with _TABLE_LOCK:
        used = int(_TABLE[0])
        keys = [int(_row(i)[ROW_DATA]) for i in range(used)]
        if row_values[0] in keys:
            raise CallbackError("this MjData is being stepped by another run")
        free = next((i for i, k in enumerate(keys) if k == 0), used)
        if free >= MAX_RUNS:
            raise CallbackError(f"more than {MAX_RUNS} runs stepping at once in one process")
        block[Slot.CLOCK] = data.time
        row = _row(free)
        row[1:] = row_values[1:]
        row[ROW_DATA] = row_values[0]
        _TABLE[0] = max(used, free + 1)
    try:
        yield
    finally:
        with _TABLE_LOCK:
            row[ROW_DATA] = 0
            row[1:] = 0
            used = int(_TABLE[0])
            while used and _row(used - 1)[ROW_DATA] == 0:
                used -= 1
            _TABLE[0] = used


def registered_runs() -> int:
    """Rows in use in the run table (0 when no run is stepping)."""
    with _TABLE_LOCK:
        return sum(1 for i in range(int(_TABLE[0])) if _row(i)[ROW_DATA] != 0)


# --- the callback --------------------------------------------------------------------

_CFUNC = None
_BUILD_LOCK = threading.Lock()
_TABLE_SIZE = _TABLE.size
llvm.add_symbol(RUN_TABLE_SYMBOL, int(_TABLE.ctypes.data))  # the table, for compiled code


def kernel_fingerprint() -> str:
    """:data:`~seatmj.kernel.block.LAYOUT_KEY` (the layout and every kernel source) as
    hex: part of the cached callback's name, so a changed kernel is compiled afresh."""
    return f"{LAYOUT_KEY:08x}"


def compiled_callback():
    """The compiled ``mjcb_control`` (a ctypes function pointer), built once per process
    (numba's cache: ~1 s saved in every process after the first)."""
    with _BUILD_LOCK:
        if _CFUNC is None:
            refresh_stale_caches()
            _build_cfunc()
    return _CFUNC


def _mjcb_control(m_ptr, d_ptr):
    """The callback: find this ``mjData``'s row, run the control step on its arrays."""
    table = carray(run_table(), (_TABLE_SIZE,))
    key = pointer_value(d_ptr)
    used = table[0]
    row = -1
    for i in range(used):
        if table[1 + i * ROW_WIDTH + ROW_DATA] == key:
            row = 1 + i * ROW_WIDTH
            break
    if row < 0:
        return  # not a seatmj run: leave this mjData alone (and count nothing)
    block_ptr = as_f64_ptr(table[row + ROW_BLOCK])
    head = carray(block_ptr, (HEADER_SIZE,))
    if head[Slot.MAGIC] != MAGIC_VALUE:
        return
    nq, nv = int(head[Slot.NQ]), int(head[Slot.NV])
    nu, nbody = int(head[Slot.NU]), int(head[Slot.NBODY])
    ud = carray(block_ptr, (HEADER_SIZE + max(nbody, nv) + FAULT_BLOCK_SIZE,))
    t = ud[Slot.CLOCK]
    control_step(
        t,
        carray(as_f64_ptr(table[row + ROW_QPOS]), (nq,)),
        carray(as_f64_ptr(table[row + ROW_QVEL]), (nv,)),
        carray(as_f64_ptr(table[row + ROW_CTRL]), (nu,)),
        carray(as_f64_ptr(table[row + ROW_QFRC]), (nv,)),
        carray(as_f64_ptr(table[row + ROW_XFRC]), (6 * nbody,)),
        ud,
        carray(as_f64_ptr(table[row + ROW_QFC]), (nv,)),
    )
    ud[Slot.CLOCK] = t + ud[Slot.DT]
    ud[Slot.CALLS] += 1.0


def _build_cfunc() -> None:
    global _CFUNC
    _mjcb_control.__qualname__ = f"_mjcb_control_{kernel_fingerprint()}"  # the cache's name
    compiled = cfunc(types.void(types.voidptr, types.voidptr), cache=True, error_model="numpy")(
        _mjcb_control
    )
    pointer_type = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_void_p)
    _CFUNC = ctypes.cast(compiled.address, pointer_type)
