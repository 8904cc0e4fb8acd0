"""A bandwidth sweep on 1 and on 2 local worker processes, in one process.

    python benches/sweep_workers.py [--cases 16] [--t-end 25] [--maneuver flatten]

Runs the same sweep (the maneuver at --cases actuator bandwidths, from 0.25
to 2 times nominal) twice into fresh folders, once per worker count, and
prints the wall times and their ratio; the tables must agree exactly (the
executor only decides where each case runs). --t-end shortens the maneuver
to keep the run short (25 s covers the flattening and its return).
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time

import numpy as np

import morphwing as mw


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", type=int, default=16)
    ap.add_argument("--t-end", type=float, default=25.0)
    ap.add_argument("--maneuver", default="flatten")
    args = ap.parse_args()
    values = list(np.linspace(0.25, 2.0, args.cases))
    times, tables = {}, {}
    for workers in (1, 2):
        with tempfile.TemporaryDirectory() as out:
            t0 = time.perf_counter()
            res = mw.sweep(
                args.maneuver,
                {"maneuver.actuators.omega_scale": values},
                out=out,
                max_workers=workers,
                t_end=args.t_end,
                progress=False,
            )
            times[workers] = time.perf_counter() - t0
            tables[workers] = res.table
        print(f"{workers} worker(s): {times[workers]:7.2f} s for {args.cases} cases")
    cols = [c for c in tables[1].columns if c.startswith(("peak_", "energy_"))]
    same = np.array_equal(tables[1][cols].to_numpy(), tables[2][cols].to_numpy())
    ratio = times[2] / times[1]
    print(f"2 workers / 1 worker: {ratio:.3f} (ideal 0.5 on {os.cpu_count()} cores); tables equal: {same}")
    return 0 if same else 1


if __name__ == "__main__":
    raise SystemExit(main())
