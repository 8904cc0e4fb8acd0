"""The ``morphwing`` command line.

- ``morphwing run MANEUVER|FILE.toml [--aircraft FILE] [--out DIR]`` flies a
  maneuver (default aircraft: the paper's gull-wing) and writes the result
  (compressed NetCDF-4, CSV on request), a summary and the figures.
- ``morphwing sweep MANEUVER --set KEY=VALUES ...`` runs a parameter sweep
  (local processes or ``--dask ADDRESS``) and writes one table.
- ``morphwing plot RESULT`` redraws the figures of a saved result.
- ``morphwing aero AIRCRAFT.toml --speed V --alpha-deg A`` runs a steady
  vortex-lattice analysis and prints the coefficients (``--json`` for a JSON
  object, ``--out DIR`` to also write ``aero.json`` and a spanwise-loading figure).
- ``morphwing plot-aircraft AIRCRAFT.toml -o FILE`` draws an aircraft.
- ``morphwing stability [AIRCRAFT] --speed V --altitude H | --alpha-deg A``
  prints the stability and control derivatives, neutral point and static margin.
- ``morphwing modes [AIRCRAFT] [--along JOINT=FROM:TO:N ...]`` prints the
  linear model's modes at a trim, or along a morphing path with a figure.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import warnings
from collections.abc import Sequence
from pathlib import Path

from .aero.steady import RHO_SEA_LEVEL, AeroModel, OperatingPoint, SteadyResult
from .errors import InputError, MorphwingError
from .io.aircraft_file import load_aircraft

#: Aircraft the commands know by name (``--aircraft gull-wing``).
SHIPPED_AIRCRAFT = ("gull-wing",)


def _aircraft(value):
    """The aircraft an argument names: a shipped name (``gull-wing``) or a
    TOML file; None for none given."""
    if value is None:
        return None
    if str(value) in SHIPPED_AIRCRAFT:
        from .io.aircraft_file import gull_wing

        return gull_wing()
    return load_aircraft(Path(value))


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
    p.add_argument("aircraft", help="aircraft TOML file (docs/aircraft-format.md), or gull-wing")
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
        "--mach",
        type=float,
        default=0.0,
        help="free-stream Mach number, the lattice's Prandtl-Glauert rule (default 0: incompressible)",
    )
    _shape_args(p)
    p.add_argument("--json", action="store_true", help="print a JSON object instead of a table")
    p.add_argument("--out", type=Path, help="also write aero.json and spanwise_loading.png here")


def _print_table(name: str, n_panels: int, r: SteadyResult) -> None:
    op = r.operating_point
    print(
        f"{name}: {n_panels} panels; V = {op.speed:g} m/s, alpha = {op.alpha_deg:g} deg, "
        f"beta = {op.beta_deg:g} deg, p q r = {' '.join(f'{x:g}' for x in op.rates)} rad/s, "
        f"rho = {op.density:g} kg/m^3" + (f", Mach {op.mach:g}" if op.mach else "")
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
    aircraft = _aircraft(args.aircraft)
    op = OperatingPoint(
        speed=args.speed,
        alpha_deg=args.alpha_deg,
        beta_deg=args.beta_deg,
        rates=tuple(args.rates),
        density=args.density,
        mach=args.mach,
    )
    q = _shape(aircraft, args)
    model = AeroModel(aircraft, q=q)
    result = model.analyze(op)
    if args.json:
        print(json.dumps(result.to_dict()))
    else:
        _print_table(aircraft.name, model.n_panels, result)
    if args.out is not None:
        from .plotting import plot_spanwise_loading

        args.out.mkdir(parents=True, exist_ok=True)
        s = result.spanwise
        strips = {
            "definition": "per strip: width = span in the y-z plane (m), chord = streamwise chord (m), "
            "lift_per_span = lift / width (N/m), cl = lift_per_span / (q chord)",
            "surface": list(s.surface),
            "y": s.point[:, 1].tolist(),
            "z": s.point[:, 2].tolist(),
            "width": s.width.tolist(),
            "chord": s.chord.tolist(),
            "lift_per_span": s.lift_per_span.tolist(),
            "cl": s.cl.tolist(),
        }
        data = result.to_dict() | {
            "CD_i_trefftz": result.CD_i_trefftz,
            "n_panels": model.n_panels,
            "spanwise": strips,
        }
        (args.out / "aero.json").write_text(json.dumps(data, indent=2) + "\n")
        plot_spanwise_loading(result, aircraft.name).savefig(args.out / "spanwise_loading.png", dpi=150)
        if not args.json:
            print(f"wrote {args.out / 'aero.json'} and {args.out / 'spanwise_loading.png'}")
    return 0


def _shape_args(p: argparse.ArgumentParser) -> None:
    g = p.add_mutually_exclusive_group()
    g.add_argument(
        "--q-deg",
        type=float,
        nargs="+",
        metavar="Q",
        help="the shape: joint angles, deg, one per joint in the file's joint order (revolute joints "
        "only; default: the reference configuration)",
    )
    g.add_argument(
        "--q",
        type=float,
        nargs="+",
        metavar="Q",
        help="the shape in SI units: rad for revolute joints, m for prismatic ones, one per joint",
    )


def _shape(aircraft, args: argparse.Namespace):
    """Joint coordinates (rad, m for prismatic joints) from --q-deg or --q."""

    import numpy as np

    values, flag = (args.q_deg, "--q-deg") if args.q_deg is not None else (args.q, "--q")
    if values is None:
        return None
    names = aircraft.joint_names
    if len(values) != len(names):
        raise InputError(
            f"{flag}: {len(values)} values given; the aircraft has {len(names)} joints "
            f"({', '.join(names) or 'none'})"
        )
    if flag == "--q":
        return np.asarray(values, dtype=float)
    prismatic = [n for n in names if aircraft.joint_types[n] == "prismatic"]
    if prismatic:
        raise InputError(
            f"--q-deg is invalid for this aircraft: joints {', '.join(prismatic)} are prismatic (their "
            "coordinates are lengths); give --q in rad for revolute joints and m for prismatic ones"
        )
    return np.radians(np.asarray(values, dtype=float))


def _plot_aircraft_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "plot-aircraft",
        help="draw an aircraft file in 3D at a configuration",
        description="Draw the aircraft's panels (coloured by body), joint axes and body CMs at a "
        "configuration and save the picture.",
    )
    p.add_argument("aircraft", help="aircraft TOML file, or gull-wing")
    _shape_args(p)
    p.add_argument("-o", "--output", type=Path, required=True, help="output image (PNG, PDF, SVG)")
    p.add_argument("--title", help="the picture's title (default: the aircraft's name)")


def _plot_aircraft(args: argparse.Namespace) -> int:
    aircraft = _aircraft(args.aircraft)
    from .plotting import plot_aircraft

    fig = plot_aircraft(aircraft, _shape(aircraft, args), title=args.title)
    args.output.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.output, dpi=150)
    print(f"wrote {args.output}")
    return 0


def _run_parser(sub: argparse._SubParsersAction) -> None:
    from .io.maneuver import shipped_maneuvers

    p = sub.add_parser(
        "run",
        help="fly a maneuver and write the result, a summary and figures",
        description=(
            "Trim the aircraft (if the maneuver has a [trim] table), fly the maneuver through "
            "the actuators with the vortex lattice at every evaluation, and write the result "
            "(result.nc, compressed NetCDF-4, and/or result.csv: --format), summary.json, "
            "summary.txt and the figures (PNG) to --out. "
            f"Shipped maneuvers: {', '.join(shipped_maneuvers())}; or give a maneuver TOML file "
            "(docs/maneuver-format.md)."
        ),
    )
    p.add_argument("maneuver", help="a shipped maneuver name or a maneuver TOML file")
    p.add_argument("--aircraft", help="aircraft TOML file, or gull-wing (the default: the paper's gull-wing)")
    p.add_argument("--out", type=Path, help="output folder (default: results/<maneuver>)")
    p.add_argument(
        "--dt",
        type=float,
        help="RK4 step, s (default: the maneuver's, else 0.005; with --aero unsteady that default divided "
        "until the wake sheds a row per 0.1 rad of the fastest mode)",
    )
    p.add_argument("--t-end", type=float, help="duration, s (default: the maneuver's)")
    p.add_argument(
        "--output-dt",
        type=float,
        help="spacing of the recorded times, s (default 0.01, rounded to the multiple of --dt "
        "nearest it; a value given must be a multiple of --dt for rk4, and --output-dt equal to --dt "
        "records every step)",
    )
    p.add_argument(
        "--format",
        default="nc",
        help="result files, comma-separated: nc (compressed NetCDF-4, the default), csv (one column "
        "per component), e.g. nc,csv",
    )
    p.add_argument("--no-plots", action="store_true", help="write no figures")
    p.add_argument(
        "--actuator-model",
        choices=("ideal", "servo"),
        default="ideal",
        help="ideal: the aircraft file's actuators (default); servo: its ideal actuators but the trim "
        "joints' become torque-limited servos with their bandwidth (give --torque-max)",
    )
    p.add_argument(
        "--torque-max",
        help="with --actuator-model servo: the servos' torque limit, N m (N for a prismatic joint): one "
        "number, or joint=value pairs, comma-separated (left_wing=150,right_wing=150,...)",
    )
    _servo_keys_arg(p)
    p.add_argument(
        "--bending-hz",
        type=float,
        help="flexible wings: a bending spring of this first frequency (Hz) in series with the actuator of "
        "each wing-root joint (the revolute joints on the root body but the trim joints', or "
        "--bending-joints); the result carries the structural moment at each root",
    )
    p.add_argument("--bending-joints", help="with --bending-hz: the joints, comma-separated")
    p.add_argument(
        "--bending-damping", type=float, help="with --bending-hz: the damping ratio (default 0.02)"
    )
    p.add_argument(
        "--aero",
        choices=("quasi-steady", "quasi-unsteady", "unsteady", "none"),
        help="aerodynamic model (default: the maneuver's, else quasi-steady); unsteady: a wake shed into "
        "the air every step (RK4, at a step that sheds a row per 0.1 rad of the fastest mode)",
    )
    p.add_argument(
        "--wake-at",
        help="with --aero unsteady: comma-separated times (s) at which to write the lattice and its wake "
        "(wake_<t>.vtu for ParaView, wake_<t>.png unless --no-plots)",
    )
    p.add_argument(
        "--method", default="rk4", help="rk4 (default) or a scipy solve_ivp method (RK45, DOP853, ...)"
    )
    p.add_argument("--no-progress", action="store_true", help="hide the progress bar")


def _summary(result) -> dict:
    import numpy as np

    t = result.time
    s: dict = {
        "aircraft": result.attrs.get("aircraft"),
        "maneuver": result.attrs.get("maneuver"),
        "aero": result.attrs.get("aero"),
        "status": result.status,
        "t_end": float(t[-1]),
        "trim": result.attrs.get("trim"),
        "altitude_min_max_m": [float(result.altitude.min()), float(result.altitude.max())],
        "airspeed_min_max_m_s": [float(result.airspeed.min()), float(result.airspeed.max())],
        "alpha_min_max_deg": [float(np.degrees(result.alpha.min())), float(np.degrees(result.alpha.max()))],
        "pitch_rate_min_max_deg_s": [
            float(np.degrees(result.omega_body[:, 1].min())),
            float(np.degrees(result.omega_body[:, 1].max())),
        ],
        "peak_morphing_moment_N_m": {
            f"M{i}": float(np.abs(getattr(result, f"morphing_moment_m{i}")).max()) for i in range(1, 5)
        },
        "peak_morphing_force_N": {
            f"F{i}": float(np.abs(getattr(result, f"morphing_force_f{i}")).max()) for i in range(1, 5)
        },
    }
    types = result.joint_types
    # Per joint type, the rate in its unit: deg/s for revolute joints, m/s for prismatic ones.
    rates = np.abs(result.qdot).max(axis=0)
    for kind, key, scale in (
        ("revolute", "peak_joint_rate_deg_s", 180.0 / np.pi),
        ("prismatic", "peak_joint_rate_m_s", 1.0),
    ):
        if kind in types or (kind == "revolute" and not types):
            s[key] = {
                n: float(rates[k] * scale) for k, n in enumerate(result.joint_names) if types[k] == kind
            }
    if "joint_moment" in result.data:
        trimmed = result.joint_moment[0]
        s["joints"] = {}
        for k, n in enumerate(result.joint_names):
            load = "moment_N_m" if types[k] == "revolute" else "force_N"
            s["joints"][n] = {
                "type": types[k],
                f"trim_{load}": float(trimmed[k]),
                f"peak_{load}": float(np.abs(result.joint_moment[:, k]).max()),
                "peak_abs_power_W": float(np.abs(result.joint_power[:, k]).max()),
                "peak_power_drawn_W": float(max(result.joint_power[:, k].max(), 0.0)),
                "peak_power_returned_W": float(max(-result.joint_power[:, k].min(), 0.0)),
                "energy_drawn_J": float(result.joint_energy_drawn[-1, k]),
                "energy_returned_J": float(result.joint_energy_returned[-1, k]),
                f"peak_paper_minus_exact_{load[load.index('_') + 1 :]}": float(
                    np.abs(result.joint_moment_paper[:, k] - result.joint_moment[:, k]).max()
                ),
            }
            drives = result.attrs.get("drives", {})
            if drives.get(n, "ideal") != "ideal":
                # a load-driven joint: how far it stayed from its command, what its motor drew
                error = np.abs(result.q[:, k] - result.q_command[:, k]).max()
                s["joints"][n]["drive"] = drives[n]
                tau = float(np.abs(result.joint_drive_torque[:, k]).max())
                if drives[n] == "servo":
                    revolute = types[k] == "revolute"
                    final = abs(result.q[-1, k] - result.q_command[-1, k])
                    start = abs(result.q[0, k] - result.q_command[0, k])  # the loop's static error under load
                    for what, value in (("start", start), ("peak", error), ("final", final)):
                        key = f"{what}_tracking_error_" + ("deg" if revolute else "m")
                        s["joints"][n][key] = float(np.degrees(value) if revolute else value)
                    s["joints"][n][f"peak_servo_{load}"] = tau
                    spans = result.saturation_intervals(n)
                    s["joints"][n]["saturated_s"] = float(sum(b - a for a, b in spans))
                    s["joints"][n]["saturation_intervals_s"] = [[a, b] for a, b in spans]
                elif drives[n] == "spring":
                    s["joints"][n][f"peak_structural_{load}"] = tau
            if (
                "joint_electrical_power" in result.data
                and np.isfinite(result.joint_electrical_power[:, k]).all()
            ):
                s["joints"][n]["peak_electrical_power_W"] = float(result.joint_electrical_power[:, k].max())
                s["joints"][n]["electrical_energy_J"] = float(result.joint_electrical_energy[-1, k])
        s["phases"] = result.phase_records()
    if result.status != "completed":
        s["failure"] = {"time": result.failure_time, "reason": result.failure_reason}
    return s


def _summary_text(s: dict) -> str:
    lines = [f"{s['maneuver']} on {s['aircraft']} ({s['aero']}): {s['status']}, {s['t_end']:g} s"]
    if s.get("trim"):
        tr = s["trim"]
        lines.append(
            f"trim: {tr['speed']:g} m/s at {tr['altitude']:g} m, alpha {tr['alpha_deg']:.3f} deg, "
            + (
                f"trim joints {tr['delta_deg']:.3f} deg, "
                if "delta_deg" in tr
                else f"trim joints {tr.get('delta', 0.0):.4f} m, "
            )
            + f"thrust {tr['thrust']:.2f} N"
        )
    for key in (
        "altitude_min_max_m",
        "airspeed_min_max_m_s",
        "alpha_min_max_deg",
        "pitch_rate_min_max_deg_s",
    ):
        lo, hi = s[key]
        lines.append(f"{key:<28s} {lo:12.4f} {hi:12.4f}")
    lines.append(
        "peak |morphing moment|, N m: "
        + "  ".join(f"{k} {v:.3f}" for k, v in s["peak_morphing_moment_N_m"].items())
    )
    lines.append(
        "peak |morphing force|, N:    "
        + "  ".join(f"{k} {v:.3f}" for k, v in s["peak_morphing_force_N"].items())
    )
    if "joints" in s:
        lines.append("")
        head = (
            "trim Q",
            "peak |Q|",
            "peak |P|",
            "P drawn",
            "P returned",
            "E drawn",
            "E returned",
            "paper-exact",
            "peak rate",
        )
        prismatic = any(j["type"] == "prismatic" for j in s["joints"].values())
        load, rate = ("N m|N", "deg/s|m/s") if prismatic else ("N m", "deg/s")
        units = (load, load, "W", "W", "W", "J", "J", load, rate)
        width = max(16, *(len(n) + 3 for n in s["joints"]))
        lines.append(f"{'joint':<{width}s}" + "".join(f"{h:>12s}" for h in head))
        lines.append(f"{'':<{width}s}" + "".join(f"{u:>12s}" for u in units))
        lines.append(
            "(power P = Q qdot: drawn when P > 0, returned by the joint to its actuator when P < 0; "
            "returned amounts are positive)"
        )
        if prismatic:
            lines.append("(N m and deg/s for revolute joints; N and m/s for the prismatic ones, marked *)")
        all_rates = {**s.get("peak_joint_rate_deg_s", {}), **s.get("peak_joint_rate_m_s", {})}
        for n, j in s["joints"].items():
            key = "moment_N_m" if j["type"] == "revolute" else "force_N"
            vals = (
                j[f"trim_{key}"],
                j[f"peak_{key}"],
                j["peak_abs_power_W"],
                j["peak_power_drawn_W"],
                j["peak_power_returned_W"],
                j["energy_drawn_J"],
                j["energy_returned_J"],
                j[f"peak_paper_minus_exact_{key[key.index('_') + 1 :]}"],
                all_rates[n],
            )
            label = n + (" *" if j["type"] == "prismatic" else "")
            lines.append(f"{label:<{width}s}" + "".join(f"{round(v, 3) + 0.0:12.3f}" for v in vals))
        for n, j in s["joints"].items():
            extra = []
            for key, text, unit in (
                ("start_tracking_error_deg", "|q - q_command| at the start (static, under load)", "deg"),
                ("start_tracking_error_m", "|q - q_command| at the start (static, under load)", "m"),
                ("peak_tracking_error_deg", "peak", "deg"),
                ("peak_tracking_error_m", "peak", "m"),
                ("final_tracking_error_deg", "at the end", "deg"),
                ("final_tracking_error_m", "at the end", "m"),
                ("peak_servo_moment_N_m", "peak |servo torque| (Q plus the rotor's N^2 J_r qddot)", "N m"),
                ("peak_servo_force_N", "peak |servo force| (Q plus the rotor's N^2 J_r qddot)", "N"),
                ("peak_structural_moment_N_m", "peak |structural moment|", "N m"),
                ("peak_structural_force_N", "peak |structural force|", "N"),
                ("peak_electrical_power_W", "peak electrical power", "W"),
                ("electrical_energy_J", "electrical energy", "J"),
            ):
                if key in j:
                    extra.append(f"{text} {j[key]:.3f} {unit}")
            if "saturation_intervals_s" in j:
                spans = j["saturation_intervals_s"]
                shown = ", ".join(f"{a:.2f}-{b:.2f}" for a, b in spans[:4])
                shown += ", ..." if len(spans) > 4 else ""
                extra.append(f"saturated {j['saturated_s']:.3f} s" + (f" ({shown} s)" if spans else ""))
            if extra:
                lines.append(f"{n} ({j.get('drive', 'ideal')}): " + ", ".join(extra))
        passive = {n for n, j in s["joints"].items() if j.get("drive") in ("spring", "free")}
        if passive:
            lines.append(
                f"(the phases' energies are the actuators'; {', '.join(sorted(passive))}: a spring's or a "
                "free hinge's P is the structure's, not an actuator's)"
            )
        for ph in s.get("phases", []):
            if ph["phase"] == "all":
                continue
            drawn = sum(v for n, v in ph["energy_drawn_J"].items() if n not in passive)
            back = sum(v for n, v in ph["energy_returned_J"].items() if n not in passive)
            electrical = ph.get("electrical_energy_J") or {}
            line = (
                f"phase {ph['phase']:<12s} {ph['t0']:6.2f}-{ph['t1']:6.2f} s: energy drawn {drawn:9.3f} J, "
                f"returned {back:9.3f} J (all actuators)"
            )
            if electrical:
                line += f", electrical {sum(electrical.values()):9.3f} J (the servos' motors)"
            lines.append(line)
    else:
        for key, unit in (("peak_joint_rate_deg_s", "deg/s"), ("peak_joint_rate_m_s", "m/s")):
            if s.get(key):
                lines.append(f"{'joint':<18s} {'peak rate, ' + unit:>18s}")
                lines.extend(f"{n:<18s} {v:18.3f}" for n, v in s[key].items())
    if "failure" in s:
        lines.append(f"FAILED at t = {s['failure']['time']:g} s: {s['failure']['reason']}")
    return "\n".join(lines) + "\n"


def _write_figures(result, out: Path, aircraft=None) -> list[Path]:
    """The result's figures, drawn by figure processes."""
    from .figure_workers import FigureWorkers

    with FigureWorkers() as pool:
        return pool.write(result, out, aircraft)


def _servo_keys_arg(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--servo",
        metavar="KEY=VALUE,...",
        help="with servos put on the ideal actuators: their other [[actuator]] keys "
        "(docs/aircraft-format.md): speed_max, gear_ratio, rotor_inertia, torque_constant, resistance, "
        "efficiency, regeneration (true/false); a torque_constant gives the motor's current, "
        "electrical power and energy (gear_ratio=100,rotor_inertia=2e-5,torque_constant=0.05,...)",
    )


def _servo_keys(text: str | None) -> dict:
    """--servo: key=value pairs for Aircraft.with_servos."""
    if not text:
        return {}
    out: dict = {}
    for item in text.split(","):
        if not item.strip():
            continue
        key, sep, value = item.partition("=")
        key, value = key.strip(), value.strip()
        if not sep:
            raise InputError(f"--servo {text!r} is invalid: {item!r} is not key=value")
        if key == "regeneration":
            if value not in ("true", "false"):
                raise InputError(f"--servo regeneration={value!r} is invalid: give true or false")
            out[key] = value == "true"
            continue
        try:
            out[key] = float(value)
        except ValueError:
            raise InputError(f"--servo {key}={value!r} is invalid: give a number") from None
    return out


def _torque_limits(text: str | None) -> float | dict[str, float]:
    """--torque-max: one number, or joint=value pairs."""
    if text is None:
        raise InputError("--actuator-model servo needs --torque-max (N m: one number, or joint=value pairs)")
    try:
        if "=" not in text:
            value: float | dict[str, float] = float(text)
        else:
            value = {k.strip(): float(v) for k, v in (item.split("=", 1) for item in text.split(",") if item)}
    except ValueError:
        raise InputError(
            f"--torque-max {text!r} is invalid: give a number of N m, or joint=value pairs"
        ) from None
    values = value.values() if isinstance(value, dict) else [value]
    if not all(math.isfinite(v) and v > 0.0 for v in values):
        raise InputError(f"--torque-max {text!r} is invalid: every limit must be a number > 0 N m (N)")
    return value


def _run(args: argparse.Namespace) -> int:
    import contextlib

    from .errors import SimulationError
    from .figure_workers import FigureWorkers
    from .io.aircraft_file import gull_wing
    from .io.maneuver import load_maneuver
    from .simulation.run import simulate

    formats = list(dict.fromkeys(f.strip() for f in args.format.split(",") if f.strip()))
    bad = [f for f in formats if f not in ("nc", "csv")]
    if bad or not formats:
        raise InputError(f"--format {args.format!r} is invalid: give nc, csv or nc,csv")
    aircraft = _aircraft(args.aircraft) or gull_wing()
    if args.actuator_model == "servo":
        aircraft = aircraft.with_servos(_torque_limits(args.torque_max), **_servo_keys(args.servo))
    elif args.torque_max is not None or args.servo is not None:
        option = "--torque-max" if args.torque_max is not None else "--servo"
        raise InputError(f"{option} is a servo's: give it with --actuator-model servo")
    if args.bending_hz is not None:
        from .structure import with_bending

        if not (math.isfinite(args.bending_hz) and args.bending_hz > 0.0):
            raise InputError(f"--bending-hz {args.bending_hz:g} is invalid: it must be a frequency > 0 Hz")
        damping = 0.02 if args.bending_damping is None else args.bending_damping
        if not (math.isfinite(damping) and damping >= 0.0):
            raise InputError(f"--bending-damping {damping:g} is invalid: it must be a damping ratio >= 0")

        joints = (
            [j.strip() for j in args.bending_joints.split(",") if j.strip()] if args.bending_joints else None
        )
        unknown = [j for j in joints or [] if j not in aircraft.joint_types]
        if unknown:
            raise InputError(
                f"--bending-joints: {', '.join(map(repr, unknown))} is not a joint "
                f"(joints: {', '.join(aircraft.joint_names)})"
            )
        aircraft = with_bending(aircraft, args.bending_hz, joints, damping)
    elif args.bending_joints is not None or args.bending_damping is not None:
        option = "--bending-joints" if args.bending_joints is not None else "--bending-damping"
        raise InputError(f"{option}: give the bending frequency too (--bending-hz)")
    maneuver = load_maneuver(args.maneuver)
    out = args.out or Path("results") / maneuver.name
    wake_at: list[float] = []
    for item in (args.wake_at or "").split(","):
        if item.strip():
            try:
                wake_at.append(float(item))
            except ValueError:
                raise InputError(f"--wake-at {args.wake_at!r} is invalid: give times in s (15,16)") from None
    failed = figure_error = None
    figures: list[Path] = []
    with contextlib.ExitStack() as stack:
        # Started now, the figure processes import matplotlib while the flight is
        # simulated; stopped on any error (and joined at the end).
        workers = None if args.no_plots else stack.enter_context(FigureWorkers())
        try:
            result = simulate(
                aircraft,
                maneuver,
                t_end=args.t_end,
                dt=args.dt,
                output_dt=args.output_dt,
                aero=args.aero,
                method=args.method,
                progress=False if args.no_progress else None,
                wake_at=wake_at,
            )
        except SimulationError as e:
            result, failed = e.result, e
        out.mkdir(parents=True, exist_ok=True)
        # The figures are drawn in the figure processes while the files are written here.
        figures_done = workers.submit(result, out, aircraft) if workers is not None and len(result) else None
        written = [result.save(out / f"result.{f}").name for f in formats]
        for t_w, snapshot in sorted(result.wakes.items()):
            written.append(snapshot.write_vtk(out / f"wake_{t_w:g}.vtu").name)
            if not args.no_plots:
                import matplotlib.pyplot as plt

                from .plotting import plot_wake

                fig = plot_wake(
                    snapshot,
                    title=f"{maneuver.name}: the lattice and its near wake at {t_w:g} s",
                    extent=3.0 * aircraft.reference.span,
                )
                fig.savefig(out / f"wake_{t_w:g}.png", dpi=110)
                plt.close(fig)
                written.append(f"wake_{t_w:g}.png")
        summary = _summary(result)
        (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n", encoding="utf-8")
        text = _summary_text(summary)
        (out / "summary.txt").write_text(text, encoding="utf-8")
        written += ["summary.json", "summary.txt"]
        if figures_done is not None:
            try:
                figures = figures_done()
            except Exception as e:  # the results are written; say what failed
                figure_error = e
    print(text, end="")
    print(f"wrote {out}/{', '.join(written)}" + (f" and {len(figures)} figures" if figures else ""))
    if figure_error is not None:
        print(
            f"morphwing run: the figures failed: {type(figure_error).__name__}: {figure_error}",
            file=sys.stderr,
        )
    if failed is not None:
        print(f"morphwing run: error: {failed}", file=sys.stderr)
        return 3
    return 1 if figure_error is not None else 0


def _sweep_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "sweep",
        help="run a maneuver over a grid of parameter values, in parallel",
        description=(
            "Run a maneuver for every combination of the --set values (any numeric key of the "
            "aircraft or maneuver file: maneuver.actuators.omega_scale, maneuver.trim.speed, "
            "aircraft.drag.cd0, aircraft.body[1].mass, aircraft.actuator[*].omega, ...) on local "
            "processes or a Dask cluster, writing each finished case to OUT/cases/ (an interrupted "
            "sweep resumes), the table to OUT/sweep.csv and, for one swept key, the peak power per "
            "joint against it with linear fits (OUT/peak_power.png, OUT/fit.json; the paper's Fig. 11): "
            "peak |power| by default, or the peak power drawn or returned (--power)."
        ),
    )
    p.add_argument("maneuver", help="a shipped maneuver name or a maneuver TOML file")
    p.add_argument(
        "--set",
        action="append",
        required=True,
        metavar="KEY=VALUES",
        help="a key and its values: start:stop:count or a comma list (repeat for a grid)",
    )
    p.add_argument("--aircraft", help="aircraft TOML file, or gull-wing (the default: the paper's gull-wing)")
    p.add_argument("--out", type=Path, help="output folder (default: results/sweep-<maneuver>)")
    p.add_argument("--workers", type=int, help="local worker processes (default: one per core)")
    p.add_argument("--dask", metavar="ADDRESS", help="run on the Dask scheduler at ADDRESS instead")
    p.add_argument("--dt", type=float, help="RK4 step, s (default: the maneuver's)")
    p.add_argument("--t-end", type=float, help="duration, s (default: the maneuver's)")
    p.add_argument("--aero", choices=("quasi-steady", "quasi-unsteady", "none"), help="aerodynamic model")
    p.add_argument(
        "--power",
        choices=("abs", "drawn", "returned"),
        default="abs",
        help="the peak power fitted and drawn for one swept key: |P| (default, what an actuator is "
        "sized for), the power drawn (P > 0) or the power returned (P < 0, as a positive amount)",
    )
    p.add_argument("--no-progress", action="store_true", help="hide the progress bar")


def _sweep(args: argparse.Namespace) -> int:
    import matplotlib.pyplot as plt

    from .io.aircraft_file import gull_wing
    from .io.maneuver import load_maneuver
    from .plotting import plot_peak_power_vs_bandwidth
    from .sweep import fit_where_linear, parse_values, sweep

    params = {}
    for item in args.set:
        key, sep, values = item.partition("=")
        if not sep:
            raise InputError(f"--set {item!r} is invalid: write KEY=VALUES")
        params[key.strip()] = parse_values(values)
    aircraft = _aircraft(args.aircraft) or gull_wing()
    maneuver = load_maneuver(args.maneuver)
    out = args.out or Path("results") / f"sweep-{maneuver.name}"
    options = {
        k: v for k, v in (("dt", args.dt), ("t_end", args.t_end), ("aero", args.aero)) if v is not None
    }
    executor = None
    client = None
    if args.dask:
        try:
            from distributed import Client
        except ImportError:
            raise InputError(
                "--dask needs the Dask distributed package: pip install 'morphwing[dask]'"
            ) from None
        client = Client(args.dask)
        executor = client.get_executor()
    try:
        res = sweep(
            maneuver,
            params,
            aircraft=aircraft,
            out=out,
            executor=executor,
            max_workers=args.workers,
            progress=False if args.no_progress else None,
            **options,
        )
    finally:
        if client is not None:
            client.close()
    table = res.table
    print(f"{len(table)} cases ({res.ran} run, {res.reused} reused) -> {out}/sweep.csv")
    if len(params) == 1:
        key = next(iter(params))
        x = table[key].to_numpy()
        column = {"abs": "peak_abs_power[", "drawn": "peak_power_drawn[", "returned": "peak_power_returned["}
        prefix = column[args.power]
        cols = [c for c in table.columns if c.startswith(prefix)]
        names = [c[len(prefix) : -1] for c in cols]
        peak = table[cols].to_numpy()
        fit = {}
        # a case is outside the linear range once any joint rides its rate limit
        flags = [c for c in table.columns if c.startswith("rate_limited[")]
        limited = table[flags].max(axis=1).to_numpy() if flags else None
        for n, c in zip(names, cols, strict=True):
            if len(x) >= 2 and table[c].abs().max() > 0:
                fit[n] = fit_where_linear(x, table[c].to_numpy(), limited)
        (out / "fit.json").write_text(
            json.dumps({"quantity": f"peak power ({args.power}), W", **fit}, indent=1),
            encoding="utf-8",
        )
        lines = {n: (f["slope"], f["intercept"], f["r2"], *f["range"]) for n, f in fit.items()}
        fig = plot_peak_power_vs_bandwidth(x, peak, names, lines, quantity=args.power)
        fig.axes[0].set_xlabel(key)
        fig.savefig(out / "peak_power.png", dpi=130)
        plt.close(fig)
        for n, f in fit.items():
            print(
                f"  peak power ({args.power}) {n:<16s} = {f['slope']:10.3f} x + {f['intercept']:10.3f}   "
                f"R^2 = {f['r2']:.5f}, over {f['over']} ({key} {f['range'][0]:g} to {f['range'][1]:g})"
            )
    return 0


def _plot_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "plot",
        help="redraw the figures of a saved result",
        description="Read a result written by 'morphwing run' (result.nc or result.csv) "
        "and write its figures.",
    )
    p.add_argument("result", type=Path, help="result.nc or result.csv")
    p.add_argument("--out", type=Path, help="folder for the PNGs (default: beside the result)")
    p.add_argument(
        "--aircraft",
        help="aircraft file or gull-wing, for the snapshots along the trajectory (default: the "
        "gull-wing if the result is of it, else none)",
    )


def _plot(args: argparse.Namespace) -> int:
    from .io.aircraft_file import gull_wing
    from .simulation.result import load_result

    result = load_result(args.result)
    out = args.out or args.result.parent
    out.mkdir(parents=True, exist_ok=True)
    if args.aircraft:
        aircraft = _aircraft(args.aircraft)
    else:
        aircraft = gull_wing() if result.attrs.get("aircraft") == "gull-wing" else None
    if aircraft is not None and len(aircraft.joint_names) != len(result.joint_names):
        raise InputError(
            f"--aircraft: {aircraft.name!r} has {len(aircraft.joint_names)} joints, the result "
            f"{len(result.joint_names)}"
        )
    figures = _write_figures(result, out, aircraft)
    print(f"wrote {len(figures)} figures to {out}")
    return 0


def _aircraft_arg(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "aircraft",
        nargs="?",
        default=None,
        help="aircraft TOML file, or gull-wing (the default: the shipped gull-wing)",
    )
    p.add_argument("--aircraft", dest="aircraft_option", help="the same as the positional AIRCRAFT")


def _load_named_aircraft(args: argparse.Namespace):
    from .io.aircraft_file import gull_wing

    if args.aircraft is not None and args.aircraft_option is not None:
        raise InputError("give the aircraft once: as AIRCRAFT or as --aircraft, not both")
    name = args.aircraft if args.aircraft is not None else args.aircraft_option
    if name is None or name in SHIPPED_AIRCRAFT:
        return gull_wing(), True
    return _aircraft(name), False


def _flight_condition(args: argparse.Namespace, shipped: bool) -> tuple[float, float]:
    speed, altitude = args.speed, args.altitude
    if speed is None:
        if not shipped:
            raise InputError("--speed: give the airspeed, m/s (defaults only for the shipped gull-wing)")
        speed = 70.0
    if altitude is None:
        altitude = 1000.0 if shipped else 0.0
    return speed, altitude


def _condition_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("--speed", type=float, help="airspeed, m/s (gull-wing default: 70)")
    p.add_argument(
        "--altitude", type=float, help="altitude, m, ISA density (gull-wing default: 1000, else 0)"
    )
    _shape_args(p)


def _stability_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "stability",
        help="stability and control derivatives, neutral point and static margin",
        description=(
            "The vortex lattice's stability and control derivatives (body and stability axes, "
            "moments and rates about the reference point; per rad, per unit p b/2V, q c/2V, r b/2V, "
            "per rad or m of each joint), the neutral point and the static margin. Without "
            "--alpha-deg the aircraft is trimmed for level flight at --speed and --altitude."
        ),
    )
    _aircraft_arg(p)
    _condition_args(p)
    p.add_argument("--alpha-deg", type=float, help="angle of attack, deg (default: the trim's)")
    p.add_argument("--beta-deg", type=float, default=0.0, help="sideslip, deg (default 0)")
    p.add_argument("--json", action="store_true", help="print a JSON object instead of a table")


def _stability(args: argparse.Namespace) -> int:
    from .description.atmosphere import isa
    from .flight.stability import stability_derivatives
    from .flight.trim import trim

    aircraft, shipped = _load_named_aircraft(args)
    speed, altitude = _flight_condition(args, shipped)
    q = _shape(aircraft, args)
    header = ""
    if args.alpha_deg is None:
        tr = trim(aircraft, speed, altitude, q=q)
        alpha, q = tr.alpha_deg, tr.q
        header = (
            f"trimmed at {speed:g} m/s, {altitude:g} m: alpha {tr.alpha_deg:.4f} deg, trim deflection "
            + (f"{tr.delta_deg:.4f} deg" if tr.delta_unit == "rad" else f"{tr.delta:.5f} m")
            + f", thrust {tr.thrust:.4g} N"
        )
    else:
        alpha = args.alpha_deg
    op = OperatingPoint(speed=speed, alpha_deg=alpha, beta_deg=args.beta_deg, density=isa(altitude).density)
    sd = stability_derivatives(aircraft, op, q=q)
    if args.json:
        print(json.dumps(sd.to_dict()))
    else:
        print(f"{aircraft.name}: {aircraft.n_panels} panels. {header}")
        print(sd.table(), end="")
    return 0


def _modes_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "modes",
        help="the linear model's modes at a trim, or along a morphing path",
        description=(
            "Trim for level flight, linearize the whole flight model (rigid body, joints and "
            "actuators, the lattice) and print its modes. With --along, the modes at each shape of "
            "a joint path (re-trimmed at each unless --no-retrim), printed and plotted against the "
            "joint coordinate with a root-locus view (modes_along.png in --out)."
        ),
    )
    _aircraft_arg(p)
    _condition_args(p)
    p.add_argument(
        "--along",
        action="append",
        metavar="JOINT=FROM:TO:N",
        help="a joint path, deg (m for prismatic); repeat for joints that move together (same N)",
    )
    p.add_argument("--no-retrim", action="store_true", help="keep the first shape's trim along the path")
    p.add_argument(
        "--aero",
        choices=("quasi-steady", "quasi-unsteady"),
        default="quasi-steady",
        help="the lattice's model (default quasi-steady); the trim needs a lattice",
    )
    p.add_argument(
        "--out", type=Path, help="output folder for modes.json and the figure (default results/modes)"
    )
    p.add_argument("--json", action="store_true", help="print a JSON object instead of tables")
    p.add_argument("--no-progress", action="store_true", help="hide the progress bar")


def _parse_along(aircraft, specs: list[str]) -> dict:
    import numpy as np

    names = aircraft.joint_names
    units = dict(zip(aircraft.joint_names, aircraft.joint_units(), strict=True))
    path = {}
    for spec in specs:
        key, sep, rng = spec.partition("=")
        parts = rng.split(":")
        if not sep or len(parts) != 3:
            raise InputError(f"--along {spec!r} is invalid: write JOINT=FROM:TO:N (deg, m for prismatic)")
        if key not in names:
            raise InputError(f"--along {spec!r}: {key!r} is not a joint (joints: {', '.join(names)})")
        try:
            lo, hi, n = float(parts[0]), float(parts[1]), int(parts[2])
        except ValueError:
            raise InputError(f"--along {spec!r} is invalid: FROM and TO are numbers, N an integer") from None
        if n < 2 or not (math.isfinite(lo) and math.isfinite(hi)):
            raise InputError(f"--along {spec!r} is invalid: N must be >= 2 and FROM, TO finite")
        path[key] = np.linspace(lo, hi, n) * units[key]
    return path


def _modes(args: argparse.Namespace) -> int:
    from .flight.stability import linearize, modes_along
    from .flight.trim import trim
    from .plotting import plt

    aircraft, shipped = _load_named_aircraft(args)
    speed, altitude = _flight_condition(args, shipped)
    out = args.out or Path("results") / "modes"
    if not args.along:
        q = _shape(aircraft, args)
        tr = trim(aircraft, speed, altitude, q=q)
        lm = linearize(aircraft, tr, aero=args.aero)
        modes = lm.modes()
        data = {
            "speed": speed,
            "altitude": altitude,
            "alpha_deg": tr.alpha_deg,
            "modes": [m.to_dict() for m in modes],
            "largest_residual": float(abs(lm.residual).max()),
            "jacobian_error": lm.jacobian_error,
        }
        out.mkdir(parents=True, exist_ok=True)
        (out / "modes.json").write_text(json.dumps(data, indent=2) + "\n", encoding="utf-8")
        if args.json:
            print(json.dumps(data))
        else:
            print(
                f"{aircraft.name}: trimmed at {speed:g} m/s, {altitude:g} m (alpha {tr.alpha_deg:.4f} deg); "
                f"{len(lm.state_names)} states, {args.aero} lattice"
            )
            print(lm.modes_table(), end="")
            print(f"wrote {out / 'modes.json'}")
        return 0
    if args.q_deg is not None or args.q is not None:
        raise InputError("--q-deg/--q and --along: the path gives the shapes; the other joints stay at q0")
    path = _parse_along(aircraft, args.along)
    along = modes_along(
        aircraft,
        path,
        speed=speed,
        altitude=altitude,
        retrim=not args.no_retrim,
        aero=args.aero,
        progress=False if args.no_progress else None,
    )
    out.mkdir(parents=True, exist_ok=True)
    data = {"speed": speed, "altitude": altitude, **along.to_dict()}
    (out / "modes_along.json").write_text(json.dumps(data, indent=2) + "\n", encoding="utf-8")
    fig = along.plot(f"{aircraft.name}: flight modes along the path, {speed:g} m/s, {altitude:g} m")
    fig.savefig(out / "modes_along.png", dpi=120)
    plt.close(fig)
    if args.json:
        print(json.dumps(data))
    else:
        print(along.table(), end="")
        print(f"wrote {out / 'modes_along.json'} and {out / 'modes_along.png'}")
    return 0 if not along.failures else 3


def _size_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "size",
        help="the smallest servo torque limits with which a maneuver's joints track within an error",
        description="Size the servos of an aircraft for a maneuver: the smallest common scale of their "
        "torque limits with which every sized joint's peak |q - q_command| stays within --max-error-deg, "
        "found by bisection on whole flights. An aircraft without servos gets them on its ideal "
        "actuators (but the trim joints'), with their bandwidth and the starting limits of --torque-max "
        "(default: each joint's peak moment in the maneuver on ideal actuators). Writes sizing.json, "
        "sizing.txt and sizing.png.",
    )
    p.add_argument("maneuver", help="a shipped maneuver name or a maneuver TOML file")
    p.add_argument("--aircraft", help="aircraft TOML file, or gull-wing (the default: the paper's gull-wing)")
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument(
        "--max-error-deg", type=float, help="the peak tracking error allowed, deg (revolute joints)"
    )
    g.add_argument(
        "--max-error", type=float, help="the peak tracking error allowed, rad (m for a prismatic joint)"
    )
    p.add_argument(
        "--torque-max",
        help="the starting torque limits of servos put on ideal actuators, N m (N): one number or "
        "joint=value pairs (default: the ideal flight's peak moments)",
    )
    _servo_keys_arg(p)
    p.add_argument("--joints", help="comma-separated joints to size (default: every servo)")
    p.add_argument(
        "--reference",
        choices=("unlimited", "command"),
        default="unlimited",
        help="what the error is measured against: unlimited (default), the motion with no torque limit, "
        "so that it is the lag the limit causes (a step command's own error is the step); command",
    )
    p.add_argument("--out", type=Path, help="output folder (default: results/size-<maneuver>)")
    p.add_argument("--dt", type=float, help="RK4 step, s (default: the maneuver's)")
    p.add_argument("--t-end", type=float, help="duration, s (default: the maneuver's)")
    p.add_argument("--aero", choices=("quasi-steady", "quasi-unsteady", "none"), help="aerodynamic model")
    p.add_argument(
        "--rel-tol", type=float, default=0.02, help="relative tolerance on the scale (default 0.02)"
    )
    p.add_argument("--no-plots", action="store_true", help="write no figure")
    p.add_argument("--json", action="store_true", help="print a JSON object instead of a table")
    p.add_argument("--no-progress", action="store_true", help="hide the progress bar")


def _size(args: argparse.Namespace) -> int:
    import numpy as np

    from .io.aircraft_file import gull_wing
    from .io.maneuver import load_maneuver
    from .simulation.run import simulate
    from .sizing import size_servos

    aircraft = _aircraft(args.aircraft) or gull_wing()
    maneuver = load_maneuver(args.maneuver)
    kw = {"t_end": args.t_end, "dt": args.dt, "aero": args.aero}
    start = None
    if not any(a.kind == "servo" for a in aircraft.actuators):
        if args.torque_max is not None:
            limits = _torque_limits(args.torque_max)
        else:  # the ideal flight's peak moments, as a start
            ideal = simulate(aircraft, maneuver, progress=False, **kw)
            trim = {n for n, _ in aircraft.trim_joints}
            peaks = np.abs(ideal.joint_moment).max(axis=0)
            floor = max(1e-6 * float(peaks.max(initial=0.0)), 1e-9)  # (a joint the flight never loads)
            named = zip(aircraft.joint_names, peaks, strict=True)
            limits = {n: max(float(p), floor) for n, p in named if n not in trim}
            start = limits
        aircraft = aircraft.with_servos(limits, **_servo_keys(args.servo))
    elif args.servo is not None:
        raise InputError("--servo: this aircraft has servos already; their keys are in its file")
    elif args.torque_max is not None:
        raise InputError(
            "--torque-max: this aircraft has servos already; their torque_max keys are the start"
        )
    types = aircraft.joint_types
    joints = [j.strip() for j in args.joints.split(",") if j.strip()] if args.joints else None
    if args.max_error_deg is not None:
        sized = joints or [a.joint for a in aircraft.actuators if a.kind == "servo"]
        prismatic = [j for j in sized if types.get(j) == "prismatic"]
        if prismatic:
            raise InputError(
                f"--max-error-deg: {', '.join(prismatic)} is prismatic; give --max-error (rad, or m) instead"
            )
        if not (math.isfinite(args.max_error_deg) and args.max_error_deg > 0.0):
            raise InputError(f"--max-error-deg {args.max_error_deg:g} is invalid: it must be > 0 deg")
        max_error = math.radians(args.max_error_deg)
    else:
        if not (math.isfinite(args.max_error) and args.max_error > 0.0):
            raise InputError(f"--max-error {args.max_error:g} is invalid: it must be > 0 (rad, or m)")
        max_error = args.max_error
    sizing = size_servos(
        aircraft,
        maneuver,
        max_error,
        joints=joints,
        reference=args.reference,
        rel_tol=args.rel_tol,
        progress=False if args.no_progress else None,
        **kw,
    )
    out = args.out or Path("results") / f"size-{maneuver.name}"
    out.mkdir(parents=True, exist_ok=True)
    data = {"aircraft": aircraft.name, "maneuver": maneuver.name, **sizing.to_dict()}
    if start is not None:
        data["start"] = "the ideal flight's peak moments"
    (out / "sizing.json").write_text(json.dumps(data, indent=2) + "\n", encoding="utf-8")
    units = {j: ("deg" if types.get(j) == "revolute" else "m") for j in sizing.joints}

    def shown(j: str, e: float) -> str:
        return f"{math.degrees(e):10.3f} deg" if units[j] == "deg" else f"{e:10.4g} m  "

    lines = [
        f"servo sizing for {maneuver.name} on {aircraft.name}: {sizing.flights} flights, scale "
        f"{sizing.scale:.4g} on the starting limits"
        + (" (the ideal flight's peak moments)" if start is not None else "")
        + "; error against "
        + ("the motion with no torque limit" if sizing.reference == "unlimited" else "the command"),
        # (against the unlimited motion, the unlimited flight's own error is zero: no column)
        f"{'joint':<16s} {'torque limit':>14s} {'peak error':>14s} {'asked':>14s}"
        + (f" {'no torque limit':>16s}" if sizing.reference == "command" else ""),
    ]
    for j in sizing.joints:
        load = "N m" if types.get(j) == "revolute" else "N"
        lines.append(
            f"{j:<16s} {sizing.torque_max[j]:10.3f} {load:<3s} {shown(j, sizing.error[j])} "
            f"{shown(j, sizing.max_error)}"
            + (f"   {shown(j, sizing.unlimited_error[j])}" if sizing.reference == "command" else "")
        )
    text = "\n".join(lines) + "\n"
    (out / "sizing.txt").write_text(text, encoding="utf-8")
    written = ["sizing.json", "sizing.txt"]
    if not args.no_plots:
        from .plotting import plt

        fig = sizing.plot(f"{aircraft.name}, {maneuver.name}: servo sizing ({sizing.flights} flights)")
        fig.savefig(out / "sizing.png", dpi=110)
        plt.close(fig)
        written.append("sizing.png")
    if args.json:
        print(json.dumps(data))
    else:
        print(text, end="")
        print(f"wrote {', '.join(str(out / w) for w in written)}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="morphwing",
        description="Flight dynamics and actuator loads of morphing-wing aircraft.",
    )
    from . import __version__

    parser.add_argument("--version", action="version", version=f"morphwing {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    _run_parser(sub)
    _sweep_parser(sub)
    _plot_parser(sub)
    _aero_parser(sub)
    _plot_aircraft_parser(sub)
    _stability_parser(sub)
    _modes_parser(sub)
    _size_parser(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)

    def show(message, category, filename, lineno, file=None, line=None) -> None:
        # A warning reads as the command's own message, not as a source line.
        print(f"morphwing {args.command}: warning: {message}", file=sys.stderr)

    previous = warnings.showwarning
    warnings.showwarning = show
    try:
        commands = {
            "run": _run,
            "sweep": _sweep,
            "plot": _plot,
            "aero": _aero,
            "plot-aircraft": _plot_aircraft,
            "stability": _stability,
            "modes": _modes,
            "size": _size,
        }
        return commands[args.command](args)
    except MorphwingError as e:
        print(f"morphwing {args.command}: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"morphwing {args.command}: interrupted", file=sys.stderr)
        return 130
    finally:
        warnings.showwarning = previous


if __name__ == "__main__":
    raise SystemExit(main())
