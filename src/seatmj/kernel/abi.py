"""The C-ABI part of the kernel: ``mjData`` field offsets and the ``mjcb_control`` build.

MuJoCo calls ``mjcb_control(const mjModel*, mjData*)``.  The compiled callback
finds the arrays it needs through their pointers in the ``mjData`` struct, at
byte offsets discovered once per process (:func:`discover_layout`) and checked
on every model (:func:`check_layout`), and reads the run's own parameters from
``mjData.userdata`` (:mod:`seatmj.kernel.userdata`).  It then calls
:func:`seatmj.kernel.step.control_step`, and that calls the run's law through
the function pointer stored in its userdata (:func:`seatmj.kernel.intrinsics.call_law`).
"""

from __future__ import annotations

import ctypes
import threading
from dataclasses import dataclass

import mujoco
import numpy as np
from numba import carray, cfunc, types

from ..errors import CallbackError
from .intrinsics import as_f64_ptr
from .step import control_step
from .userdata import FAULT_BLOCK_SIZE, HEADER_SIZE, MAGIC_VALUE, Slot, refresh_stale_caches

# --- mjData field offsets ----------------------------------------------------

_POINTER_FIELDS = (
    "qpos",
    "qvel",
    "ctrl",
    "qfrc_applied",
    "xfrc_applied",
    "userdata",
    "qfrc_constraint",
)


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
    qfrc_constraint: int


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
    sentinel = 1234.56789012345
    data.time = sentinel
    pattern = np.frombuffer(np.float64(sentinel).tobytes(), dtype=np.uint64)[0]
    # scan forward in small chunks and stop at the first hit: reading past the
    # end of the struct could touch unmapped memory.  A chunk ends at most 127
    # words after time, inside the 128-word window read below (1024-word chunks
    # read up to ~400 words past time, beyond the end of mjData in 4.1: a
    # segfault where the struct's page-rounded mmap is followed by an unmapped
    # page, as in a thread's malloc arena -- seen in Dask workers)
    chunk, limit = 128, 1 << 17  # words; mjData's header (solver statistics) is ~20k words
    time_word = -1
    for start in range(0, limit, chunk):
        hits = np.flatnonzero(_words(base + 8 * start, chunk) == pattern)
        if hits.size:
            time_word = start + int(hits[0])
            break
    if time_word < 0:
        raise CallbackError("cannot locate mjData.time in this MuJoCo build")
    data.time = 0.25  # the sentinel must not be found twice
    if _words(base + 8 * time_word, 1)[0] == pattern:
        raise CallbackError("cannot locate mjData.time in this MuJoCo build")
    # the array pointers follow time in the struct (mjdata.h, ~180 words in 4.0):
    # qfrc_constraint is the 100th word after time, so 128 words suffice and
    # stay inside the struct
    window = _words(base + 8 * time_word, 128)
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
            continue  # an empty array aliases the next field; the kernel never touches it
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
            refresh_stale_caches()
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
    w_qfc = lay.qfrc_constraint // 8
    nwords = max(w_ud, w_qfc) + 1

    @cfunc(types.void(types.voidptr, types.voidptr), error_model="numpy")
    def _mjcb_control(m_ptr, d_ptr):
        words = carray(d_ptr, (nwords,), np.int64)
        ud_ptr = as_f64_ptr(words[w_ud])
        if carray(ud_ptr, (1,))[0] != MAGIC_VALUE:
            return  # not a seatmj run: leave this mjData alone
        head = carray(ud_ptr, (HEADER_SIZE,))
        nq, nv = int(head[Slot.NQ]), int(head[Slot.NV])
        nu, nbody = int(head[Slot.NU]), int(head[Slot.NBODY])
        ud = carray(ud_ptr, (HEADER_SIZE + max(nbody, nv) + FAULT_BLOCK_SIZE,))
        t = carray(d_ptr, (nwords,), np.float64)[w_time]
        control_step(
            t,
            carray(as_f64_ptr(words[w_qpos]), (nq,)),
            carray(as_f64_ptr(words[w_qvel]), (nv,)),
            carray(as_f64_ptr(words[w_ctrl]), (nu,)),
            carray(as_f64_ptr(words[w_qfrc]), (nv,)),
            carray(as_f64_ptr(words[w_xfrc]), (6 * nbody,)),
            ud,
            carray(as_f64_ptr(words[w_qfc]), (nv,)),
        )

    pointer_type = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_void_p)
    _CFUNC = ctypes.cast(_mjcb_control.address, pointer_type)
