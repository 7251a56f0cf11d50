"""Timestep convergence of Table 4.1: every entry at the SH-60 seat's step and at half of it.

For each condition the entries are measured at their own frequencies
(``vibration_study.table_entries``: the same numbers as the full sweeps of
``table_4_1.py`` for the same rocking peak) at the default timestep
(``seatmj.sh60.CALIBRATED.timestep_s``) and at the given finer steps; the
largest change of any entry is printed against issue 10's budget of 0.5
points.  ``--timesteps`` lists the steps [s] (default: the default step and
half of it).

    python experiments/timestep_convergence.py --out out/timestep_convergence
    python experiments/timestep_convergence.py --timesteps 2e-4,1e-4,5e-5
"""

from __future__ import annotations

import itertools
import sys
import time

from _common import parser

from seatmj import sh60
from seatmj import vibration_study as vs
from seatmj.errors import ParameterError
from seatmj.io import prepare_output_dir, write_json
from seatmj.progress import Progress

KEYS = ("4p_vertical", "rocking_longitudinal", "rocking_vertical", "1p_vertical")
BUDGET_POINTS = 0.5
"""Issue 10: halving the step changes every Table 4.1 entry by under 0.5 points."""


def main() -> int:
    ap = parser(__doc__.splitlines()[0], "timestep_convergence")
    default = sh60.CALIBRATED.timestep_s
    ap.add_argument(
        "--timesteps",
        default=f"{default:g},{0.5 * default:g}",
        help="comma list of timesteps [s], coarsest first (default: the model's and half)",
    )
    ap.add_argument("--conditions", default="all", help="comma list or 'all'")
    args = ap.parse_args()
    try:
        steps = [float(x) for x in args.timesteps.split(",")]
        if len(steps) < 2 or not all(1e-5 <= s <= 1e-3 for s in steps):
            raise ParameterError(
                f"--timesteps needs at least two steps within 1e-5-1e-3 s, got {args.timesteps}"
            )
        conditions = list(vs.CONDITIONS) if args.conditions == "all" else args.conditions.split(",")
        bad = [c for c in conditions if c not in vs.CONDITIONS]
        if bad:
            raise ParameterError(
                f"unknown condition {bad[0]!r}; choose from {', '.join(vs.CONDITIONS)}"
            )
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    out = prepare_output_dir(args.out, "timestep_convergence.json")
    progress = Progress("timestep convergence", enabled=not args.quiet)
    entries: dict[str, dict[str, dict]] = {}
    wall: dict[str, float] = {}
    for k, dt in enumerate(steps):
        t0 = time.perf_counter()
        entries[f"{dt:g}"] = {c: vs.table_entries(c, timestep_s=dt) for c in conditions}
        wall[f"{dt:g}"] = time.perf_counter() - t0
        progress(k + 1, len(steps))
    labels = list(entries)
    print(f"{'condition':18s} {'entry':22s} " + " ".join(f"{lab + ' s':>10s}" for lab in labels))
    worst: dict[str, float] = {}
    for c in conditions:
        for key in (*KEYS, "rocking_mode_hz"):
            scale = 1.0 if key == "rocking_mode_hz" else 100.0
            vals = [scale * entries[lab][c][key] for lab in labels]
            print(f"{c:18s} {key:22s} " + " ".join(f"{v:10.3f}" for v in vals))
    for a, b in itertools.pairwise(labels):
        diff = max(
            abs(100 * (entries[a][c][k] - entries[b][c][k])) for c in conditions for k in KEYS
        )
        worst[f"{a} -> {b}"] = diff
        print(f"largest entry change {a} s -> {b} s: {diff:.3f} points (budget {BUDGET_POINTS})")
    write_json(
        out / "timestep_convergence.json",
        {
            "timesteps_s": steps,
            "conditions": conditions,
            "entries": entries,
            "largest_change_points": worst,
            "budget_points": BUDGET_POINTS,
            "wall_s": wall,
        },
    )
    return 0 if all(v < BUDGET_POINTS for v in worst.values()) else 1


if __name__ == "__main__":
    sys.exit(main())
