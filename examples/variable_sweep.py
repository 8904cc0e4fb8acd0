"""A variable-sweep wing against a folding one, on an equal task.

One 4.6-kg UAV of 2 m span whose outer panels (the outer half of each
semispan) either sweep back about a vertical pivot at their root's
trailing-edge corner (longitudinal morphing) or fold up about a hinge along
x at their root (the gull-wing's kind of morphing). The task is the same for
both: the same loss of lift at the trim angle of attack, the fold's angle
given and the sweep angle found that matches it on the steady lattice. Both
are flown through it (the outer panels moved over 1 s, held, and moved
back) and the script prints what each costs the actuators: peak moment,
peak power and the energy drawn and returned, per joint and phase, and how
the aircraft answers (pitch, height).

The swept panels' chords turn away from x, so their surfaces carry
``trailing_legs = "chord"`` (the trailing legs follow the strips' side
edges to the trailing edge; docs/physics.md section 5).

    python examples/variable_sweep.py [--quick] [--out DIR]
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np
from scipy.optimize import brentq

import morphwing as mw

ROOT_Y, TIP_Y, LE_X, ROOT_CHORD, TIP_CHORD = 0.5, 1.0, 0.10, 0.30, 0.22
SPEED, ALTITUDE = 18.0, 100.0


def uav(morph: str) -> mw.Aircraft:
    """The UAV with outer panels that ``"sweep"`` or ``"fold"``, in body axes F
    (x forward, y right, z down, m). A positive angle sweeps a panel back or
    folds it up, on both sides."""
    root_te = LE_X - ROOT_CHORD
    root = lambda y: mw.Section((LE_X, y, 0.0), ROOT_CHORD, twist_deg=2.0)  # noqa: E731
    tip = lambda y: mw.Section((LE_X - 0.04, y, 0.0), TIP_CHORD, twist_deg=0.0)  # noqa: E731
    inner = mw.Surface("inner", (root(0.0), root(ROOT_Y)), chordwise=4, spanwise=6, mirror=True)
    outer = dict(chordwise=4, spanwise=6, trailing_legs="chord")
    right = mw.Surface("right_outer", (root(ROOT_Y), tip(TIP_Y)), body="right_outer", **outer)
    left = mw.Surface("left_outer", (tip(-TIP_Y), root(-ROOT_Y)), body="left_outer", **outer)
    tailplane = mw.Surface(
        "tailplane",
        (mw.Section((-0.62, -0.28, -0.08), 0.14), mw.Section((-0.62, 0.28, -0.08), 0.14)),
        chordwise=2,
        spanwise=8,
        body="elevator",
    )
    fin = mw.Surface(
        "fin",
        (mw.Section((-0.60, 0.0, -0.08), 0.14), mw.Section((-0.65, 0.0, -0.26), 0.09)),
        chordwise=2,
        spanwise=3,
    )
    # Sweep: about z (down), +z on the right moves its tip aft for q > 0, -z on the left.
    # Fold: about x, -x on the right raises its tip for q > 0, +x on the left.
    axis = {"sweep": (0.0, 0.0, 1.0), "fold": (-1.0, 0.0, 0.0)}[morph]
    panel = ((0.004, 0.0, 0.0), (0.0, 0.002, 0.0), (0.0, 0.0, 0.006))
    bodies = (
        mw.Body(
            "fuselage", mass=3.9, cm=(0.02, 0.0, 0.02), inertia=((0.04, 0, 0), (0, 0.25, 0), (0, 0, 0.27))
        ),
        *(
            mw.Body(
                f"{side}_outer",
                "fuselage",
                mw.Joint("revolute", (axis[0] * s, axis[1], axis[2] * s), (root_te, s * ROOT_Y, 0.0)),
                0.3,
                (LE_X - 0.12, s * 0.75, 0.0),
                panel,
            )
            for side, s in (("left", -1.0), ("right", 1.0))
        ),
        mw.Body(
            "elevator",
            "fuselage",
            mw.Joint("revolute", (0.0, 1.0, 0.0), (-0.62, 0.0, -0.08)),
            0.1,
            (-0.66, 0.0, -0.08),
            ((0.003, 0, 0), (0, 0.0005, 0), (0, 0, 0.003)),
        ),
    )
    servo = {"omega": 10.0, "zeta": 0.8, "limits_deg": (-5.0, 60.0), "rate_limit_deg": 180.0}
    actuators = (
        mw.Actuator("left_outer", **servo),
        mw.Actuator("right_outer", **servo),
        mw.Actuator("elevator", omega=25.0, zeta=0.7, limits_deg=(-25.0, 25.0), rate_limit_deg=300.0),
    )
    return mw.Aircraft(
        f"{morph}-wing UAV",
        mw.Reference(
            area=2 * ROOT_Y * ROOT_CHORD + (TIP_Y - ROOT_Y) * (ROOT_CHORD + TIP_CHORD), span=2.0, chord=0.27
        ),
        (inner, left, right, tailplane, fin),
        bodies,
        actuators,
        drag=mw.Drag(cd0=0.03),
        thrust=mw.Thrust(point=(-0.3, 0.0, 0.0), max=40.0),
        trim_joints=(("elevator", 1.0),),
    )


def steady_at(ac: mw.Aircraft, angle: float, trim: mw.TrimResult) -> mw.SteadyResult:
    """The steady lattice with both outer panels at ``angle`` (rad), the rest
    as trimmed, at the trim's flow."""
    q = trim.q.copy()
    for name in ("left_outer", "right_outer"):
        q[ac.joint_names.index(name)] = angle
    op = mw.OperatingPoint(SPEED, alpha_deg=trim.alpha_deg, density=trim.density)
    return mw.AeroModel(ac, q=q).analyze(op)


def lift_at(ac: mw.Aircraft, angle: float, trim: mw.TrimResult) -> float:
    return steady_at(ac, angle, trim).CL


def main(argv: list[str] | None = None) -> dict:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--quick", action="store_true", help="a short flight (for the tests)")
    p.add_argument("--out", type=Path, default=Path("results/examples/variable_sweep"))
    p.add_argument("--fold-deg", type=float, default=45.0, help="the folding wing's angle (the task)")
    args = p.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)

    craft = {m: uav(m) for m in ("fold", "sweep")}
    trims = {m: mw.trim(ac, speed=SPEED, altitude=ALTITUDE) for m, ac in craft.items()}
    tr = trims["fold"]
    print(
        f"{craft['fold'].n_panels} panels, mass {craft['fold'].mass_properties().mass:.2f} kg; trim at "
        f"{SPEED:g} m/s: alpha {tr.alpha_deg:.2f} deg, elevator {tr.delta_deg:.2f} deg, CL "
        f"{lift_at(craft['fold'], 0.0, tr):.4f} (the same aircraft either way)"
    )
    fold = math.radians(args.fold_deg)
    target = lift_at(craft["fold"], fold, tr) - lift_at(craft["fold"], 0.0, tr)
    base = lift_at(craft["sweep"], 0.0, trims["sweep"])
    sweep = brentq(
        lambda a: lift_at(craft["sweep"], a, trims["sweep"]) - base - target, 1e-3, math.radians(60.0)
    )
    angles = {"fold": fold, "sweep": sweep}
    print(
        f"the task: dCL = {target:+.4f} at the trim alpha: fold {args.fold_deg:.1f} deg, "
        f"or sweep {math.degrees(sweep):.1f} deg"
    )
    for m, a in angles.items():
        d_cm = steady_at(craft[m], a, trims[m]).Cm - steady_at(craft[m], 0.0, trims[m]).Cm
        print(f"  {m}: pitching moment about the reference point dCm = {d_cm:+.4f}")

    t_end = 4.0 if args.quick else 8.0
    outer = ("left_outer", "right_outer")
    results = {}
    for m, ac in craft.items():
        # The elevator moves with the panels, to its trim at the new shape
        # (the same speed and height): each wing holds level flight.
        q = trims[m].q.copy()
        for name in outer:
            q[ac.joint_names.index(name)] = angles[m]
        held = mw.trim(ac, speed=SPEED, altitude=ALTITUDE, q=q)
        elevator = held.q[ac.joint_names.index("elevator")]
        print(
            f"  {m}: retrimmed at the new shape: alpha {held.alpha_deg:.2f} deg, elevator "
            f"{held.delta_deg:.2f} deg, thrust {held.thrust:.2f} N (from {trims[m].thrust:.2f})"
        )
        man = mw.Maneuver(
            m,
            t_end,
            commands=(
                mw.Command(outer, "smooth", t=0.5, target=angles[m], t1=1.5, unit="si"),
                mw.Command(("elevator",), "smooth", t=0.5, target=elevator, t1=1.5, unit="si"),
                mw.Command((*outer, "elevator"), "smooth", t=t_end - 2.0, target="start", t1=t_end - 1.0),
            ),
            trim=mw.TrimSpec(speed=SPEED, altitude=ALTITUDE),
            phases=(mw.Phase("out", 0.5, t_end - 2.0), mw.Phase("back", t_end - 2.0, t_end)),
        )
        r = results[m] = mw.simulate(ac, man, progress=False)
        k = ac.joint_names.index("right_outer")
        e = r.energy_by_phase().xs("right_outer", level="joint")
        ke = ac.joint_names.index("elevator")
        pitch = np.degrees(r.euler_angles[:, 1])
        print(
            f"{m:>5s}: right joint peak |Q| {np.abs(r.joint_moment[:, k]).max():.3f} N m, "
            f"peak |P| {np.abs(r.joint_power[:, k]).max():.3f} W, drawn {e['energy_drawn_J'].sum():.3f} J, "
            f"returned {e['energy_returned_J'].sum():.3f} J; pitch {pitch.min():+.2f} to {pitch.max():+.2f} "
            f"deg, height {r.altitude.min() - r.altitude[0]:+.2f} to "
            f"{r.altitude.max() - r.altitude[0]:+.2f} m"
        )
        print(
            f"       elevator peak |Q| {np.abs(r.joint_moment[:, ke]).max():.3f} N m, "
            f"peak |P| {np.abs(r.joint_power[:, ke]).max():.3f} W"
        )
    ratio = {
        key: np.abs(results["sweep"].data[key]).max() / np.abs(results["fold"].data[key]).max()
        for key in ("joint_moment", "joint_power")
    }
    print(f"sweep / fold: peak |Q| x {ratio['joint_moment']:.3f}, peak |P| x {ratio['joint_power']:.3f}")

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 1, figsize=(7, 5.5), sharex=True, layout="constrained")
    for m, style in (("fold", "-"), ("sweep", "--")):
        r = results[m]
        k = craft[m].joint_names.index("right_outer")
        label = f"{m} {math.degrees(angles[m]):.0f} deg"
        axes[0].plot(r.time, r.joint_moment[:, k], style, label=label)
        axes[1].plot(r.time, r.joint_power[:, k], style, label=label)
    axes[0].set_ylabel("right joint moment, N m")
    axes[1].set_ylabel("right joint power, W")
    axes[1].set_xlabel("time, s")
    axes[0].legend()
    axes[0].set_title(f"the same loss of lift, dCL = {target:+.3f}")
    for ax in axes:
        ax.grid(alpha=0.3)
    fig.savefig(args.out / "sweep_vs_fold.png", dpi=110)
    print(f"wrote {args.out}")
    return {"results": results, "angles": angles, "target": target}


if __name__ == "__main__":
    main()
