"""Load-driven joints against ideal actuators: the cost of a flight.

    python benches/drives.py [--runs 3] [--t-end 17]

The gull-wing's `flatten` (trim included) to ``--t-end`` s, in one process,
alternating: the shipped aircraft (ideal actuators: their motion prescribed,
the partitioned RK4 step), the wings on bending springs in series with the
flattening actuators (`examples/flexible_gull.py`, two load-driven joints),
and the four morphing joints on servos (`Aircraft.with_servos`, four
load-driven joints). A load-driven flight steps RK4 on the whole state,
every stage meets a new shape (the joints answer the loads), and each
evaluation runs the stages 2 + n_driven times. Medians, and their ratio to
the ideal aircraft's.
"""

from __future__ import annotations

import argparse
import importlib.util
import statistics
import time
import warnings
from pathlib import Path

import morphwing as mw


def _flexible():
    path = Path(__file__).resolve().parents[1] / "examples" / "flexible_gull.py"
    spec = importlib.util.spec_from_file_location("flexible_gull", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.flexible_gull(4.0, 0.02)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--t-end", type=float, default=17.0)
    args = ap.parse_args()
    limits = {"left_wing": 300.0, "right_wing": 300.0, "left_winglet": 80.0, "right_winglet": 80.0}
    cases = {
        "ideal actuators": mw.gull_wing(),
        "bending springs (2 driven)": _flexible(),
        "servos (4 driven)": mw.gull_wing().with_servos(limits),
    }
    walls: dict[str, list[float]] = {k: [] for k in cases}
    for _ in range(args.runs):
        for name, ac in cases.items():
            t0 = time.perf_counter()
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # commands to load-driven joints are not used
                mw.simulate(ac, "flatten", t_end=args.t_end, progress=False)
            walls[name].append(time.perf_counter() - t0)
    base = statistics.median(walls["ideal actuators"])
    print(f"flatten to {args.t_end:g} s, medians of {args.runs}:")
    for name, w in walls.items():
        m = statistics.median(w)
        print(f"  {name:<28s} {m:7.2f} s  ({m / base:5.1f}x; {m / args.t_end:.3f} s per s of flight)")


if __name__ == "__main__":
    main()
