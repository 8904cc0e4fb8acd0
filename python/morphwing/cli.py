"""The ``morphwing`` command line.

``morphwing aero AIRCRAFT.toml --speed V --alpha-deg A`` runs a steady
vortex-lattice analysis and prints the coefficients (``--json`` for a JSON
object, ``--out DIR`` to also write ``aero.json`` and a spanwise-loading figure).
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from pathlib import Path

from .aero import RHO_SEA_LEVEL, AeroModel, OperatingPoint, SteadyResult
from .config import load_aircraft
from .errors import InputError, MorphwingError


def _aero_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "aero",
        help="steady vortex-lattice analysis of an aircraft file",
        description=(
            "Steady vortex-lattice analysis. Prints CL, CD_i (near field and Trefftz plane), "
            "CY, Cl, Cm, Cn on the file's reference area, span, chord and point, and the "
            "body-axis force (N) and moment (N m) about the reference point. Body axes: "
            "x forward, y right, z down."
        ),
    )
    p.add_argument("aircraft", type=Path, help="aircraft TOML file (docs/aircraft-format.md)")
    p.add_argument("--speed", type=float, required=True, help="airspeed V, m/s")
    p.add_argument("--alpha-deg", type=float, default=0.0, help="angle of attack, deg (default 0)")
    p.add_argument("--beta-deg", type=float, default=0.0, help="sideslip angle, deg (default 0)")
    p.add_argument(
        "--rates",
        type=float,
        nargs=3,
        default=(0.0, 0.0, 0.0),
        metavar=("P", "Q", "R"),
        help="body rates p q r, rad/s (default 0 0 0)",
    )
    p.add_argument(
        "--density",
        type=float,
        default=RHO_SEA_LEVEL,
        help=f"air density, kg/m^3 (default {RHO_SEA_LEVEL}, ISA sea level)",
    )
    p.add_argument(
        "--q-deg",
        type=float,
        nargs="+",
        metavar="Q",
        help="joint angles, deg (m for prismatic joints), one per joint in the file's joint order; "
        "default: the reference configuration",
    )
    p.add_argument("--json", action="store_true", help="print a JSON object instead of a table")
    p.add_argument("--out", type=Path, help="also write aero.json and spanwise_loading.png here")


def _print_table(name: str, n_panels: int, r: SteadyResult) -> None:
    op = r.operating_point
    print(
        f"{name}: {n_panels} panels; V = {op.speed:g} m/s, alpha = {op.alpha_deg:g} deg, "
        f"beta = {op.beta_deg:g} deg, p q r = {' '.join(f'{x:g}' for x in op.rates)} rad/s, "
        f"rho = {op.density:g} kg/m^3"
    )
    rows = [
        ("CL", r.CL),
        ("CD_i", r.CD_i),
        ("CD_i (Trefftz)", r.CD_i_trefftz),
        ("CY", r.CY),
        ("Cl", r.Cl),
        ("Cm", r.Cm),
        ("Cn", r.Cn),
    ]
    for k, v in rows:
        print(f"  {k:<15s} {v: .6f}")
    f, m = r.force_body, r.moment_body
    print(f"  force_body     [{f[0]: .6g}, {f[1]: .6g}, {f[2]: .6g}] N")
    print(f"  moment_body    [{m[0]: .6g}, {m[1]: .6g}, {m[2]: .6g}] N m")


def _aero(args: argparse.Namespace) -> int:
    aircraft = load_aircraft(args.aircraft)
    op = OperatingPoint(
        speed=args.speed,
        alpha_deg=args.alpha_deg,
        beta_deg=args.beta_deg,
        rates=tuple(args.rates),
        density=args.density,
    )
    q = _q_from_degrees(aircraft, args.q_deg)
    model = AeroModel(aircraft, q=q)
    result = model.analyze(op)
    if args.json:
        print(json.dumps(result.to_dict()))
    else:
        _print_table(aircraft.name, model.n_panels, result)
    if args.out is not None:
        from .plotting import plot_spanwise_loading

        args.out.mkdir(parents=True, exist_ok=True)
        data = result.to_dict() | {"CD_i_trefftz": result.CD_i_trefftz, "n_panels": model.n_panels}
        (args.out / "aero.json").write_text(json.dumps(data, indent=2) + "\n")
        plot_spanwise_loading(result, aircraft.name).savefig(args.out / "spanwise_loading.png", dpi=150)
        if not args.json:
            print(f"wrote {args.out / 'aero.json'} and {args.out / 'spanwise_loading.png'}")
    return 0


def _q_from_degrees(aircraft, q_deg):
    """Joint coordinates (rad, m for prismatic joints) from --q-deg values."""
    import math

    import numpy as np

    if q_deg is None:
        return None
    names = aircraft.joint_names
    if len(q_deg) != len(names):
        raise InputError(
            f"--q-deg: {len(q_deg)} values given; the aircraft has {len(names)} joints "
            f"({', '.join(names) or 'none'})"
        )
    kinds = {b.name: b.joint.type for b in aircraft.bodies if b.joint is not None}
    return np.array(
        [math.radians(v) if kinds[n] == "revolute" else v for n, v in zip(names, q_deg, strict=True)]
    )


def _plot_aircraft_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "plot-aircraft",
        help="draw an aircraft file in 3D at a configuration",
        description="Draw the aircraft's panels (coloured by body), joint axes and body CMs at a "
        "configuration and save the picture.",
    )
    p.add_argument("aircraft", type=Path, help="aircraft TOML file")
    p.add_argument(
        "--q-deg",
        type=float,
        nargs="+",
        metavar="Q",
        help="joint angles, deg (m for prismatic), in the file's joint order; default q0",
    )
    p.add_argument("-o", "--output", type=Path, required=True, help="output image (PNG, PDF, SVG)")


def _plot_aircraft(args: argparse.Namespace) -> int:
    aircraft = load_aircraft(args.aircraft)
    fig = aircraft.plot(_q_from_degrees(aircraft, args.q_deg))
    args.output.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.output, dpi=150)
    print(f"wrote {args.output}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="morphwing",
        description="Flight dynamics and actuator loads of morphing-wing aircraft.",
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    _aero_parser(sub)
    _plot_aircraft_parser(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return {"aero": _aero, "plot-aircraft": _plot_aircraft}[args.command](args)
    except MorphwingError as e:
        print(f"morphwing {args.command}: error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    raise SystemExit(main())
