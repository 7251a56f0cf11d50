"""The control laws' former home: they live in :mod:`seatmj.laws` (one module per family).

Kept so that existing imports (``from seatmj.controllers import Skyhook``) work.
"""

from __future__ import annotations

from .laws import *  # noqa: F403
from .laws import CRASH, VIBRATION, names

VIBRATION_CONTROLLERS = names(VIBRATION)
CRASH_CONTROLLERS = names(CRASH)
