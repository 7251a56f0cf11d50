"""``seatmj`` command line: a thin layer over the runners.

Bad input exits with status 2 and one line on stderr, never a traceback.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .errors import SeatmjError
from .units import G


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one clear line, status 2
        self.exit(2, f"seatmj: error: {message}\n")


def _add_sweep(sub) -> None:
    p = sub.add_parser("sweep", help="stepped-sine transmissibility of a seat")
    p.add_argument("--seat", default="sdof", help="seat model: sdof, unmodified, retrofit")
    who = p.add_mutually_exclusive_group()
    who.add_argument("--occupant", help="occupant preset: 5f, 50m, 95m")
    who.add_argument("--mass", type=float, help="explicit supported mass [kg]")
    p.add_argument("--control", default=None, help="off, constant, skyhook, groundhook")
    p.add_argument("--current", type=float, default=0.5, help="constant current [A]")
    p.add_argument("--zeta", type=float, help="replace the off-state damping by this ratio")
    p.add_argument("--friction", type=float, default=None, help="seat Coulomb friction [N]")
    p.add_argument("--cushion", action="store_true", help="soft cushion under the occupant")
    p.add_argument("--amplitude-g", type=float, default=0.2, help="floor amplitude [g]")
    p.add_argument("--fmin", type=float, default=2.0, help="lowest frequency [Hz]")
    p.add_argument("--fmax", type=float, default=20.0, help="highest frequency [Hz]")
    p.add_argument("--points", type=int, default=30, help="log-spaced frequencies")
    p.add_argument("--frequencies", type=float, nargs="+", help="explicit frequencies [Hz]")
    p.add_argument("--timestep", type=float, default=None, help="integration step [s]")
    p.add_argument("--out", type=Path, required=True, help="output folder")
    p.add_argument("--quiet", action="store_true", help="no progress output")
    p.set_defaults(func=_cmd_sweep)


def _cmd_sweep(args) -> int:
    from . import runners
    from .sweep import frequency_grid

    if args.frequencies:
        freqs = args.frequencies
    else:
        freqs = frequency_grid(args.fmin, args.fmax, args.points)
    job = runners.SweepJob(
        seat=args.seat,
        occupant=args.occupant,
        mass_kg=args.mass,
        control=args.control,
        current_a=args.current,
        zeta=args.zeta,
        friction_n=args.friction,
        cushion=args.cushion,
        amplitude_g=args.amplitude_g,
        frequencies_hz=tuple(float(f) for f in freqs),
        timestep_s=args.timestep,
    )
    result = runners.run_sweep_job(job, progress=not args.quiet)
    paths = result.write(args.out)
    if not args.quiet:
        print(runners.sweep_summary(result))
        print(f"wrote {', '.join(str(p) for p in paths.values())}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="seatmj",
        description="Semi-active MR seat suspension simulator (MuJoCo). "
        f"Units: SI, floor amplitudes in g = {G} m/s^2.",
    )
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    _add_sweep(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except SeatmjError as exc:
        print(f"seatmj: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("seatmj: interrupted; no complete result was written", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
