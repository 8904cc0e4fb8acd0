"""Run the worked examples in full (not --quick) and copy their figures to
docs/figures/examples/, where docs/examples.md shows them; the printed
output of each is what docs/examples.md quotes.

    python scripts/example_figures.py
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
FIGURES = {
    "own_aircraft": ("fold_joint_moments.png",),
    "sliding_wing": ("slide_aft_joints.png", "slide_aft_loads.png"),
    "variable_sweep": ("sweep_vs_fold.png",),
    "flexible_gull": ("flexible_wing_root.png",),
    "bank_hold": ("bank_hold_joints.png", "bank_hold_power.png", "bank_hold_state.png"),
    "plunging_wing": ("plunge_lift.png", "plunge_wake.png"),
    "dask_sweep": (),
}


def main() -> None:
    dest = ROOT / "docs" / "figures" / "examples"
    dest.mkdir(parents=True, exist_ok=True)
    for name, figures in FIGURES.items():
        out = ROOT / "results" / "examples" / name
        print(f"== {name}", flush=True)
        subprocess.run([sys.executable, str(ROOT / "examples" / f"{name}.py"), "--out", str(out)], check=True)
        for f in figures:
            shutil.copy(out / f, dest / f)


if __name__ == "__main__":
    main()
