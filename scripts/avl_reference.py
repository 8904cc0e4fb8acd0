"""AVL's own numbers for the AVL files in tests/data/avl/, for the tests.

Two steps, from the repository root:

    python scripts/avl_reference.py export
    python -m venv /tmp/avl && /tmp/avl/bin/pip install optvl==2.5.0 numpy
    /tmp/avl/bin/python scripts/avl_reference.py

``export`` (with morphwing installed) writes ``tests/data/avl/export_*.avl``:
aircraft of this repository written by ``aircraft_to_avl`` (the gull-wing
at q = 0 and the sliding wing at its reference shape, their spacing laws
given as AVL's parameters and their twist in the normals, as
``tests/integration/test_avl_reference.py`` builds them). The second step
runs AVL 3.x through the ``optvl`` wheel from PyPI (AVL compiled as a
Python extension; the tests do not need it, they hold the numbers this
script writes). For every ``tests/data/avl/*.avl`` it runs the cases
below (AVL's alpha and beta in deg, its stability-axis rates ``pb/2V``,
``qc/2V``, ``rb/2V``; each file's own Mach number, 0 except
compressible.avl's 0.6) and writes ``tests/data/avl/reference.json``:
the totals (CL, CY, Cl, Cm, Cn, and AVL's CD, the force along the
stability x axis), and per strip AVL's leading-edge point, chord, width and
strip force coefficients (``CX, CY, CZ`` on the strip's area, AVL's axes:
X aft, Y right, Z up), and AVL's stability derivatives (its ``ST``
output: per rad of alpha and beta, per unit of the stability-axis rates).
"""

from __future__ import annotations

import json
import os
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "tests" / "data" / "avl"

#: (alpha deg, beta deg, pb/2V, qc/2V, rb/2V), stability axes.
CASES = [
    (4.0, 0.0, 0.0, 0.0, 0.0),
    (6.0, -3.0, 0.03, 0.02, -0.02),
    (-2.0, 5.0, -0.04, -0.01, 0.03),
]


def exports() -> dict[str, str]:
    """The exported files' text (morphwing needed)."""
    import dataclasses

    import numpy as np

    import morphwing as mw

    law = {"uniform": 0.0, "cosine": 1.0, "neg-sine": 2.0, "sine": -2.0}

    def as_avl(s):
        return dataclasses.replace(
            s,
            twist_model="normal",
            spacing=tuple(law.get(x, x) for x in s.spacing),
            chordwise_spacing=law.get(s.chordwise_spacing, s.chordwise_spacing),
        )

    gull = mw.gull_wing()
    gull = dataclasses.replace(gull, surfaces=tuple(as_avl(s) for s in gull.surfaces))
    slid = mw.load_aircraft(ROOT / "examples" / "sliding_wing.toml")
    slid = dataclasses.replace(slid, surfaces=tuple(as_avl(s) for s in slid.surfaces))
    return {
        "export_gull_wing.avl": mw.aircraft_to_avl(gull, q=np.zeros(len(gull.joint_names))),
        "export_sliding_wing.avl": mw.aircraft_to_avl(slid),
    }


def run(path: Path) -> list[dict]:
    import numpy as np
    import optvl

    solver = optvl.OVLSolver(geo_file=str(path))
    out = []
    for alpha, beta, p, q, r in CASES:
        for key, value in (
            ("alpha", alpha),
            ("beta", beta),
            ("roll rate", p),
            ("pitch rate", q),
            ("yaw rate", r),
        ):
            solver.set_variable(key, value)
        solver.execute_run()
        tot = solver.get_total_forces()
        strips = solver.get_strip_forces()
        derivs = solver.get_stab_derivs()
        out.append(
            {
                "stability": {k: float(v) for k, v in derivs.items() if k.startswith("dC")},
                "case": [alpha, beta, p, q, r],
                "totals": {k: float(tot[k]) for k in ("CL", "CY", "Cl", "Cm", "Cn", "CD")},
                "strips": {
                    name: {
                        "le": np.stack([s["X LE"], s["Y LE"], s["Z LE"]], axis=1).tolist(),
                        "chord": np.asarray(s["chord"]).tolist(),
                        "width": np.asarray(s["width"]).tolist(),
                        "CF": np.stack([s["CX"], s["CY"], s["CZ"]], axis=1).tolist(),
                    }
                    for name, s in strips.items()
                },
            }
        )
    return out


def _rounded(value):
    """12 significant digits (well beyond the comparisons' 1e-7)."""
    if isinstance(value, float):
        return float(f"{value:.12g}")
    if isinstance(value, list):
        return [_rounded(v) for v in value]
    if isinstance(value, dict):
        return {k: _rounded(v) for k, v in value.items()}
    return value


def main() -> int:
    if sys.argv[1:] == ["export"]:
        for name, text in exports().items():
            (DATA / name).write_text(text, encoding="utf-8")
            print(f"wrote {name}")
        return 0
    import optvl

    files = sorted(DATA.glob("*.avl"))
    reference = {
        "produced_by": f"scripts/avl_reference.py, optvl {optvl.__version__} (AVL 3.x), each file's Mach",
        "cases": "alpha deg, beta deg, pb/2V, qc/2V, rb/2V (stability axes)",
        "files": {},
    }
    with tempfile.TemporaryDirectory() as work:
        os.chdir(work)
        for path in files:
            reference["files"][path.name] = _rounded(run(path))
            print(f"{path.name}: {len(CASES)} cases")
    text = json.dumps(reference, separators=(",", ":"))
    (DATA / "reference.json").write_text(text + "\n", encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
