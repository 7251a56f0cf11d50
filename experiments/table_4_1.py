"""Table 4.1 and Figs. 4.10-4.17: the multibody SH-60 seat in five conditions, four configurations.

Conditions: 5th female, 50th male, 95th male at 0.2 g; 50th male at 0.4 g;
50th male with the soft cushion at 0.2 g.  Configurations: unmodified seat,
retrofit field off, constant 0.5 A, skyhook; 2-20 Hz.  The calibration case
(50th male, 0.2 g, no cushion) is printed beside the published values; the
other four conditions are predictions of the same frozen parameters.
Writes ``table_4_1.json`` and one figure per channel and condition into
``--out``.

    python experiments/table_4_1.py --out out/table_4_1
"""

from __future__ import annotations

import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
from _common import parser, pct

from seatmj import published
from seatmj import vibration_study as vs
from seatmj.io import prepare_output_dir, save_figure, write_json
from seatmj.plotting import plot_curves
from seatmj.progress import Progress

CHANNELS = {
    "rear_pan_z": "rear seat pan, vertical",
    "front_pan_z": "front seat pan, vertical",
    "seat_top_x": "seat top, longitudinal",
}
KEYS = ("4p_vertical", "rocking_longitudinal", "rocking_vertical", "1p_vertical")


def main() -> int:
    ap = parser(__doc__.splitlines()[0], "table_4_1")
    ap.add_argument("--points", type=int, default=24, help="log-spaced frequencies, 2-20 Hz")
    args = ap.parse_args()
    out = prepare_output_dir(args.out, "table_4_1.json")
    t0 = time.perf_counter()
    progress = Progress("table 4.1", enabled=not args.quiet)
    results = {}
    for k, key in enumerate(vs.CONDITIONS):
        results[key] = vs.run_condition(key, points=args.points)
        progress(k + 1, len(vs.CONDITIONS))
    elapsed = time.perf_counter() - t0

    for key, res in results.items():
        for channel, label in CHANNELS.items():
            fig, ax = plt.subplots(figsize=(6.5, 4.2))
            freq = res.sweeps["skyhook"].frequency_hz
            curves = {
                name: [sweep.at(channel, f) for f in freq] for name, sweep in res.sweeps.items()
            }
            plot_curves(freq, curves, ax=ax, title=f"{key}: {label}")
            ax.axvline(res.rocking_mode_hz, color="0.5", ls="--", lw=0.8)
            save_figure(fig, out / f"{key}_{channel}.png")
            plt.close(fig)

    print(
        "Table 4.1, calibration case (50th male, 0.2 g, no cushion): reduction skyhook vs unmodified"
    )
    cal = results[vs.CALIBRATION_CONDITION].metrics
    print(f"{'':24s} {'published':>10s} {'seatmj':>8s}")
    for key in KEYS:
        print(f"{key:24s} {pct(published.TABLE_4_1_CALIBRATION[key]):>10s} {pct(cal[key]):>8s}")
    print(
        f"{'skyhook 4P attenuation':24s} {pct(published.TABLE_4_1_CALIBRATION['skyhook_4p_attenuation']):>10s} "
        f"{pct(1 - cal['t_4p_skyhook']):>8s}"
    )
    print(f"second rocking mode of the unmodified seat: {cal['rocking_mode_hz']:.2f} Hz")
    print("\nPredictions (validation conditions; published trends: 4P isolation improves with")
    print("occupant mass and amplitude; a cushion reduces the rocking even in the unmodified seat)")
    print(
        f"{'condition':18s} "
        + " ".join(f"{k:>20s}" for k in (*KEYS, "t_4p_skyhook", "rocking_mode_hz"))
    )
    for key, res in results.items():
        m = res.metrics
        print(
            f"{key:18s} "
            + " ".join(f"{pct(m[k]):>20s}" for k in KEYS)
            + f" {m['t_4p_skyhook']:20.3f} {m['rocking_mode_hz']:20.2f}"
        )
    print(f"\n{len(results)} conditions x 4 configurations in {elapsed:.0f} s")
    write_json(
        out / "table_4_1.json",
        {
            "conditions": {key: res.metrics for key, res in results.items()},
            "published_calibration": published.TABLE_4_1_CALIBRATION,
            "sweeps": {
                key: {
                    name: {"frequency_hz": s.frequency_hz, "transmissibility": s.transmissibility}
                    for name, s in res.sweeps.items()
                }
                for key, res in results.items()
            },
            "wall_s": elapsed,
        },
    )
    print(f"wrote {out}/table_4_1.json and {3 * len(results)} figures")
    return 0


if __name__ == "__main__":
    sys.exit(main())
