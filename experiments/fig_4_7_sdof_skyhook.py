"""Fig. 4.7: the SDOF seat with field off, constant field and skyhook, 50th male, 2-40 Hz.

Prints the 4P and 8P reductions of floor vibration at the seat beside the
published SDOF prediction (77 %, 91 %) and writes ``fig_4_7.json`` and
``fig_4_7.png`` into ``--out``.

    python experiments/fig_4_7_sdof_skyhook.py --out out/fig_4_7
"""

from __future__ import annotations

import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
from _common import parser, pct

from seatmj import published
from seatmj.io import prepare_output_dir, save_figure, write_json
from seatmj.plotting import plot_curves
from seatmj.sdof_studies import fig_4_7


def main() -> int:
    args = parser(__doc__.splitlines()[0], "fig_4_7").parse_args()
    out = prepare_output_dir(args.out, "fig_4_7.json")
    results = fig_4_7("50m")
    sky = results["skyhook"]
    reductions = {
        "4p": 1 - sky.at("seat_z", published.ROTOR_4P_HZ),
        "8p": 1 - sky.at("seat_z", published.ROTOR_8P_HZ),
    }
    print("Fig. 4.7, SDOF skyhook, 50th male, 0.2 g: reduction of floor vibration at the seat")
    print(f"{'':6s} {'published':>10s} {'seatmj':>8s}")
    for key, value in reductions.items():
        print(f"{key.upper():6s} {pct(published.FIG_4_7_REDUCTION[key]):>10s} {pct(value):>8s}")
    freq = sky.frequency_hz
    fig, ax = plt.subplots(figsize=(7, 4.5))
    plot_curves(
        freq,
        {f"{name}": r.transmissibility["seat_z"] for name, r in results.items()},
        ax=ax,
        title="SDOF seat, 50th male, 0.2 g (Fig. 4.7)",
    )
    save_figure(fig, out / "fig_4_7.png")
    write_json(
        out / "fig_4_7.json",
        {
            "occupant": "50m",
            "frequency_hz": freq,
            "transmissibility": {name: r.transmissibility["seat_z"] for name, r in results.items()},
            "reduction": {"published": published.FIG_4_7_REDUCTION, "simulated": reductions},
            "stats": {name: r.stats for name, r in results.items()},
        },
    )
    print(f"wrote {out}/fig_4_7.json and {out}/fig_4_7.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
