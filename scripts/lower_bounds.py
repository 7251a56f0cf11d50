"""Print ``name==version`` for the lower bound (``>=``) of each named dependency in
pyproject.toml, for CI's lower-bound run: ``python scripts/lower_bounds.py mujoco numba``."""

from __future__ import annotations

import re
import sys
from pathlib import Path

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    import tomli as tomllib


def lower_bounds(names: list[str]) -> list[str]:
    project = tomllib.loads((Path(__file__).parents[1] / "pyproject.toml").read_text())["project"]
    found = {}
    for dep in project["dependencies"]:
        m = re.match(r"^([A-Za-z0-9_.-]+)\s*(?:\[[^]]*\])?\s*([^;]*)", dep)
        if m and m.group(1) in names:
            low = re.search(r">=\s*([0-9][^,\s]*)", m.group(2))
            if low is None:
                raise SystemExit(f"{m.group(1)} has no lower bound in pyproject.toml")
            found[m.group(1)] = f"{m.group(1)}=={low.group(1)}"
    missing = [n for n in names if n not in found]
    if missing:
        raise SystemExit(f"not dependencies in pyproject.toml: {', '.join(missing)}")
    return [found[n] for n in names]


if __name__ == "__main__":
    print(" ".join(lower_bounds(sys.argv[1:])))
