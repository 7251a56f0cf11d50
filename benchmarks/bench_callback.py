"""Cost of the control callback over a bare ``mj_step`` (SDOF seat).

Prints, measured in one run with interleaved repeats (medians), the cost per
step of a bare ``mj_step`` and of a step with each controller's compiled
callback installed (floor frame, law, damper inverse and step log included),
the plain-Python reference, and the ratios.  Target: skyhook <= 1.10x bare,
judged on the median of the per-repeat (back-to-back) ratios.

    python benchmarks/bench_callback.py [--steps 200000] [--repeats 21]
"""

from __future__ import annotations

import argparse
import statistics
import time

import mujoco
import numpy as np

from seatmj import kernel
from seatmj.callback import installed
from seatmj.controllers import ConstantCurrent, FieldOff, Groundhook, Skyhook
from seatmj.damper import MRDamper
from seatmj.excitation import Sine
from seatmj.models import SdofSeat
from seatmj.simulation import FRICTION_WIDTH_M_PER_S


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=200_000)
    ap.add_argument("--repeats", type=int, default=21)
    args = ap.parse_args()

    plant = SdofSeat.for_occupant("50m").build()
    m = plant.model
    mass, k = plant.supported_mass_kg, plant.stiffness_n_per_m
    laws = {
        "off": FieldOff(),
        "constant": ConstantCurrent(0.5),
        "skyhook": Skyhook.for_seat(mass, k),
        "groundhook": Groundhook.for_seat(mass, k),
    }
    exc = Sine(0.2 * 9.81, 17.2)
    damper = MRDamper()
    fast_cb = kernel.compiled_callback()
    log = np.zeros((args.steps, kernel.LOG_WIDTH))

    def make(controller):
        d = mujoco.MjData(m)
        kernel.encode(m, d, plant.ports, exc, controller, damper, 0.0, FRICTION_WIDTH_M_PER_S)
        return d

    def bare() -> float:
        d = mujoco.MjData(m)
        t = time.perf_counter()
        mujoco.mj_step(m, d, nstep=args.steps)
        return time.perf_counter() - t

    def forces_only() -> float:
        # MuJoCo's own cost of a nonzero qfrc_applied and ctrl, without any callback
        d = mujoco.MjData(m)
        d.qfrc_applied[:] = 1.0
        d.ctrl[:] = 1.0
        t = time.perf_counter()
        mujoco.mj_step(m, d, nstep=args.steps)
        return time.perf_counter() - t

    def compiled(controller) -> float:
        d = make(controller)
        kernel.attach_log(d, log)
        with installed(fast_cb):
            t = time.perf_counter()
            mujoco.mj_step(m, d, nstep=args.steps)
            elapsed = time.perf_counter() - t
        assert d.userdata[kernel.ERR] == 0
        return elapsed

    def reference() -> float:
        d = make(laws["skyhook"])
        ref = kernel.ReferenceCallback(
            d, plant.ports, exc, laws["skyhook"], damper, 0.0, FRICTION_WIDTH_M_PER_S
        )
        n = args.steps // 20  # it is slow: time a twentieth and scale
        ref.log = np.zeros((n, kernel.LOG_WIDTH))
        kernel.attach_log(d, ref.log)
        with installed(ref):
            t = time.perf_counter()
            mujoco.mj_step(m, d, nstep=n)
            return (time.perf_counter() - t) * 20

    cases = {"bare mj_step": bare, "forces applied, no callback": forces_only}
    cases.update({f"compiled {name}": (lambda c=c: compiled(c)) for name, c in laws.items()})
    cases["python reference skyhook"] = reference
    times = {name: [] for name in cases}
    for fn in cases.values():  # warm-up
        fn()
    for _ in range(args.repeats):
        for name, fn in cases.items():
            times[name].append(fn())
    base = statistics.median(times["bare mj_step"])
    print(
        f"SDOF seat, dt = {m.opt.timestep * 1e3:.2f} ms, {args.steps} steps, "
        f"median of {args.repeats} interleaved repeats"
    )
    base_min = min(times["bare mj_step"])
    print(f"{'case':28s} {'us/step':>9s} {'ratio':>7s} {'ratio of minima':>16s}")
    for name, ts in times.items():
        med = statistics.median(ts)
        print(
            f"{name:28s} {1e6 * med / args.steps:9.3f} {med / base:7.3f} {min(ts) / base_min:16.3f}"
        )
    # the verdict: the median of the per-repeat ratios (skyhook and bare are timed
    # back to back in each repeat, so slow drifts of the machine cancel)
    paired = [s / b for s, b in zip(times["compiled skyhook"], times["bare mj_step"], strict=True)]
    sky = statistics.median(paired)
    print(
        f"skyhook / bare, median of paired repeats = {sky:.3f} "
        f"(spread {min(paired):.3f}-{max(paired):.3f}; target <= 1.10): "
        f"{'PASS' if sky <= 1.10 else 'FAIL'}"
    )


if __name__ == "__main__":
    main()
