"""The main job as a user waits for it: ``morphwing run flatten``.

    python benches/main_job.py [--repeat 3] [--maneuvers]

1. The command itself, timed from the shell's side (a new process each
   time, as a user runs it): median wall time, and the size of what it wrote.
2. Its phases in one process, in the order the command runs them: imports
   (the package, after the interpreter's own start), simulate (trim, integration, recording),
   write (the compressed NetCDF, the summary), plot (the figures, drawn by
   the figure processes started before the simulation). Each as a share of
   their sum.
3. With ``--maneuvers``: ``simulate`` of every shipped maneuver against its
   flight time (how many times faster than real time).

Medians of ``--repeat`` runs.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def _command(repeat: int) -> None:
    walls, size, files = [], 0, 0
    for _ in range(repeat):
        with tempfile.TemporaryDirectory() as tmp:
            t0 = time.perf_counter()
            subprocess.run(
                [sys.executable, "-m", "morphwing.cli", "run", "flatten", "--out", tmp, "--no-progress"],
                check=True,
                stdout=subprocess.DEVNULL,
            )
            walls.append(time.perf_counter() - t0)
            paths = list(Path(tmp).iterdir())
            size, files = sum(p.stat().st_size for p in paths), len(paths)
    print(
        f"morphwing run flatten: {statistics.median(walls):.2f} s wall (median of {repeat}: "
        f"{', '.join(f'{w:.2f}' for w in walls)}); wrote {files} files, {size / 1e6:.2f} MB"
    )


def _phases(repeat: int) -> None:
    code = (
        "import time, json, sys\n"
        "t0 = time.perf_counter()\n"
        "import morphwing as mw\n"
        "from morphwing.cli import _summary\n"
        "from morphwing.figure_workers import FigureWorkers\n"
        "def main(out):\n"
        "    t1 = time.perf_counter()\n"
        "    workers = FigureWorkers()\n"
        "    aircraft = mw.gull_wing()\n"
        "    r = mw.simulate(aircraft, 'flatten', progress=False)\n"
        "    t2 = time.perf_counter()\n"
        "    done = workers.submit(r, out, aircraft)\n"
        "    r.save(out + '/result.nc')\n"
        "    json.dumps(_summary(r))\n"
        "    t3 = time.perf_counter()\n"
        "    with workers:\n"
        "        n = len(done())\n"
        "    t4 = time.perf_counter()\n"
        "    print(json.dumps({'imports': t1 - t0, 'simulate': t2 - t1, 'write': t3 - t2,\n"
        "                      'plot (after write)': t4 - t3, 'figures': n}))\n"
        "if __name__ == '__main__':\n"
        "    main(sys.argv[1])\n"
    )
    import json

    runs = []
    for _ in range(repeat):
        with tempfile.TemporaryDirectory() as tmp:
            script = Path(tmp) / "phases.py"
            script.write_text(code, encoding="utf-8")
            out = subprocess.run(
                [sys.executable, str(script), tmp], check=True, capture_output=True, text=True
            ).stdout
            runs.append(json.loads(out.strip().splitlines()[-1]))
    names = [k for k in runs[0] if k != "figures"]
    med = {k: statistics.median(r[k] for r in runs) for k in names}
    total = sum(med.values())
    print(f"phases in one process (median of {repeat}; {runs[0]['figures']} figures):")
    for k in names:
        print(f"  {k:<20s} {med[k]:6.2f} s  {med[k] / total:6.1%}")
    print(f"  {'sum':<20s} {total:6.2f} s")


def _maneuvers(repeat: int) -> None:
    import morphwing as mw
    from morphwing.io.maneuver import shipped_maneuvers

    aircraft = mw.gull_wing()
    print("simulate against flight time:")
    for name in shipped_maneuvers():
        walls, flown = [], 0.0
        for _ in range(repeat):
            t0 = time.perf_counter()
            r = mw.simulate(aircraft, name, progress=False, raise_on_failure=False)
            walls.append(time.perf_counter() - t0)
            flown = float(r.time[-1])
        w = statistics.median(walls)
        print(f"  {name:<14s} {flown:6.1f} s flown in {w:6.2f} s: {flown / w:5.1f}x real time")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--maneuvers", action="store_true", help="also simulate every shipped maneuver")
    args = ap.parse_args()
    _command(args.repeat)
    _phases(args.repeat)
    if args.maneuvers:
        _maneuvers(args.repeat)


if __name__ == "__main__":
    main()
