"""The wake's part in the actuator loads: the gull-wing's symmetric flattening
flown on the quasi-steady and on the unsteady lattice, at actuator
bandwidths up to the rate limit (docs/paper-reproduction.md, the unsteady
lattice).

The flattening of the shipped ``flatten`` maneuver (wings and winglets to 0
at 15 s, back at 20 s) is flown here at 0.5 s and 3.0 s of a 5-s flight:
before it the aircraft holds a trimmed steady flight, a fixed point of either
lattice (trimmed on its own lattice), so nothing is lost by starting later.
Each case prints the peak |Q_j| and |P_j| of the left wing and winglet joints
and their energies, on both lattices, and the moments of the two lattices'
steady flights (trimmed, and held flat at 2.9 s): the part of their
difference that is not the wake's lag; ``--out`` also writes the figure of
the joint moments and powers.

``--turn`` flies the shipped ``turn`` instead (the left wing and winglet
flattened for 1.5 s, an open-loop roll into a turn), commanded at 0.5 s and
back at 2.0 s of a 6-s flight, on both lattices at the nominal bandwidth:
the joint loads of all four wing joints and the aircraft's roll response
(``unsteady_turn.png``).

    python scripts/unsteady_study.py [--scales 0.5,0.75,1.0] [--turn] [--out docs/figures]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

import morphwing as mw
from morphwing.io.maneuver import parse_maneuver

JOINTS = ("left_wing", "left_winglet")


def early(name: str, moved: list[str], t_back: float, t_end: float, phases: tuple[str, str], scale=1.0):
    """``moved`` commanded flat at 0.5 s and back at ``t_back`` of a
    ``t_end``-s flight from the trim, actuators at ``scale`` times their
    natural frequency; the phases trimmed, ``phases[0]`` (0.5 s to
    ``t_back``), ``phases[1]`` (to the end)."""
    return parse_maneuver(
        {
            "name": name,
            "t_end": t_end,
            "dt": 0.005,
            "trim": {"speed": 70.0, "altitude": 1000.0},
            "actuators": {"omega_scale": scale},
            "command": [
                {"joints": moved, "t": 0.5, "q_deg": 0.0},
                {"joints": moved, "t": t_back, "q_deg": "start"},
            ],
            "phase": [
                {"name": "trimmed", "t0": 0.0, "t1": 0.5},
                {"name": phases[0], "t0": 0.5, "t1": t_back},
                {"name": phases[1], "t0": t_back, "t1": t_end},
            ],
        }
    )


def maneuver(scale: float) -> mw.Maneuver:
    """The flattening at 0.5 s and its return at 3.0 s, actuators at
    ``scale`` times their natural frequency."""
    moved = ["left_wing", "right_wing", "left_winglet", "right_winglet"]
    return early("flatten-early", moved, 3.0, 5.0, ("flattening", "return"), scale)


TURN_JOINTS = ("left_wing", "left_winglet", "right_wing", "right_winglet")


def turn_maneuver() -> mw.Maneuver:
    """The shipped turn's morphing (left wing and winglet flat for 1.5 s)
    commanded at 0.5 s of a 6-s flight."""
    return early("turn-early", ["left_wing", "left_winglet"], 2.0, 6.0, ("morphing", "after"))


def turn_peaks(r: mw.SimulationResult) -> dict[str, float]:
    """Peak |Q_j|, |P_j| and energy drawn of the four wing joints; the
    peak roll rate (deg/s), the roll angle at 2.0 s and at the end (deg), the
    heading change (deg) and the height lost (m) over the flight."""
    out = {}
    for name in TURN_JOINTS:
        j = r.joint_names.index(name)
        out[f"{name} |Q|max"] = float(np.abs(r.joint_moment[:, j]).max())
        out[f"{name} |P|max"] = float(np.abs(r.joint_power[:, j]).max())
        out[f"{name} drawn"] = float(r.joint_energy_drawn[-1, j])
    euler = np.degrees(r.euler_angles)
    k = int(np.searchsorted(r.time, 2.0))
    out["roll rate max"] = float(np.degrees(np.abs(r.omega_body[:, 0]).max()))
    out["roll at 2 s"] = float(euler[k, 0])
    out["roll at end"] = float(euler[-1, 0])
    heading = np.degrees(np.unwrap(r.euler_angles[:, 2]))
    out["heading change"] = float(heading[-1] - heading[0])
    out["height lost"] = float(r.position_ned[-1, 2] - r.position_ned[0, 2])
    return out


def turn_study(ac, out: Path | None) -> None:
    """The turn on both lattices: the table and ``unsteady_turn.png``."""
    runs = {}
    for aero in ("quasi-steady", "unsteady"):
        t0 = time.perf_counter()
        runs[aero] = mw.simulate(ac, turn_maneuver(), aero=aero, progress=None)
        print(f"turn, {aero}: {time.perf_counter() - t0:.1f} s wall for 6 s of flight")
    qs, un = turn_peaks(runs["quasi-steady"]), turn_peaks(runs["unsteady"])
    print(f"{'quantity':28s} {'quasi-steady':>14s} {'unsteady':>14s} {'difference':>12s}")
    for k in qs:
        rel = f"{100 * (un[k] - qs[k]) / abs(qs[k]):+.2f} %" if abs(qs[k]) > 1e-9 else ""
        print(f"{k:28s} {qs[k]:14.4f} {un[k]:14.4f} {rel:>12s}")
    if out is None:
        return
    import matplotlib.pyplot as plt

    out.mkdir(parents=True, exist_ok=True)
    fig, axes = plt.subplots(2, 3, figsize=(13.0, 6.5), sharex=True)
    for aero, color in (("quasi-steady", "tab:blue"), ("unsteady", "tab:red")):
        r = runs[aero]
        for col, name in enumerate(("left_wing", "left_winglet")):
            j = r.joint_names.index(name)
            axes[0, col].plot(r.time, r.joint_moment[:, j], color=color, lw=1.0, label=aero)
            axes[1, col].plot(r.time, r.joint_power[:, j], color=color, lw=1.0, label=aero)
            axes[0, col].set_title(f"{name}: joint moment Q_j (N m)")
            axes[1, col].set_title(f"{name}: joint power P_j (W)")
        axes[0, 2].plot(r.time, np.degrees(r.euler_angles[:, 0]), color=color, lw=1.0, label=aero)
        axes[1, 2].plot(r.time, np.degrees(r.omega_body[:, 0]), color=color, lw=1.0, label=aero)
    axes[0, 2].set_title("roll angle (deg)")
    axes[1, 2].set_title("roll rate p (deg/s)")
    for ax in axes.flat:
        ax.grid(alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("t (s)")
    axes[0, 0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "unsteady_turn.png", dpi=110)
    print(f"wrote {out / 'unsteady_turn.png'}")


def peaks(r: mw.SimulationResult) -> dict[str, float]:
    """Peak |Q_j| and |P_j|, energy drawn and returned of the left joints,
    and their moment in the trimmed flight and held flat (at 2.9 s)."""
    out = {}
    flat = int(np.searchsorted(r.time, 2.9))
    for name in JOINTS:
        j = r.joint_names.index(name)
        out[f"{name} Q_trim"] = float(r.joint_moment[0, j])
        out[f"{name} Q_flat"] = float(r.joint_moment[flat, j])
        out[f"{name} |Q|max"] = float(np.abs(r.joint_moment[:, j]).max())
        out[f"{name} |P|max"] = float(np.abs(r.joint_power[:, j]).max())
        out[f"{name} drawn"] = float(r.joint_energy_drawn[-1, j])
        out[f"{name} returned"] = float(r.joint_energy_returned[-1, j])
    return out


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--scales", default="0.5,0.75,1.0", help="actuator bandwidth scales")
    p.add_argument("--out", type=Path, help="write unsteady_flatten.png here")
    p.add_argument("--save", action="store_true", help="also write each run's result.nc to --out")
    p.add_argument("--turn", action="store_true", help="fly the turn instead of the flattening")
    args = p.parse_args()
    ac = mw.gull_wing()
    if args.turn:
        turn_study(ac, args.out)
        return
    runs = {}
    for scale in (float(s) for s in args.scales.split(",")):
        for aero in ("quasi-steady", "unsteady"):
            t0 = time.perf_counter()
            r = mw.simulate(ac, maneuver(scale), aero=aero, progress=False)
            wall = time.perf_counter() - t0
            runs[scale, aero] = r
            print(
                f"omega_scale {scale:g}, {aero}: {wall:.1f} s wall for 5 s of flight (dt {r.attrs['dt']:g} s)"
            )
    print()
    print(f"{'case':34s}" + "".join(f"{k:>22s}" for k in peaks(next(iter(runs.values())))))
    for (scale, aero), r in runs.items():
        print(f"{f'x{scale:g} {aero}':34s}" + "".join(f"{v:22.4f}" for v in peaks(r).values()))
    print()
    for scale in sorted({s for s, _ in runs}):
        qs, un = peaks(runs[scale, "quasi-steady"]), peaks(runs[scale, "unsteady"])
        rel = {k: (un[k] - qs[k]) / abs(qs[k]) for k in qs if abs(qs[k]) > 0}
        print(
            f"x{scale:g} unsteady vs quasi-steady: "
            + ", ".join(f"{k} {100 * v:+.2f} %" for k, v in rel.items())
        )
    if args.save and args.out is not None:
        args.out.mkdir(parents=True, exist_ok=True)
        for (scale, aero), r in runs.items():
            r.save(args.out / f"unsteady_study_x{scale:g}_{aero}.nc")
    if args.out is not None:
        import matplotlib.pyplot as plt

        args.out.mkdir(parents=True, exist_ok=True)
        scales = sorted({s for s, _ in runs})
        fig, axes = plt.subplots(2, 2, figsize=(11.0, 6.5), sharex=True)
        for col, name in enumerate(JOINTS):
            j = ac.joint_names.index(name)
            for scale, style in zip(scales, ("-", "--", ":", "-.")[: len(scales)], strict=True):
                for aero, color in (("quasi-steady", "tab:blue"), ("unsteady", "tab:red")):
                    r = runs[scale, aero]
                    label = f"{aero}, bandwidth x{scale:g}"
                    axes[0, col].plot(r.time, r.joint_moment[:, j], style, color=color, lw=1.0, label=label)
                    axes[1, col].plot(r.time, r.joint_power[:, j], style, color=color, lw=1.0, label=label)
            axes[0, col].set_title(f"{name}: joint moment Q_j (N m)")
            axes[1, col].set_title(f"{name}: joint power P_j (W)")
            axes[1, col].set_xlabel("t (s)")
            for ax in axes[:, col]:
                ax.grid(alpha=0.3)
                ax.set_xlim(0.3, 4.5)
        axes[0, 0].legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(args.out / "unsteady_flatten.png", dpi=110)
        print(f"wrote {args.out / 'unsteady_flatten.png'}")


if __name__ == "__main__":
    main()
