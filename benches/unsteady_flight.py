"""The gull-wing flown on the unsteady lattice against the quasi-steady one,
in one process: the shipped ``flatten`` maneuver's first ``--t-end`` seconds
of a held, trimmed flight and ``--t-end`` seconds of the flattening (the
maneuver with its commands moved to 0.1 s), each on both lattices at their
default step (the maneuver's 10 ms, which the unsteady lattice keeps for the
gull-wing: a wake row per 0.1 rad of its fastest mode, the actuators at 10
rad/s). Prints the wall time per
second of flight, its ratio to the quasi-steady one, and the time per RK4
step and per evaluation of the unsteady kernel (each trim, on its own
lattice, timed apart). Medians of alternating runs.

    python benches/unsteady_flight.py [--runs 3] [--t-end 0.5]
"""

from __future__ import annotations

import argparse
import statistics
import time

import morphwing as mw
from morphwing.io.maneuver import parse_maneuver


def flattening(t_end: float) -> mw.Maneuver:
    moved = ["left_wing", "right_wing", "left_winglet", "right_winglet"]
    return parse_maneuver(
        {
            "name": "flattening",
            "t_end": t_end,
            "dt": 0.01,
            "trim": {"speed": 70.0, "altitude": 1000.0},
            "command": [{"joints": moved, "t": 0.1, "q_deg": 0.0}],
        }
    )


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--runs", type=int, default=3)
    p.add_argument("--t-end", type=float, default=0.5, help="seconds of flight per case")
    args = p.parse_args()
    ac = mw.gull_wing()
    t0 = time.perf_counter()
    trims = {"quasi-steady": mw.trim(ac, 70.0, 1000.0)}
    t1 = time.perf_counter()
    trims["unsteady"] = mw.trim(ac, 70.0, 1000.0, aero="unsteady", dt=0.01)
    t2 = time.perf_counter()
    print(f"trim: quasi-steady {t1 - t0:.2f} s, unsteady {t2 - t1:.2f} s (not in the times below)")
    cases = {"held": "flatten", "flattening": flattening(args.t_end)}
    times: dict[tuple[str, str], list[float]] = {}
    evals: dict[str, tuple[int, float]] = {}
    for _ in range(args.runs):
        for case, man in cases.items():
            for aero in ("quasi-steady", "unsteady"):
                t0 = time.perf_counter()
                r = mw.simulate(ac, man, t_end=args.t_end, aero=aero, trim=trims[aero], progress=False)
                times.setdefault((case, aero), []).append(time.perf_counter() - t0)
                if aero == "unsteady":
                    evals[case] = (r.attrs["lattice_stats"]["unsteady_solves"], r.attrs["dt"])
    print(f"gull-wing, {args.t_end:g} s of flight per case, medians of {args.runs}")
    for case in cases:
        qs = statistics.median(times[case, "quasi-steady"]) / args.t_end
        un = statistics.median(times[case, "unsteady"]) / args.t_end
        n, dt = evals[case]
        steps = args.t_end / dt
        print(
            f"{case:11s} quasi-steady {qs:7.3f} s per s of flight | unsteady {un:7.2f} s per s "
            f"({un / qs:6.1f}x; {1e3 * un * args.t_end / steps:6.1f} ms per step of {1e3 * dt:g} ms, "
            f"{1e3 * un * args.t_end / n:5.1f} ms per evaluation)"
        )


if __name__ == "__main__":
    main()
