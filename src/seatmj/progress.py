"""A minimal progress bar: drawn on a terminal's stderr, silent otherwise."""

from __future__ import annotations

import sys
import time


class Progress:
    """Callable ``progress(done, total)`` that redraws one stderr line on a TTY."""

    def __init__(self, label: str, enabled: bool = True, stream=None) -> None:
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = enabled and hasattr(self.stream, "isatty") and self.stream.isatty()
        self.label = label
        self.t0 = time.perf_counter()

    def __call__(self, done: int, total: int) -> None:
        if not self.enabled:
            return
        width = 30
        filled = round(width * done / max(total, 1))
        elapsed = time.perf_counter() - self.t0
        bar = "#" * filled + "-" * (width - filled)
        end = "\n" if done >= total else ""
        self.stream.write(f"\r{self.label} [{bar}] {done}/{total} {elapsed:5.1f} s{end}")
        self.stream.flush()
