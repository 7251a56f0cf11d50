"""Calibrate the SH-60 multibody seat on the calibration case only (50th male, 0.2 g, no cushion).

The parameters marked *calibrated* in ``seatmj.sh60`` (occupant CG offset,
roller mounting stiffness and damping, roller clearance, pan-flexure
stiffness and damping)
are searched so that the calibration case reproduces the measured behaviour:
the two rocking modes (rigid-body pitch near 6 Hz, pan bending higher in
6-11 Hz, from the linearized model) and the published Table 4.1 entries
(4P, rocking longitudinal and vertical, 1P reductions; skyhook 4P
attenuation).  Nothing else is calibrated and no other condition is looked
at: the other four conditions are predictions.  The result is printed; the
frozen set lives in ``seatmj/sh60.py`` (copy it there by hand, with the
printed objective, so the provenance stays reviewable).

    python experiments/calibrate_sh60.py [--evaluations 40] [--points 12] [--minimax] [--start JSON]

The frozen set came from a least-squares search followed by a --minimax
refinement (worst deviation in units of each acceptance band).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from dataclasses import replace

import numpy as np
from scipy.optimize import minimize

from seatmj import published, sh60
from seatmj import vibration_study as vs
from seatmj.modes import modal_analysis

NAMES = (
    "cg_offset_m",
    "roller_stiffness_n_per_m",
    "roller_damping_n_s_per_m",
    "roller_clearance_m",
    "flexure_stiffness_n_m_per_rad",
    "flexure_damping_n_m_s_per_rad",
)
TARGETS = {
    "4p_vertical": published.TABLE_4_1_CALIBRATION["4p_vertical"],
    "rocking_longitudinal": published.TABLE_4_1_CALIBRATION["rocking_longitudinal"],
    "rocking_vertical": published.TABLE_4_1_CALIBRATION["rocking_vertical"],
    "1p_vertical": published.TABLE_4_1_CALIBRATION["1p_vertical"],
    "t_4p_skyhook": 1.0 - published.TABLE_4_1_CALIBRATION["skyhook_4p_attenuation"],
}


# minimax objective: each target's deviation in units of its acceptance band.
# Table 4.1 entries: 10 points; the dissertation's finding that the SDOF model
# predicts the full model's 4P isolation: 5 points of the SDOF's own 79.1 %
# (tests/test_sdof_published.py, Fig. 4.7 reproduction).
BANDS = {
    "4p_vertical": 0.10,
    "rocking_longitudinal": 0.10,
    "rocking_vertical": 0.10,
    "1p_vertical": 0.10,
    "t_4p_skyhook": 0.10,
}
SDOF_4P_ATTENUATION = 0.791


def evaluate(params: sh60.SeatParameters, points: int, minimax: bool = False) -> tuple[float, dict]:
    unmod = modal_analysis(sh60.SH60Seat("unmodified", params=params).build(), fmax_hz=20)
    rocking = [m for m in unmod if 4.0 <= m.frequency_hz <= 12.0]
    f_pitch = min((m for m in rocking), key=lambda m: -m.share("seat_pitch"), default=None)
    f_pan = max(rocking, key=lambda m: m.share("pan_flexure"), default=None)
    penalty = 0.0
    if f_pitch is None or f_pan is None or f_pitch is f_pan:
        return 1e3, {}
    penalty += ((f_pitch.frequency_hz - 6.0) / 0.5) ** 2 * 0.01
    if not 7.5 <= f_pan.frequency_hz <= 11.0:
        penalty += 1.0
    result = vs.run_condition(vs.CALIBRATION_CONDITION, points=points, seat_params=params)
    if minimax:
        dev = [abs(result.metrics[k] - v) / BANDS[k] for k, v in TARGETS.items()]
        dev.append(abs((1 - result.metrics["t_4p_skyhook"]) - SDOF_4P_ATTENUATION) / 0.05)
        err = max(dev)
    else:
        err = sum((result.metrics[k] - v) ** 2 for k, v in TARGETS.items())
    info = dict(result.metrics, pitch_mode_hz=f_pitch.frequency_hz, pan_mode_hz=f_pan.frequency_hz)
    return err + penalty, info


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--evaluations", type=int, default=40)
    ap.add_argument("--points", type=int, default=12)
    ap.add_argument("--start", help="JSON object of starting parameter values")
    ap.add_argument(
        "--minimax",
        action="store_true",
        help="minimize the worst deviation in units of each target's acceptance band",
    )
    args = ap.parse_args()
    start = sh60.CALIBRATED
    if args.start:
        start = replace(start, **json.loads(args.start))
    x0 = np.log([getattr(start, n) for n in NAMES])
    history = []

    def objective(x):
        params = replace(start, **{n: float(math.exp(v)) for n, v in zip(NAMES, x, strict=True)})
        t = time.perf_counter()
        value, info = evaluate(params, args.points, args.minimax)
        history.append((value, {n: getattr(params, n) for n in NAMES}, info))
        print(
            f"{value:9.5f} {time.perf_counter() - t:5.1f}s "
            + " ".join(
                f"{n.split('_')[0][:4]}{n.split('_')[1][:4]}={getattr(params, n):.4g}"
                for n in NAMES
            )
            + " | "
            + " ".join(f"{k}={v:.3f}" for k, v in info.items()),
            flush=True,
        )
        return value

    step = 0.08 if args.start else 0.35  # a local refinement from a given start
    minimize(
        objective,
        x0,
        method="Nelder-Mead",
        options={
            "maxfev": args.evaluations,
            "initial_simplex": x0 + step * np.vstack([np.zeros(len(x0)), np.eye(len(x0))]),
        },
    )
    best = min(history, key=lambda h: h[0])
    print(json.dumps({"objective": best[0], "params": best[1], "metrics": best[2]}, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
