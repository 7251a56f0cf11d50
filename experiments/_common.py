"""Shared bits of the experiment scripts: argument parsing and output folders."""

from __future__ import annotations

import argparse
from pathlib import Path


def parser(description: str, default_out: str) -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(description=description)
    ap.add_argument("--out", type=Path, default=Path("out") / default_out, help="output folder")
    ap.add_argument("--quiet", action="store_true", help="no progress output")
    return ap


def pct(x: float | None) -> str:
    return "   n/a" if x is None else f"{100 * x:5.1f}%"
