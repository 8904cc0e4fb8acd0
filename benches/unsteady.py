"""The quasi-unsteady lattice against the quasi-steady one on the paper's
flattening, in one process: wall times (median of alternating runs), their
ratio, and what the unsteady term changes.

    python benches/unsteady.py [--t-end 18] [--runs 3] [--exact]

Both fly the same maneuver through the same Rust flight kernel (trim, the
partitioned RK4 at 5 ms, loads recorded at every step); the quasi-unsteady
one adds the unsteady pressure term and its apparent mass, on shapes
interpolated along the joints' straight path from the interpolant's own
derivative. With ``--exact`` it is flown again with every shape solved
exactly (dGamma/dt from the differentiated system at every evaluation) and
the joint moments of the two compared (exit status 1 if they differ by more
than 1e-10 of their peak).
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

import morphwing as mw
from morphwing.flight import LatticeOptions


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--t-end", type=float, default=18.0)
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--exact", action="store_true", help="also fly the unsteady lattice on exact shapes")
    args = ap.parse_args()
    ac = mw.gull_wing()
    times: dict[str, list[float]] = {"quasi-steady": [], "quasi-unsteady": []}
    runs = {}
    for _ in range(args.runs):
        for mode in times:
            t0 = time.perf_counter()
            runs[mode] = mw.simulate(
                ac, "flatten", t_end=args.t_end, aero=mode, dt=0.005, output_dt=0.005, progress=False
            )  # loads recorded at every 5-ms step
            times[mode].append(time.perf_counter() - t0)
    med = {k: statistics.median(v) for k, v in times.items()}
    for mode, t in med.items():
        print(f"{mode:<15s} {t:7.2f} s wall (median of {args.runs}) for {args.t_end:g} s of flight")
        print(f"                lattice: {runs[mode].attrs['lattice_stats']}")
    print(f"quasi-unsteady / quasi-steady: {med['quasi-unsteady'] / med['quasi-steady']:.2f}x")
    qs, qu = runs["quasi-steady"].joint_moment, runs["quasi-unsteady"].joint_moment
    change = np.abs(qu - qs).max() / np.abs(qs).max()
    print(f"unsteady term: joint moments change by {change:.2e} of their peak")
    if not args.exact:
        return 0
    t0 = time.perf_counter()
    exact = mw.simulate(
        ac,
        "flatten",
        t_end=args.t_end,
        aero=LatticeOptions(mode="quasi-unsteady", interpolate=False),
        dt=0.005,
        output_dt=0.005,
        progress=False,
    )
    wall = time.perf_counter() - t0
    d = np.abs(qu - exact.joint_moment).max() / np.abs(exact.joint_moment).max()
    print(f"quasi-unsteady, exact shapes: {wall:.2f} s wall; lattice: {exact.attrs['lattice_stats']}")
    print(f"joint moments, interpolated against exact shapes: largest difference {d:.2e} of the peak")
    return 0 if d < 1e-10 else 1


if __name__ == "__main__":
    raise SystemExit(main())
