"""Writing results so that an interrupted run never leaves a file that looks complete.

Every file is written to a temporary name in the same folder and renamed into
place (``os.replace`` is atomic on POSIX).  A result set writes its JSON
summary last and removes a stale one first, so a summary on disk always
belongs to a finished run.
"""

from __future__ import annotations

import json
import math
import os
import tempfile
from collections.abc import Callable
from pathlib import Path

import numpy as np

from .errors import SeatmjError


def prepare_output_dir(out_dir: Path, marker: str) -> Path:
    """Create ``out_dir`` (clear error if impossible) and remove a stale ``marker`` file."""
    out = Path(out_dir)
    try:
        out.mkdir(parents=True, exist_ok=True)
        probe = tempfile.NamedTemporaryFile(dir=out, prefix=".write-test-", delete=True)
        probe.close()
        (out / marker).unlink(missing_ok=True)
    except OSError as exc:
        raise SeatmjError(f"cannot write to output folder {out}: {exc.strerror or exc}") from None
    return out


def atomic_write(path: Path, write: Callable[[Path], None]) -> Path:
    """Call ``write(tmp_path)``, then rename ``tmp_path`` to ``path``."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".part")
    os.close(fd)
    tmp_path = Path(tmp)
    try:
        write(tmp_path)
        os.chmod(tmp_path, 0o644)  # mkstemp creates 0600
        os.replace(tmp_path, path)
    except BaseException:
        tmp_path.unlink(missing_ok=True)
        raise
    return path


def _jsonable(obj):
    if isinstance(obj, dict):
        return {str(k): _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _jsonable(obj.tolist())
    if isinstance(obj, (np.floating, float)):
        value = float(obj)
        return None if math.isnan(value) or math.isinf(value) else value
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, (np.bool_,)):
        return bool(obj)
    if isinstance(obj, Path):
        return str(obj)
    return obj


def write_json(path: Path, payload: dict) -> Path:
    """Write ``payload`` as indented JSON (numpy values converted, nan -> null)."""
    text = json.dumps(_jsonable(payload), indent=2) + "\n"
    return atomic_write(path, lambda p: p.write_text(text))


def write_csv(path: Path, header: list[str], columns: list[np.ndarray]) -> Path:
    """Write equal-length columns as CSV with a one-line header."""
    table = np.column_stack([np.asarray(c, dtype=float) for c in columns])

    def write(p: Path) -> None:
        np.savetxt(p, table, delimiter=",", header=",".join(header), comments="", fmt="%.10g")

    return atomic_write(path, write)


def save_figure(fig, path: Path) -> Path:
    """Save a matplotlib figure atomically (format from ``path``'s suffix)."""
    fmt = Path(path).suffix.lstrip(".") or "png"
    return atomic_write(path, lambda p: fig.savefig(p, format=fmt, dpi=120))
