"""Spring-cap handover: the MR retrofit against the unmodified SH-60 seat under crash.

Retrofit vs unmodified seat for the three occupants and three crash levels,
plus a slowly rising floor acceleration that shows the floor level at which
the spring cap bottoms.  Writes ``handover.json`` keyed
``<seat>_<occupant>_<pulse>`` with the crash summary, and ``handover.png``.

    python experiments/handover.py --out out/handover
"""

from __future__ import annotations

import sys
import time
from concurrent.futures import ThreadPoolExecutor

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from _common import parser

from seatmj import kernel
from seatmj.crash import crash_pulse, run_crash, sh60_crash_plant
from seatmj.damper import MRDamper
from seatmj.excitation import TabulatedPulse
from seatmj.io import prepare_output_dir, save_figure, write_json
from seatmj.laws import FieldOff
from seatmj.plotting import plot_drops
from seatmj.units import G

OCCUPANTS = ("5f", "50m", "95m")
PULSES = ("severe", "medium", "minor")
RAMP_G_PER_S = 4.0 / 3.0  # quasi-static: 4 g over 3 s


def main() -> int:
    args = parser(__doc__.splitlines()[0], "handover").parse_args()
    out = prepare_output_dir(args.out, "handover.json")
    kernel.compiled_callback()
    t0 = time.perf_counter()
    todo = [(s, o, p) for s in ("retrofit", "unmodified") for o in OCCUPANTS for p in PULSES]
    todo += [("retrofit", o, "ramp") for o in OCCUPANTS]

    def run(case):
        seat, occupant, pulse_name = case
        plant = sh60_crash_plant(seat, occupant)
        if pulse_name == "ramp":
            t = np.array([0.0, 3.0])
            pulse = TabulatedPulse(
                t, np.array([0.0, RAMP_G_PER_S * 3.0 * G]), plant.model.opt.timestep
            )
            return case, run_crash(
                plant, pulse, FieldOff(), MRDamper(), settle_s=0.0, max_extra_s=0.0
            )
        return case, run_crash(plant, crash_pulse(pulse_name), FieldOff(), MRDamper())

    with ThreadPoolExecutor(max_workers=2) as pool:
        results = dict(pool.map(run, todo))
    elapsed = time.perf_counter() - t0

    print(
        f"{'case':26s} {'stroke mm':>9s} {'bottom':>6s} {'load g':>8s} {'handover ms':>11s} "
        f"{'at floor g':>10s} {'at m/s':>6s} {'stop m/s':>8s} {'DRI':>5s}"
    )
    for (seat, occ, pulse), r in results.items():
        s = r.summary
        ht = "-" if s.handover_time_s is None else f"{1e3 * s.handover_time_s:.1f}"
        hg = "-" if s.handover_floor_accel_g is None else f"{s.handover_floor_accel_g:.2f}"
        hv = "-" if s.handover_speed_m_s is None else f"{s.handover_speed_m_s:.2f}"
        bv = "-" if s.bottoming_speed_m_s is None else f"{s.bottoming_speed_m_s:.2f}"
        lf = "-" if s.peak_load_factor_g is None else f"{s.peak_load_factor_g:.2f}"
        print(
            f"{seat + '_' + occ + '_' + pulse:26s} {1e3 * s.stroke_used_m:9.1f} {s.bottomed_out!s:>6s} "
            f"{lf:>8s} {ht:>11s} {hg:>10s} {hv:>6s} {bv:>8s} {s.dri:5.1f}"
        )
    print(
        "The caps reach the column tops at the speed the seat gained on the soft spring;"
        "\nthe FLEA absorbs that too, so the retrofit strokes more than the unmodified seat."
        "\nA bottomed seat meets the Eq. 1.15 buffer at the end of the FLEA's stroke: its load"
        "\nfactor is the FLEA's load plus the buffer's (stop m/s: the speed it arrives at)."
    )
    print("\nQuasi-static handover (published design: the caps bottom at a 2 g floor input):")
    for occ in OCCUPANTS:
        print(f"  {occ}: {results[('retrofit', occ, 'ramp')].summary.handover_floor_accel_g:.2f} g")
    print(f"{len(results)} drops in {elapsed:.1f} s")

    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    order = [(seat, pulse) for pulse in ("minor", "severe") for seat in ("unmodified", "retrofit")]
    style = {"unmodified": "-", "retrofit": "--"}
    drops = {f"{seat} {pulse}": results[(seat, "50m", pulse)] for seat, pulse in order}
    caps = {f"cap travel {p}": results[("retrofit", "50m", p)] for s, p in order if s == "retrofit"}
    plot_drops(
        drops, "stroke_m", axes[0], 1e3, "FLEA stroke [mm]", {k: style[k.split()[0]] for k in drops}
    )
    plot_drops(
        caps,
        "spring_cap_travel_m",
        axes[1],
        1e3,
        "spring-cap travel [mm]",
        dict.fromkeys(caps, "--"),
    )
    fig.suptitle("50th male: spring-cap handover")
    save_figure(fig, out / "handover.png")
    write_json(
        out / "handover.json",
        {
            f"{s}_{o}_{p}": {**r.summary.to_dict(), "stats": r.stats}
            for (s, o, p), r in results.items()
        }
        | {"wall_s": elapsed},
    )
    print(f"wrote {out}/handover.json and handover.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
