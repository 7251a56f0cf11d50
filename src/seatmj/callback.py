"""Installing MuJoCo's process-global ``mjcb_control`` safely.

``mujoco.set_mjcb_control`` sets one pointer for the whole process.  Runs use
:func:`installed`, a context manager that

* restores whatever callback was there before, even when the run raises;
* lets several runs in threads share the *compiled* kernel (it keeps every
  run's parameters in that run's own block, :mod:`seatmj.kernel.block`), counting them;
* refuses to install a different callback while another run holds one, so
  two simulations can never share a controller by accident.
"""

from __future__ import annotations

import threading
from collections.abc import Iterator
from contextlib import contextmanager

import mujoco

from .errors import CallbackError

_lock = threading.Lock()
_holder: object | None = None  # the callback seatmj installed
_count = 0  # runs currently inside installed(_holder)
_previous: object | None = None  # what was installed before seatmj's


@contextmanager
def installed(callback) -> Iterator[None]:
    """Install ``callback`` as ``mjcb_control`` for the ``with`` block.

    Raises:
        CallbackError: another run holds a different callback.
    """
    global _holder, _count, _previous
    with _lock:
        if _count and _holder is not callback:
            raise CallbackError(
                "another simulation holds a different mjcb_control; "
                "runs with different callbacks cannot overlap"
            )
        if _count == 0:
            _previous = mujoco.get_mjcb_control()
            mujoco.set_mjcb_control(callback)
            _holder = callback
        _count += 1
    try:
        yield
    finally:
        with _lock:
            _count -= 1
            if _count == 0:
                mujoco.set_mjcb_control(_previous)
                _holder = None
                _previous = None
