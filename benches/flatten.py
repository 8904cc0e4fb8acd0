"""The paper's flattening, with morphwing's reuse of the factored lattice
against a baseline that rebuilds and refactors it at every evaluation, in one
process.

    python benches/flatten.py [--t-end 60] [--dt 0.005]

All runs fly the same maneuver with the same integrator (trim, the
partitioned RK4 at 5 ms, quasi-steady lattice, loads recorded at every step)
through the same Rust flight kernel; the baseline is
`LatticeOptions(reuse=False)`: the lattice posed, assembled, factored and
solved from scratch at every evaluation, the whole system, never its mirror
halves. Between them, `interpolate=False` solves every new shape exactly
(refitted, mirrored, superposed) but interpolates none. Prints the wall
times, the ratios, the flight time per wall second, what each lattice did,
and the largest difference of the joint moments relative to their peak
(exit status 1 if morphwing's is above 1e-8).
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import morphwing as mw
from morphwing.flight import LatticeOptions


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--t-end", type=float, default=60.0)
    ap.add_argument("--dt", type=float, default=0.005)
    args = ap.parse_args()
    ac = mw.gull_wing()
    runs, times = {}, {}
    configs = (
        ("morphwing", {}),
        ("exact", {"interpolate": False}),
        ("baseline", {"reuse": False}),
    )
    for name, kw in configs:
        t0 = time.perf_counter()
        runs[name] = mw.simulate(
            ac,
            "flatten",
            t_end=args.t_end,
            dt=args.dt,
            output_dt=args.dt,  # loads recorded at every step
            aero=LatticeOptions(**kw),
            progress=False,
        )
        times[name] = time.perf_counter() - t0
        print(f"{name:<10s} {times[name]:8.2f} s wall for {args.t_end:g} s of flight ({ac.n_panels} panels)")
        print(f"           lattice: {runs[name].attrs['lattice_stats']}")
    b = runs["baseline"].joint_moment
    diffs = {k: np.abs(runs[k].joint_moment - b).max() / np.abs(b).max() for k in ("morphwing", "exact")}
    print(f"baseline / morphwing: {times['baseline'] / times['morphwing']:.2f}x")
    print(f"exact / morphwing: {times['exact'] / times['morphwing']:.2f}x")
    print(f"flight seconds per wall second: {args.t_end / times['morphwing']:.2f}")
    for k, d in diffs.items():
        print(f"joint moments, {k} against the baseline: largest difference {d:.2e} of the peak")
    return 0 if diffs["morphwing"] < 1e-8 else 1


if __name__ == "__main__":
    raise SystemExit(main())
