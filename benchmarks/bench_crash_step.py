"""Per-step cost of the crash laws over a bare step (MREA seat, biodynamic occupant).

Prints, measured in one run (medians of interleaved repeats, ``per_step`` of
bench_seats.py: 20,000 steps of 20 us from the start of the severe pulse,
fresh ``MjData`` each), the cost per step of a bare ``mj_step`` and with the
compiled callback running VLEA and the stroke-target law, and their ratios
(target for the stroke-target law: <= 1.2x a bare step).

    python benchmarks/bench_crash_step.py
"""

from __future__ import annotations

from bench_seats import per_step

from seatmj import kernel
from seatmj.crash import MreaSeat, crash_pulse, stroke_target_for
from seatmj.damper import MREA
from seatmj.laws import Vlea


def main() -> None:
    kernel.compiled_callback()
    seat = MreaSeat("50m")
    plant = seat.build()
    pulse = crash_pulse("severe")
    print(
        f"{'MREA seat, 50m, severe pulse':34s} {'bare us/step':>12s} {'law us/step':>12s} "
        f"{'ratio':>6s}"
    )
    for name, law in (
        ("VLEA", Vlea.for_mass(seat.seat_mass_kg)),
        ("stroke-target", stroke_target_for(seat)),
    ):
        bare, cb = per_step(plant, law, MREA(), pulse)
        print(f"{name:34s} {1e6 * bare:12.2f} {1e6 * cb:12.2f} {cb / bare:6.2f}")


if __name__ == "__main__":
    main()
