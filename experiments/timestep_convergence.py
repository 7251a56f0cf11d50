"""Timestep convergence of Table 4.1: every entry at the SH-60 seat's step and at half of it.

For each condition the entries are measured at their own frequencies
(``vibration_study.table_entries``: the same numbers as the full sweeps of
``table_4_1.py`` for the same rocking peak) at the default timestep
(``seatmj.sh60.CALIBRATED.timestep_s``) and at the given finer steps; the
largest change of any entry is printed against issue 10's budget of 0.5
points.  ``--timesteps`` lists the steps [s] (default: the default step and
half of it).  ``--crash`` adds the SH-60 crash drops (``crash.sh60_crash_plant``
takes the seat's step): field-off drops of four seat/occupant cases on the
severe and medium pulses, their stroke, peak load factor, lumbar load,
bottoming and handover speeds at every step.

    python experiments/timestep_convergence.py --out out/timestep_convergence
    python experiments/timestep_convergence.py --timesteps 2e-4,1e-4,5e-5 --crash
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
CRASH_CASES = (
    ("retrofit", "50m", "lumped"),
    ("unmodified", "95m", "lumped"),
    ("retrofit", "95m", "biodynamic"),
    ("retrofit", "5f", "lumped"),
)
CRASH_KEYS = (
    "stroke_used_m",
    "peak_load_factor_g",
    "peak_lumbar_load_n",
    "bottoming_speed_m_s",
    "handover_speed_m_s",
)


def crash_summaries(steps) -> dict[str, dict[str, dict]]:
    """``{case: {timestep: summary}}`` of field-off SH-60 drops at each step."""
    from dataclasses import replace

    from seatmj.crash import crash_pulse, run_crash, sh60_crash_plant
    from seatmj.damper import MRDamper
    from seatmj.laws import FieldOff

    out: dict[str, dict[str, dict]] = {}
    for variant, occupant, model in CRASH_CASES:
        for pulse in ("severe", "medium"):
            row = {}
            for dt in steps:
                params = replace(sh60.CALIBRATED, timestep_s=dt)
                plant = sh60_crash_plant(variant, occupant, occupant_model=model, params=params)
                res = run_crash(plant, crash_pulse(pulse), FieldOff(), MRDamper())
                row[f"{dt:g}"] = {k: res.summary[k] for k in (*CRASH_KEYS, "bottomed_out")}
            out[f"{variant} {occupant} {model} {pulse}"] = row
    return out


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
    ap.add_argument("--crash", action="store_true", help="also the SH-60 crash drops")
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
    crash = None
    if args.crash:
        crash = crash_summaries(steps)
        print(f"\n{'crash drop':38s} {'quantity':20s} " + " ".join(f"{x:>10s}" for x in labels))
        for case, row in crash.items():
            for k in CRASH_KEYS:
                vals = [row[lab][k] for lab in labels]
                text = " ".join("      none" if v is None else f"{v:10.4g}" for v in vals)
                print(f"{case:38s} {k:20s} {text}")
    write_json(
        out / "timestep_convergence.json",
        {
            "crash": crash,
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
