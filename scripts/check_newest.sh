#!/usr/bin/env bash
# Try the newest releases of the dependencies that can break seatmj (MuJoCo, numba,
# rerun-sdk), beyond pyproject.toml's upper bounds, in a scratch virtual environment:
# install them, then run the smoke subset (the main job, one crash drop, the callback's
# proof). Run it when a dependency publishes a release, before a user meets it; raise
# the bound in pyproject.toml (and refresh constraints.txt) once the whole suite passes.
#
#   bash scripts/check_newest.sh            # scratch venv in a temporary folder
#   KEEP=1 bash scripts/check_newest.sh     # keep the venv and outputs (path printed)
#
# Prints the versions it got and one PASS/FAIL line per check; exits 1 if any failed.
set -uo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
scratch=$(mktemp -d)
[ "${KEEP:-0}" = 1 ] || trap 'rm -rf "$scratch"' EXIT
python3 -m venv "$scratch/venv"
# shellcheck disable=SC1091
. "$scratch/venv/bin/activate"
python -m pip install --quiet --upgrade pip
# the project's other dependencies as its bounds allow, then the three beyond their bounds
python -m pip install --quiet "$root" || { echo "FAIL install of seatmj"; exit 1; }
python -m pip install --quiet --upgrade mujoco numba rerun-sdk || { echo "FAIL install of the newest releases"; exit 1; }
python - <<'PY'
from importlib.metadata import version
print("newest:", ", ".join(f"{p} {version(p)}" for p in ("mujoco", "numba", "rerun-sdk", "numpy")))
PY
failed=0
check() {  # check NAME COMMAND...: run it, print PASS/FAIL with the last line of output
  local name=$1; shift
  if out=$("$@" 2>&1); then
    echo "PASS $name"
  else
    failed=1
    echo "FAIL $name: $(printf '%s\n' "$out" | tail -n 1)"
  fi
}
cd "$scratch"
check "main job (sweep)" seatmj sweep --seat retrofit --control skyhook --occupant 50m --out out/sweep
check "crash drop" seatmj crash --seat mrea --control vlea --occupant 50m --pulse severe --out out/crash
check "callback proof" python - <<'PY'
import json
import mujoco
from seatmj.models import SdofSeat
from seatmj.excitation import Sine
from seatmj.laws import FieldOff
from seatmj.simulation import Simulation
from seatmj import kernel
sim = Simulation(SdofSeat.for_occupant("50m").build(), Sine(0.2 * 9.81, 5.0), FieldOff())
tr = sim.step(5000)
assert sim.block[kernel.CALLS] == 5000, "the control callback did not run on every step"
assert abs(tr.floor_accel).max() > 1.9, "no floor motion applied"
crash = json.load(open("out/crash/crash.json"))
s = crash["summary"] if "summary" in crash else crash
print("mujoco", mujoco.__version__, "crash lumbar", s.get("peak_lumbar_load_n"))
PY
[ "${KEEP:-0}" = 1 ] && echo "kept: $scratch"
exit $failed
