"""The MREA design question: which post-yield damping Cp lets one absorber use the stroke.

Chapter 3's finding is that the MREA's viscous floor ``Cp v`` decides what any
law can do: with 2.5 N s/mm the unpowered MREA strokes only 184 mm of 292 mm
(5th female, minor crash).  This experiment runs, as seatmj studies, the MREA
seat with the biodynamic occupant for Cp = 0.25 ... 2.5 N s/mm (10 values)
and a yield range 0 ... 14.5 g of the heaviest occupant's seat mass (what the
law needs to hold 14.5 g at any Cp), under

* the stroke-target law and VLEA, 3 occupants x 3 crash levels (``grid``);
* the stroke-target law over a Latin-hypercube sample of body mass 45-110 kg
  at the 3 crash levels (``sample``);
* the stroke-target law with the cushion (K2c and C2c together) at half and
  twice Table 1.1's (``cushion_x0.5``, ``cushion_x2``): the least known part of
  the occupant model; the law keeps assuming Table 1.1's cushion;
* finer Cp values across the boundaries of the criterion.

The answer: the largest Cp at which the stroke-target law uses at least 95 %
of the stroke in every case without bottoming, if any; the two boundaries of
that criterion (up to which Cp the stroke use holds, from which Cp nothing
bottoms) are refined with a finer Cp grid, and reported for the grid, the
mass sample, without the severe crash, and for the two cushions.  Writes the studies' folders,
``mrea_design.json`` (table and answers), ``mrea_design.csv`` (the table) and
``mrea_design.png`` into ``--out``.

    python experiments/mrea_design.py --out out/mrea_design [--workers 2]
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from _common import parser

from seatmj import study
from seatmj.crash import MreaSeat
from seatmj.io import atomic_write, prepare_output_dir, save_figure, write_json
from seatmj.laws import ALPHA_VLEA
from seatmj.occupants import CUSHION_N_PER_M, CUSHION_N_S_PER_M
from seatmj.progress import Progress
from seatmj.units import G

CP_N_S_PER_MM = [round(0.25 * k, 2) for k in range(1, 11)]  # 0.25 ... 2.5
OCCUPANTS = ("5f", "50m", "95m")
PULSES = ("minor", "medium", "severe")
MASS_RANGE_KG = (45.0, 110.0)
SAMPLE_N = 8
SAMPLE_SEED = 12
STROKE_USE_TARGET = 0.95
"""The design criterion: at least 95 % of the available stroke, no bottoming."""
CUSHION_SCALES = (0.5, 2.0)
REFINE_POINTS = 4


def yield_cap_n() -> float:
    """The yield range's top: 14.5 g of the heaviest occupied seat of the studies [N]."""
    heaviest = MreaSeat("95m", body_mass_kg=MASS_RANGE_KG[1]).seat_mass_kg
    return ALPHA_VLEA * G * heaviest


def studies(cp: list[float]) -> dict[str, dict]:
    base = {"seat": "mrea", "mrea_fy_max_n": yield_cap_n()}
    grid = {"occupant": list(OCCUPANTS), "pulse": list(PULSES), "mrea_cp_n_s_per_mm": cp}
    out = {
        "grid": {
            "kind": "crash",
            "base": base,
            "grid": {"control": ["stroke-target", "vlea"], **grid},
        },
        "sample": {
            "kind": "crash",
            "base": {**base, "control": "stroke-target"},
            "grid": {"pulse": list(PULSES), "mrea_cp_n_s_per_mm": cp},
            "sample": {"n": SAMPLE_N, "seed": SAMPLE_SEED, "body_mass_kg": list(MASS_RANGE_KG)},
        },
    }
    for s in CUSHION_SCALES:
        out[f"cushion_x{s:g}"] = {
            "kind": "crash",
            "base": {
                **base,
                "control": "stroke-target",
                "cushion_n_per_m": s * CUSHION_N_PER_M,
                "cushion_n_s_per_m": s * CUSHION_N_S_PER_M,
            },
            "grid": grid,
        }
    return out


def assess(rows: list[dict], pulses=PULSES) -> dict:
    """The design criterion over the stroke-target rows of a study (on ``pulses``).

    Returns, per Cp, the smallest stroke use (stroke used / available) and the
    bottomed cases, and the two boundaries: ``use_ok_up_to`` (the largest Cp
    up to which every Cp uses >= 95 % of the stroke in every case) with the
    next Cp, ``no_bottoming_from`` (the smallest Cp from which no larger Cp
    bottoms) with the Cp before, and ``answer``: the largest Cp meeting both
    (None: none of the Cp values does).
    """
    by_cp: dict[float, list[dict]] = {}
    for r in rows:
        if r.get("control", "stroke-target") != "stroke-target" or r["status"] != "ok":
            continue
        if r["pulse"] in pulses:
            by_cp.setdefault(float(r["mrea_cp_n_s_per_mm"]), []).append(r)
    per_cp = {}
    for cp in sorted(by_cp):
        use = [float(r["stroke_used_m"]) / float(r["available_stroke_m"]) for r in by_cp[cp]]
        k = int(np.argmin(use))
        per_cp[cp] = {
            "min_stroke_use": use[k],
            "min_case": _who(by_cp[cp][k]),
            "bottomed": [_who(r) for r in by_cp[cp] if r["bottomed_out"] == "true"],
        }
    cps = sorted(per_cp)
    out = {"per_cp": per_cp, "use_ok_up_to": None, "use_fails_at": None}
    out.update(no_bottoming_from=None, bottoms_at=None, answer=None)
    for cp in cps:
        if per_cp[cp]["min_stroke_use"] < STROKE_USE_TARGET:
            out["use_fails_at"] = cp
            break
        out["use_ok_up_to"] = cp
    for i in range(len(cps) - 1, -1, -1):
        if per_cp[cps[i]]["bottomed"]:
            out["bottoms_at"] = cps[i]
            break
        out["no_bottoming_from"] = cps[i]
    good = [
        cp
        for cp in cps
        if per_cp[cp]["min_stroke_use"] >= STROKE_USE_TARGET and not per_cp[cp]["bottomed"]
    ]
    out["answer"] = max(good) if good else None
    return out


def _who(r: dict) -> str:
    """The case's occupant (preset, or the sampled body mass) and pulse."""
    who = f"{float(r['body_mass_kg']):.1f} kg" if r.get("body_mass_kg") else r["occupant"]
    return f"{who} {r['pulse']}"


def table(rows: list[dict]) -> list[dict]:
    """One line per law, Cp, occupant and pulse of the grid study."""
    out = []
    for r in rows:
        if r["status"] != "ok":
            continue
        out.append(
            {
                "control": r["control"],
                "cp_n_s_per_mm": float(r["mrea_cp_n_s_per_mm"]),
                "occupant": r["occupant"],
                "pulse": r["pulse"],
                "stroke_use": float(r["stroke_used_m"]) / float(r["available_stroke_m"]),
                "peak_load_factor_g": float(r["peak_load_factor_g"]),
                "peak_lumbar_load_n": float(r["peak_lumbar_load_n"]),
                "bottomed_out": r["bottomed_out"] == "true",
            }
        )
    return out


def plot_design(lines: list[dict], verdicts: dict, ax=None):
    """Stroke use, peak load factor and peak lumbar load against Cp (three axes):
    the stroke-target law (solid, markers; bottomed cases crossed in red) and
    VLEA (faint), per occupant and pulse; the worst case of the mass sample and
    of the two cushions over the stroke use; the boundaries of the design
    criterion on Table 1.1's cushion."""
    if ax is None:
        _, ax = plt.subplots(1, 3, figsize=(15, 4.8))
    colors = {"5f": "tab:red", "50m": "tab:green", "95m": "tab:blue"}
    styles = {"minor": ":", "medium": "--", "severe": "-"}
    keys = ("stroke_use", "peak_load_factor_g", "peak_lumbar_load_n")
    for law, alpha, marker in (("stroke-target", 1.0, "o"), ("vlea", 0.3, None)):
        for o in OCCUPANTS:
            for p in PULSES:
                sel = sorted(
                    (x for x in lines if (x["control"], x["occupant"], x["pulse"]) == (law, o, p)),
                    key=lambda x: x["cp_n_s_per_mm"],
                )
                cp = [x["cp_n_s_per_mm"] for x in sel]
                for a, k in zip(ax, keys, strict=True):
                    y = [x[k] * (1e-3 if k == "peak_lumbar_load_n" else 1) for x in sel]
                    label = f"{o} {p}" if (a is ax[0] and law == "stroke-target") else None
                    a.plot(cp, y, styles[p], color=colors[o], alpha=alpha, marker=marker, ms=3)
                    if label:
                        a.lines[-1].set_label(label)
                if law == "stroke-target":
                    bad = [x for x in sel if x["bottomed_out"]]
                    ax[0].plot(
                        [x["cp_n_s_per_mm"] for x in bad],
                        [x["stroke_use"] for x in bad],
                        "x",
                        color="red",
                        ms=7,
                    )
    for name in ("sample", "cushion_x0.5", "cushion_x2"):
        per_cp = verdicts[name]["per_cp"]
        cps = sorted(per_cp)
        label = (
            f"worst of the {MASS_RANGE_KG[0]:.0f}-{MASS_RANGE_KG[1]:.0f} kg sample"
            if name == "sample"
            else f"worst, cushion {name.split('_x')[1]} x Table 1.1"
        )
        ax[0].plot(
            cps,
            [per_cp[c]["min_stroke_use"] for c in cps],
            "-",
            lw=2.5 if name == "sample" else 1.5,
            color="k" if name == "sample" else ("0.6" if "0.5" in name else "0.3"),
            label=label,
        )
    ax[0].axhline(STROKE_USE_TARGET, color="k", lw=0.8)
    v = verdicts["grid"]
    for a in ax:
        for key, ls in (("use_ok_up_to", "-."), ("no_bottoming_from", "--")):
            if v[key] is not None:
                a.axvline(v[key], color="k", lw=0.8, ls=ls)
    ax[0].set_ylabel("stroke used / available (red x: bottomed)")
    ax[1].set_ylabel("peak load factor [g]")
    ax[2].set_ylabel("peak lumbar load [kN]")
    ax[1].axhline(ALPHA_VLEA, color="k", lw=0.8)
    for a in ax:
        a.set_xlabel("MREA post-yield damping Cp [N s/mm]")
        a.grid(alpha=0.3)
    ax[0].legend(fontsize=6, ncol=2, loc="lower left")
    ax[0].figure.suptitle(
        "MREA seat, biodynamic occupant: stroke-target law (markers) and VLEA (faint); "
        "dash-dot: >= 95 % stroke up to this Cp, dashed: no bottoming from this Cp",
        fontsize=9,
    )
    return ax


def main() -> None:
    ap = parser(__doc__.splitlines()[0], "mrea_design")
    ap.add_argument("--workers", type=int, default=2, help="worker processes")
    args = ap.parse_args()
    out = prepare_output_dir(args.out, "mrea_design.json")
    results: dict[str, list[dict]] = {}
    stats = {}
    with study.process_executor(args.workers) as executor:

        def run(name: str, data: dict) -> list[dict]:
            spec = study.parse_study(data, name)
            progress = Progress(f"{name}", enabled=not args.quiet)
            s = study.run_study(spec, out / name, executor, args.workers, "process", progress)
            if s["failed"]:
                raise SystemExit(f"{name}: {len(s['failed'])} failed cases: {s['failed'][0]}")
            stats[name] = {k: s[k] for k in ("cases", "ran", "wall_s", "cases_per_s")}
            return study.read_results(out / name / "results.csv")

        for name, data in studies(CP_N_S_PER_MM).items():
            results[name] = run(name, data)
        # refine both boundaries of the criterion on Table 1.1's cushion
        v = assess(results["grid"])
        refine = []
        for lo, hi in (
            (v["use_ok_up_to"], v["use_fails_at"]),
            (v["bottoms_at"], v["no_bottoming_from"]),
        ):
            if lo is not None and hi is not None:
                refine += [round(x, 4) for x in np.linspace(lo, hi, REFINE_POINTS + 2)[1:-1]]
        if refine:
            data = studies(sorted(refine))["grid"]
            data["grid"]["control"] = ["stroke-target"]
            results["refine"] = run("refine", data)

    grid_rows = results["grid"] + results.get("refine", [])
    no_severe = tuple(p for p in PULSES if p != "severe")
    verdicts = {
        "grid": assess(grid_rows),
        "grid_minor_medium": assess(grid_rows, no_severe),
        "sample": assess(results["sample"]),
        "sample_minor_medium": assess(results["sample"], no_severe),
    }
    for s_ in CUSHION_SCALES:
        name = f"cushion_x{s_:g}"
        verdicts[name] = assess(results[name])
        verdicts[f"{name}_minor_medium"] = assess(results[name], no_severe)
    lines = table(results["grid"]) + table(results.get("refine", []))
    csv_head = list(lines[0])
    text = ",".join(csv_head) + "\n"
    text += "".join(
        ",".join(repr(x[k]) if isinstance(x[k], float) else str(x[k]) for k in csv_head) + "\n"
        for x in lines
    )
    atomic_write(out / "mrea_design.csv", lambda p: p.write_text(text))
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.8))
    plot_design(lines, verdicts, ax=ax)
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    save_figure(fig, out / "mrea_design.png")
    plt.close(fig)

    print(f"yield range 0 - {yield_cap_n() / 1e3:.2f} kN (14.5 g of the heaviest occupied seat)")
    print("table (grid; stroke use = stroke used / 292 mm):")
    print(
        f"{'law':14s} {'Cp':>5s} {'occ':>4s} {'pulse':>7s} {'use':>6s} {'load g':>7s} {'lumbar N':>9s} bottomed"
    )
    for x in sorted(
        lines, key=lambda x: (x["control"], x["cp_n_s_per_mm"], x["occupant"], x["pulse"])
    ):
        print(
            f"{x['control']:14s} {x['cp_n_s_per_mm']:5.2f} {x['occupant']:>4s} {x['pulse']:>7s} "
            f"{100 * x['stroke_use']:5.1f}% {x['peak_load_factor_g']:7.2f} "
            f"{x['peak_lumbar_load_n']:9.0f} {x['bottomed_out']}"
        )
    print("stroke-target law, per Cp: smallest stroke use (case) and bottomed cases")
    for name in ("grid", "sample", "cushion_x0.5", "cushion_x2"):
        print(f"  {name}")
        for cp, w in verdicts[name]["per_cp"].items():
            bottomed = ", ".join(w["bottomed"]) or "-"
            print(
                f"    {cp:6.3f} {100 * w['min_stroke_use']:5.1f}% {w['min_case']:18s} bottomed: {bottomed}"
            )
    print("criterion (>= 95 % stroke everywhere, no bottoming), stroke-target law:")
    keys = ("use_ok_up_to", "use_fails_at", "bottoms_at", "no_bottoming_from", "answer")
    print(f"  {'study':28s} " + " ".join(f"{k:>17s}" for k in keys))
    for name, v in verdicts.items():
        print(f"  {name:28s} " + " ".join(f"{v[k]!s:>17s}" for k in keys))
    write_json(
        out / "mrea_design.json",
        {
            "cp_n_s_per_mm": CP_N_S_PER_MM,
            "refined_cp_n_s_per_mm": sorted(refine),
            "yield_range_n": [0.0, yield_cap_n()],
            "criterion": {"stroke_use_min": STROKE_USE_TARGET, "bottoming": False},
            "verdicts": {
                k: {**v, "per_cp": {str(c): w for c, w in v["per_cp"].items()}}
                for k, v in verdicts.items()
            },
            "table": lines,
            "studies": stats,
            "sample": {"n": SAMPLE_N, "seed": SAMPLE_SEED, "body_mass_kg": MASS_RANGE_KG},
            "cushion_scales": CUSHION_SCALES,
        },
    )
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
