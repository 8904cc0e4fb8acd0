"""Design the gull-wing aircraft of the paper (Sec. IV) and write its file.

    python scripts/design_gull_wing.py            # fit, print Tables 2 and 3, trim, modes; write the file
    python scripts/design_gull_wing.py --search   # candidate aerodynamic layouts, with their trade-offs

The paper gives the gull-wing's Table 2 (mass, inertia about the CM, length,
span, wing area) and Table 3 (the CM Jacobian, m/rad, at the reference gull
configuration) but no geometry. This script builds a parametrized seven-body
aircraft (fuselage; left and right wing on wing-fuselage hinges near the
centreline; left and right winglet on wing-winglet hinges; left and right
all-moving V-tail "ruddervons"), fits its mass parameters to Table 2 (Iyy
and Izz read transposed, docs/gull-wing.md says why) and every entry of
Table 3 with scipy.optimize.least_squares, and writes
python/morphwing/data/gull_wing.toml. The aerodynamic layout (``LAYOUT``:
the wing-winglet hinge, the winglets' droop, the V-tail) is chosen for
lateral-directional stability; ``--search`` prints how each candidate meets
the tables, loads its winglet joints and flies (its modes at the trim point).
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
from scipy.optimize import least_squares

import morphwing as mw
from morphwing.io.aircraft_file import parse_aircraft

OUT = Path(__file__).resolve().parents[1] / "python" / "morphwing" / "data" / "gull_wing.toml"

#: Table 2 as the design reads it: Iyy and Izz transposed from the print
#: (Iyy 17, Izz 11), docs/gull-wing.md says why.
TABLE2 = {"mass": 50.0, "Ixx": 10.0, "Iyy": 11.0, "Izz": 17.0, "Ixz": -1.8}
TABLE2_PRINTED = {"mass": 50.0, "Ixx": 10.0, "Iyy": 17.0, "Izz": 11.0, "Ixz": -1.8}
# Table 3, columns L wing, L winglet, R wing, R winglet, L ruddervon, R ruddervon.
TABLE3 = np.array(
    [
        [-0.0056, -0.0014, -0.0056, -0.0014, 0.0034, -0.0034],
        [0.0202, -0.0101, -0.0202, 0.0101, -0.0011, -0.0011],
        [-0.0709, -0.0177, -0.0709, -0.0177, 0.0011, -0.0011],
    ]
)
JOINTS = ("left_wing", "left_winglet", "right_wing", "right_winglet", "left_ruddervon", "right_ruddervon")

#: The aerodynamic layout (m, deg), chosen for lateral-directional stability
#: (``--search`` prints the candidates): the wing-winglet hinge station, the
#: winglet surface's angle below the horizontal in the gull configuration,
#: and the V-tail (x of its hinges, dihedral, span, root and tip chords).
LAYOUT = {
    "y_winglet_hinge": 0.69,
    "winglet_droop_deg": 34.0,
    "tail_x": -0.85,
    "tail_dihedral_deg": 45.0,
    "tail_span": 0.5,
    "tail_root_chord": 0.32,
    "tail_tip_chord": 0.22,
}
Y_HINGE = 0.08  # wing-fuselage hinges, close to the centreline (Table 3 needs it)
TAIL_Y = 0.06
NAMES = (
    "theta_wing_deg",
    "m_wing",
    "eta_wing",
    "spread_wing",
    "m_winglet",
    "eta_winglet",
    "spread_winglet",
    "drop_winglet",
    "tilt_wing_deg",
    "tilt_winglet_deg",
    "fus_Sx",
    "fus_Sy",
    "fus_Sz",
    "fus_rho_xz",
    "fus_z",
    "m_ruddervon",
    "aft_ruddervon",
    "drop_ruddervon",
)
# Fuselage mass distribution by its principal second moments S = sum m x^2 etc.
# about its CM and the correlation of x and z: always a realizable tensor. The
# wing's spanwise spread scales its plate inertia about x (1: a uniform plate);
# the winglet's and ruddervon's CMs may sit off their surfaces (a tip pod, a
# mass balance): ``drop_*`` below the surface, ``aft_ruddervon`` behind the hinge.
# A wing's or winglet's spanwise spread is the fraction of the largest one that
# keeps its point masses within its own span (docs/physics.md section 2: six masses at
# +-a_k on the principal axes; along the span a = L sqrt(spread) / 2).
X0 = np.array(
    [26.0, 7.0, 0.45, 0.8, 3.0, 0.5, 0.8, 0.05, -4.0, -4.0, 6.0, 0.05, 0.6, -0.5, 0.05, 1.0, 0.05, 0.1]
)
# Bounds keep the layout plausible: a 2 m fuselage (rms mass offset up to
# 0.8 m along x, 0.22 m vertically, 0.09 m sideways; its CM up to 0.15 m
# below the wing's plane), wings of 2-12 kg and winglets of 0.5-8 kg a side,
# the winglets' and ruddervons' CMs within 0.15 m and 0.2 m of their surfaces.
LO = np.array(
    [
        5.0,
        2.0,
        0.1,
        0.05,
        0.5,
        0.1,
        0.05,
        -0.15,
        -15.0,
        -15.0,
        0.5,
        0.005,
        0.05,
        -0.95,
        -0.1,
        0.3,
        -0.15,
        -0.2,
    ]
)
HI = np.array(
    [40.0, 12.0, 0.9, 1.0, 8.0, 0.9, 1.0, 0.15, 15.0, 15.0, 16.0, 0.25, 1.5, 0.95, 0.15, 1.5, 0.25, 0.2]
)


def _r(v):
    return [float(x) for x in v]


def plate(m, span, chord, spread=1.0):
    """Inertia of a thin rectangular plate about its CM, span along y (its
    spanwise second moment scaled by ``spread``)."""
    return [
        [spread * m * span**2 / 12, 0.0, 0.0],
        [0.0, m * chord**2 / 12, 0.0],
        [0.0, 0.0, spread * m * span**2 / 12 + m * chord**2 / 12],
    ]


def build(p, layout=None) -> dict:
    """The aircraft table (as tomllib would read it) for parameters p."""
    lay = LAYOUT if layout is None else layout
    (tw, mw_, ew, uw, ml, el, ul, dl, bw, bl, sx, sy, sz, rho, zf, mr, ar, dr) = p
    kw = uw * (2.0 * min(ew, 1.0 - ew)) ** 2
    kl = ul * (2.0 * min(el, 1.0 - el)) ** 2
    yk = lay["y_winglet_hinge"]
    tl = -lay["winglet_droop_deg"] - tw  # the winglet's joint angle: its surface droop_deg below horizontal
    tail_x, g = lay["tail_x"], math.radians(lay["tail_dihedral_deg"])
    tail_span, c_root, c_tip = lay["tail_span"], lay["tail_root_chord"], lay["tail_tip_chord"]
    pxz = rho * math.sqrt(sx * sz)  # sum m x z of the fuselage
    fxx, fyy, fzz, fxz = sy + sz, sx + sz, sx + sy, -pxz
    m_fus = TABLE2["mass"] - 2 * (mw_ + ml + mr)
    sb, cb = math.sin(math.radians(bw)), math.cos(math.radians(bw))
    sl, cl = math.sin(math.radians(bl)), math.cos(math.radians(bl))
    yw = Y_HINGE + ew * (yk - Y_HINGE)
    yl = yk + el * (1.0 - yk)
    bodies = [
        {
            "name": "fuselage",
            "mass": m_fus,
            "cm": [0.0, 0.0, zf],
            "inertia": [[fxx, 0.0, fxz], [0.0, fyy, 0.0], [fxz, 0.0, fzz]],
        },
    ]
    surfaces = []
    for side, s in (("left", -1.0), ("right", 1.0)):

        def le(y, s=s):
            return [0.04 - 0.08 * abs(y), s * abs(y), 0.0]

        def chord(y):
            """Chord at |y|: 0.56 m at the wing hinge, tapering linearly to 0.30 m at the tip."""
            return 0.56 + (0.30 - 0.56) * (abs(y) - Y_HINGE) / (1.0 - Y_HINGE)

        # Positive angles raise the outboard tip: the left hinge axes point
        # forward (+x), the right ones aft, each tilted in the x-z plane; the
        # right axis is the mirror image of the left one (a pseudo-vector).
        # Each hinge runs along the chord line of the junction section (its
        # leading edge is the origin, its incidence the tilt), so that the
        # panels on both sides of a hinge keep a common edge at any angle.
        ax_w = [cb, 0.0, sb] if s < 0 else [-cb, 0.0, -sb]
        ax_l = [cl, 0.0, sl] if s < 0 else [-cl, 0.0, -sl]
        bodies.append(
            {
                "name": f"{side}_wing",
                "parent": "fuselage",
                "joint": {
                    "type": "revolute",
                    "axis": _r(ax_w),
                    "origin": le(Y_HINGE),
                    "q0_deg": float(tw),
                },
                "mass": mw_,
                "cm": [-0.18, s * yw, 0.0],
                "inertia": plate(mw_, yk - Y_HINGE, 0.5, kw),
            }
        )
        bodies.append(
            {
                "name": f"{side}_winglet",
                "parent": f"{side}_wing",
                "joint": {
                    "type": "revolute",
                    "axis": _r(ax_l),
                    "origin": le(yk),
                    "q0_deg": float(tl),
                },
                "mass": ml,
                "cm": [-0.2, s * yl, dl],
                "inertia": plate(ml, 1.0 - yk, 0.38, kl),
            }
        )
        # Ruddervon: an all-moving V-tail half hinged along its quarter chord.
        span_dir = np.array([0.0, s * math.cos(g), -math.sin(g)])
        hinge = np.array([tail_x, s * TAIL_Y, 0.0])
        normal = np.cross([1.0, 0.0, 0.0], span_dir) * (-s)  # the panel's upper side
        # Both ruddervon axes run inboard-down along the span; with the CM aft
        # of and below the hinge line this gives Table 3's signs.
        ax_r = -span_dir
        cm_r = hinge + 0.5 * tail_span * span_dir + np.array([-ar, 0.0, 0.0]) - dr * normal
        bodies.append(
            {
                "name": f"{side}_ruddervon",
                "parent": "fuselage",
                "joint": {"type": "revolute", "axis": _r(ax_r), "origin": _r(hinge), "q0_deg": 0.0},
                "mass": mr,
                "cm": _r(cm_r),
                "inertia": plate(mr, tail_span, 0.5 * (c_root + c_tip)),
            }
        )
        surfaces.append(
            {
                "name": f"{side}_wing",
                "body": f"{side}_wing",
                "sections": [
                    {"le": _r(le(Y_HINGE)), "chord": chord(Y_HINGE), "twist_deg": -bw},
                    {"le": _r(le(yk)), "chord": chord(yk), "twist_deg": -bl},
                ],
                "chordwise": 8,
                "spanwise": 18,
                "spacing": "cosine",
            }
        )
        surfaces.append(
            {
                "name": f"{side}_winglet",
                "body": f"{side}_winglet",
                "sections": [
                    {"le": _r(le(yk)), "chord": chord(yk), "twist_deg": -bl},
                    {"le": _r(le(1.0)), "chord": chord(1.0), "twist_deg": -bl},
                ],
                "chordwise": 8,
                "spanwise": 8,
                "spacing": "cosine",
            }
        )
        root_le = hinge + np.array([0.25 * c_root, 0.0, 0.0])
        tip_le = hinge + tail_span * span_dir + np.array([0.25 * c_tip - 0.06, 0.0, 0.0])
        surfaces.append(
            {
                "name": f"{side}_ruddervon",
                "body": f"{side}_ruddervon",
                "sections": [
                    {"le": _r(root_le), "chord": c_root},
                    {"le": _r(tip_le), "chord": c_tip},
                ],
                "chordwise": 5,
                "spanwise": 6,
                "spacing": "uniform",
            }
        )
    # The centre section between the wing hinges, on the fuselage: it carries
    # the lift across the centreline, so no free vortex is shed at the roots.
    surfaces.insert(
        0,
        {
            "name": "centre_section",
            "body": "fuselage",
            "sections": [
                {"le": [0.04 - 0.08 * Y_HINGE, -Y_HINGE, 0.0], "chord": 0.56, "twist_deg": -bw},
                {"le": [0.04 - 0.08 * Y_HINGE, Y_HINGE, 0.0], "chord": 0.56, "twist_deg": -bw},
            ],
            "chordwise": 8,
            "spanwise": 4,
            "spacing": "uniform",
        },
    )
    # Left-right order of every surface's sections: the left halves run outboard
    # towards -y, so they are listed tip first to keep the spanwise axis along +y.
    for srf in surfaces:
        if srf["name"].startswith("left"):
            srf["sections"] = srf["sections"][::-1]
    return {
        "name": "gull-wing",
        "reference": {"area": 0.87, "span": 2.0, "chord": 0.45, "point": [0.0, 0.0, 0.0]},
        "body": bodies,
        "surface": surfaces,
        "actuator": [
            {"joint": j, "omega": 10.0, "zeta": 0.8, "limits_deg": [-80.0, 80.0], "rate_limit_deg": 300.0}
            for j in JOINTS
        ],
    }


#: Drag, thrust and trim declarations (not fitted): a pusher propeller at the
#: tail with its line through O, CD0 of a clean UAV, the ruddervons deflected
#: symmetrically (equal and opposite joint angles, as their axes are mirrored)
#: for pitch trim.
PERFORMANCE = {
    "drag": {"cd0": 0.02, "fuselage_area": 0.01},
    "thrust": {"point": [-1.0, 0.0, 0.0], "direction": [1.0, 0.0, 0.0], "max": 400.0},
    "trim": {"joints": {"left_ruddervon": 1.0, "right_ruddervon": -1.0}},
}


def shift_to_cm(data: dict) -> dict:
    """Translate every coordinate so that O is the CM of the reference configuration."""
    ac = parse_aircraft(data)
    c = ac.mass_properties().cm_body

    def sh(v):
        return _r(np.asarray(v) - c)

    for b in data["body"]:
        b["cm"] = sh(b["cm"])
        if "joint" in b:
            b["joint"]["origin"] = sh(b["joint"]["origin"])
    for s in data["surface"]:
        for sec in s["sections"]:
            sec["le"] = sh(sec["le"])
    return data


def tables(ac: mw.Aircraft):
    mp = ac.mass_properties()
    i = mp.inertia_cm
    t2 = {"mass": mp.mass, "Ixx": i[0, 0], "Iyy": i[1, 1], "Izz": i[2, 2], "Ixz": -i[0, 2]}
    order = [ac.joint_names.index(j) for j in JOINTS]
    return t2, mp.cm_jacobian[:, order]


def residuals(p, layout=None):
    ac = parse_aircraft(build(p, layout))
    t2, t3 = tables(ac)
    # Table 3, every entry, 1 per 2 % of its own magnitude; Table 2, 1 per 1 %.
    r3 = ((t3 - TABLE3) / np.abs(TABLE3)).ravel() / 0.02
    r2 = [(t2[k] - TABLE2[k]) / (0.01 * abs(TABLE2[k])) for k in ("Ixx", "Iyy", "Izz", "Ixz")]
    return np.concatenate([r3, r2])


def fit(layout=None):
    """The mass layout that meets Tables 2 and 3 best for an aerodynamic layout."""
    return least_squares(residuals, X0, bounds=(LO, HI), x_scale="jac", args=(layout,))


def aircraft_of(x, layout=None) -> mw.Aircraft:
    data = shift_to_cm(build(x, layout))
    data.update(PERFORMANCE)
    return parse_aircraft(data)


def stability(ac: mw.Aircraft, speed: float = 70.0, altitude: float = 1000.0):
    """(trim, derivatives without controls, linear model) at the trim point."""
    tr = mw.trim(ac, speed, altitude)
    op = mw.OperatingPoint(speed, tr.alpha_deg, density=tr.density)
    sd = mw.stability_derivatives(ac, op, q=tr.q, controls=False)
    lm = mw.linearize(ac, tr, commands="frozen")
    return tr, sd, lm


def lateral_summary(sd, lm) -> dict:
    out = {"Cl_beta": sd["Cl_beta"], "Cn_beta": sd["Cn_beta"], "static_margin": sd.static_margin}
    for m in lm.modes():
        if m.name in ("short period", "phugoid", "roll subsidence", "Dutch roll", "spiral"):
            out[m.name] = m.eigenvalue
    dr = lm.mode("Dutch roll")
    out["DR zeta"] = dr.damping_ratio
    sp = lm.mode("spiral").eigenvalue.real
    out["spiral doubling s"] = math.log(2) / sp if sp > 0 else math.inf
    return out


def search() -> int:
    """Print, for candidate aerodynamic layouts, how well the mass fit meets
    Tables 2 and 3, the winglet's trim moments and the lateral stability."""
    import itertools

    grid = itertools.product((0.55, 0.6, 0.63, 0.66, 0.69, 0.72), (28.0, 34.0, 40.0), (0.42, 0.5))
    for yk, droop, span in grid:
        layout = {**LAYOUT, "y_winglet_hinge": yk, "winglet_droop_deg": droop, "tail_span": span}
        f = fit(layout)
        ac = aircraft_of(f.x, layout)
        t2, t3 = tables(ac)
        worst3 = float(np.max(np.abs(t3 - TABLE3) / np.abs(TABLE3)))
        worst2 = max(abs(t2[k] - TABLE2[k]) / abs(TABLE2[k]) for k in ("Ixx", "Iyy", "Izz", "Ixz"))
        try:
            tr, sd, lm = stability(ac)
            s = lateral_summary(sd, lm)
        except (mw.MorphwingError, KeyError) as e:  # no trim, or coupled roll and spiral roots
            print(f"{layout}: {e}")
            continue
        nj = len(ac.joint_names)
        zero = np.zeros(nj)
        jl = mw.joint_loads(
            ac, q=tr.q, qdot=zero, qddot=zero, velocity_body=tr.velocity_body, omega_body=[0, 0, 0],
            acceleration_body=[0, 0, 0], angular_acceleration_body=[0, 0, 0], attitude=tr.attitude,
            density=tr.density,
        )  # fmt: skip
        k = ac.joint_names.index("left_winglet")
        m_l = dict(zip(NAMES, f.x, strict=True))["m_winglet"]
        print(
            f"hinge {yk:.2f} droop {droop:4.1f} tail {span:.2f} m | T3 {worst3:6.1%} T2 {worst2:6.1%} | "
            f"winglet {m_l:.2f} kg, trim aero {jl.aero[k]:+.2f} gravity {jl.gravity[k]:+.2f} N m | "
            f"Clb {s['Cl_beta']:+.4f} Cnb {s['Cn_beta']:+.4f} DR zeta {s['DR zeta']:+.3f} "
            f"spiral {s['spiral'].real:+.4f} roll {s['roll subsidence'].real:+.3f} "
            f"SM {s['static_margin']:.3f}",
            flush=True,
        )
    return 0


def main() -> int:
    if "--search" in sys.argv[1:]:
        return search()
    f = fit()
    ac = aircraft_of(f.x)
    data = shift_to_cm(build(f.x))
    data.update(PERFORMANCE)
    t2, t3 = tables(ac)
    print("parameters:", {k: round(float(v), 4) for k, v in zip(NAMES, f.x, strict=True)})
    print("layout:", LAYOUT)
    print("\nTable 2 (about the CM, reference configuration)   paper (Iyy, Izz read transposed)   morphwing")
    for k, v in TABLE2.items():
        print(f"  {k:<5s} {v:>10.3f} {t2[k]:>10.3f}   {(t2[k] - v) / abs(v):+.1%}")
    area = sum(
        0.5 * (s.sections[0].chord + s.sections[1].chord) * abs(s.sections[1].le[1] - s.sections[0].le[1])
        for s in ac.surfaces
        if "ruddervon" not in s.name
    )
    print(f"  wing area (flat: centre section, wings, winglets) {area:.3f} m^2; panels {ac.n_panels}")
    print("\nTable 3 (dr_cm/dq, m/rad)   paper / morphwing")
    for r, axis in enumerate("xyz"):
        print(f"  {axis}: " + "  ".join(f"{TABLE3[r, c]:+.4f}/{t3[r, c]:+.4f}" for c in range(6)))
    worst = np.max(np.abs(t3 - TABLE3) / np.abs(TABLE3))
    signs = bool(np.all(np.sign(t3) == np.sign(TABLE3)))
    print(f"\nevery entry: worst relative error {worst:.2%}; all signs match: {signs}")
    tr, sd, lm = stability(ac)
    print(
        f"\ntrim at 70 m/s, 1000 m: alpha {tr.alpha_deg:.3f} deg, ruddervons {tr.delta_deg:.3f} deg, "
        f"thrust {tr.thrust:.1f} N"
    )
    print(
        f"Cl_beta {sd['Cl_beta']:+.4f}, Cn_beta {sd['Cn_beta']:+.4f} per rad; static margin "
        f"{sd.static_margin:.3f} c"
    )
    print(mw.flight.stability.modes_table([m for m in lm.modes()]), end="")
    from morphwing.io.aircraft_file import dump_aircraft_toml

    OUT.write_text(
        "# The gull-wing aircraft of the paper, designed by scripts/design_gull_wing.py\n"
        "# (docs/gull-wing.md explains the design and how close it comes to Tables 2 and 3).\n"
        "# Coordinates: body frame F at q = 0 (wings flat), x forward, y right, z down, m;\n"
        "# q0_deg is the reference gull configuration. O is the CM of that configuration.\n"
        + dump_aircraft_toml(data)
    )
    print(f"wrote {OUT}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
