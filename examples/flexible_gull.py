"""A gull-wing whose wings bend: a virtual deformation on a spring.

The shipped gull-wing with a bending hinge at each wing root, in series with
the flattening actuator (``morphwing.with_bending``): the actuator turns a
massless drive body, and the wing (with its winglet) hangs from that body on
a spring about the same axis, a load-driven joint (``[[actuator]] kind =
"spring"``, docs/physics.md section 8). The spring's stiffness comes from a
stated first bending frequency, k = (2 pi f)^2 I, with I the wing's own
inertia about the hinge, and its damping from a structural damping ratio. Trimmed (the lift bends the wings
up until the springs hold them) and flown through the flattening, the script
prints and draws the wing-root structural moment (the spring's) over time,
beside the actuator moment of the rigid aircraft in the same maneuver.

    python examples/flexible_gull.py [--quick] [--out DIR] [--frequency-hz 4] [--damping-ratio 0.02]
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np

import morphwing as mw


def flexible_gull(frequency_hz: float, damping_ratio: float) -> mw.Aircraft:
    """The gull-wing with a spring of first bending frequency ``frequency_hz``
    between each wing and its flattening actuator (``morphwing.with_bending``
    on the wing-root joints)."""
    return mw.with_bending(mw.gull_wing(), frequency_hz, ["left_wing", "right_wing"], damping_ratio)


def main(argv: list[str] | None = None) -> dict:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--quick", action="store_true", help="a short flight (for the tests)")
    p.add_argument("--out", type=Path, default=Path("results/examples/flexible_gull"))
    p.add_argument("--frequency-hz", type=float, default=4.0, help="the wings' first bending frequency")
    p.add_argument("--damping-ratio", type=float, default=0.02, help="their structural damping ratio")
    args = p.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)

    ac = flexible_gull(args.frequency_hz, args.damping_ratio)
    rigid = mw.gull_wing()
    k = ac.joint_names.index("right_wing_bending")
    spring = {a.joint: a for a in ac.actuators}["right_wing_bending"]
    print(
        f"{ac.name} with bending wings: {args.frequency_hz:g} Hz, stiffness {spring.stiffness:.0f} N m/rad, "
        f"damping {spring.damping:.2f} N m s/rad (ratio {args.damping_ratio:g})"
    )
    trimmed = mw.trim(ac, 70.0, 1000.0)
    rigid_alpha = mw.trim(rigid, 70.0, 1000.0).alpha_deg
    print(
        f"trim at 70 m/s: alpha {trimmed.alpha_deg:.3f} deg (rigid {rigid_alpha:.3f}); "
        f"the lift bends each wing up {math.degrees(trimmed.q[k]):.2f} deg"
    )
    linear = mw.linearize(ac, trimmed)
    for m in linear.modes():
        if m.name.startswith("spring"):
            print(f"  {m.name}: {m.frequency_hz:.2f} Hz, damping ratio {m.damping_ratio:.3f}")

    t_end = 16.0 if args.quick else 25.0
    flex = mw.simulate(ac, "flatten", t_end=t_end, progress=False)
    stiff = mw.simulate(rigid, "flatten", t_end=t_end, progress=False)
    structural = flex.joint_drive_torque[:, k]  # the spring's moment: the structure's load
    actuator = stiff.joint_moment[:, rigid.joint_names.index("right_wing")]
    drive = flex.joint_moment[:, ac.joint_names.index("right_wing")]
    print(
        f"right wing root, {t_end:g} s of flatten: structural moment {structural[0]:+.1f} N m in trim, "
        f"{structural.min():+.1f} to {structural.max():+.1f} N m; the rigid aircraft's actuator "
        f"{actuator.min():+.1f} to {actuator.max():+.1f} N m; the flexible one's actuator "
        f"{drive.min():+.1f} to {drive.max():+.1f} N m; bending {np.degrees(flex.q[:, k]).min():+.2f} to "
        f"{np.degrees(flex.q[:, k]).max():+.2f} deg"
    )

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    window = (flex.time >= 14.5) & (flex.time <= min(t_end, 22.0))
    fig, axes = plt.subplots(2, 1, figsize=(7, 5.5), sharex=True, layout="constrained")
    axes[0].plot(flex.time[window], structural[window], label="flexible: wing-root structural moment")
    axes[0].plot(flex.time[window], drive[window], "--", label="flexible: actuator moment")
    axes[0].plot(stiff.time[window], actuator[window], ":", label="rigid: actuator moment")
    axes[0].set_ylabel("right wing root, N m")
    axes[0].legend(fontsize=8)
    axes[1].plot(flex.time[window], np.degrees(flex.q[window, k]))
    axes[1].set_ylabel("wing bending, deg")
    axes[1].set_xlabel("time, s")
    axes[0].set_title(f"flatten with {args.frequency_hz:g}-Hz bending wings")
    for ax in axes:
        ax.grid(alpha=0.3)
    fig.savefig(args.out / "flexible_wing_root.png", dpi=110)
    print(f"wrote {args.out}")
    return {"flexible": flex, "rigid": stiff, "aircraft": ac}


if __name__ == "__main__":
    main()
