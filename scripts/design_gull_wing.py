"""Design the gull-wing aircraft of the paper (Sec. IV) and write its file.

    python scripts/design_gull_wing.py            # fit, print Tables 2 and 3, write the file

The paper gives the gull-wing's Table 2 (mass, inertia about the CM, length,
span, wing area) and Table 3 (the CM Jacobian, m/rad, at the reference gull
configuration) but no geometry. This script builds a parametrized seven-body
aircraft (fuselage; left and right wing on wing-fuselage hinges near the
centreline; left and right winglet on wing-winglet hinges; left and right
all-moving V-tail "ruddervons"), fits the free parameters with
scipy.optimize.least_squares, and writes python/morphwing/data/gull_wing.toml.

Why the fit cannot meet both tables (docs/gull-wing.md has the numbers):
about the CM, Ixx + Izz - Iyy = 2 sum m y^2, which Table 2 fixes at 4 kg m^2,
while Table 3's wing column needs sum m |y - y_hinge| of about 3.7 kg m per side
and its winglet column about 1.0 kg m per side, measured from a hinge half a
semispan out. By Cauchy-Schwarz a wing subtree meeting both would hold more
than 20 kg within 0.2 m of the centreline. The fit therefore meets Table 3's
wing and winglet columns (weighted strongly, to within a few percent) and the
mass exactly, and takes the rest of Table 2 as closely as a plausible mass
layout allows; the residuals are printed and documented.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
from scipy.optimize import least_squares

import morphwing as mw
from morphwing.config import parse_aircraft

OUT = Path(__file__).resolve().parents[1] / "python" / "morphwing" / "data" / "gull_wing.toml"

TABLE2 = {"mass": 50.0, "Ixx": 10.0, "Iyy": 17.0, "Izz": 11.0, "Ixz": -1.8}
# Table 3, columns L wing, L winglet, R wing, R winglet, L ruddervon, R ruddervon.
TABLE3 = np.array(
    [
        [-0.0056, -0.0014, -0.0056, -0.0014, 0.0034, -0.0034],
        [0.0202, -0.0101, -0.0202, 0.0101, -0.0011, -0.0011],
        [-0.0709, -0.0177, -0.0709, -0.0177, 0.0011, -0.0011],
    ]
)
JOINTS = ("left_wing", "left_winglet", "right_wing", "right_winglet", "left_ruddervon", "right_ruddervon")

# Fixed layout (m): hinge lines, chords, tail. Free parameters are fitted.
Y_HINGE = 0.08  # wing-fuselage hinges, close to the centreline (Table 3 needs it)
TAIL_X, TAIL_Y, TAIL_DIHEDRAL_DEG, TAIL_SPAN = -0.85, 0.06, 40.0, 0.36
NAMES = (
    "theta_wing_deg",
    "theta_winglet_deg",
    "y_winglet_hinge",
    "m_wing",
    "eta_wing",
    "m_winglet",
    "eta_winglet",
    "tilt_wing_deg",
    "tilt_winglet_deg",
    "fus_Sx",
    "fus_Sy",
    "fus_Sz",
    "fus_rho_xz",
)
# Fuselage mass distribution by its principal second moments S = sum m x^2 etc.
# about its CM and the correlation of x and z: always a realizable tensor.
X0 = np.array([16.0, -46.0, 0.55, 9.0, 0.45, 2.0, 0.4, -4.0, -4.0, 6.0, 0.05, 0.6, -0.5])
# Bounds keep the layout plausible: a 2 m fuselage (rms mass offset up to
# 0.8 m along x, 0.2 m vertically, 0.1 m sideways), wing subtrees of at most
# 16 kg a side, the wing-winglet hinge between 40% and 75% of the semispan.
LO = np.array([5.0, -80.0, 0.40, 3.0, 0.15, 0.5, 0.15, -15.0, -15.0, 0.5, 0.005, 0.05, -0.95])
HI = np.array([35.0, -10.0, 0.75, 12.0, 0.85, 4.0, 0.85, 15.0, 15.0, 16.0, 0.25, 1.0, 0.95])
M_RUDDERVON = 0.6


def _r(v):
    return [float(x) for x in v]


def plate(m, span, chord):
    """Inertia of a thin rectangular plate about its CM, span along y."""
    return [
        [m * span**2 / 12, 0.0, 0.0],
        [0.0, m * chord**2 / 12, 0.0],
        [0.0, 0.0, m * (span**2 + chord**2) / 12],
    ]


def build(p) -> dict:
    """The aircraft table (as tomllib would read it) for parameters p."""
    (tw, tl, yk, mw_, ew, ml, el, bw, bl, sx, sy, sz, rho) = p
    pxz = rho * math.sqrt(sx * sz)  # sum m x z of the fuselage
    fxx, fyy, fzz, fxz = sy + sz, sx + sz, sx + sy, -pxz
    m_fus = TABLE2["mass"] - 2 * (mw_ + ml + M_RUDDERVON)
    sb, cb = math.sin(math.radians(bw)), math.cos(math.radians(bw))
    sl, cl = math.sin(math.radians(bl)), math.cos(math.radians(bl))
    yw = Y_HINGE + ew * (yk - Y_HINGE)
    yl = yk + el * (1.0 - yk)
    g = math.radians(TAIL_DIHEDRAL_DEG)
    bodies = [
        {
            "name": "fuselage",
            "mass": m_fus,
            "cm": [0.0, 0.0, 0.0],
            "inertia": [[fxx, 0.0, fxz], [0.0, fyy, 0.0], [fxz, 0.0, fzz]],
        },
    ]
    surfaces = []
    for side, s in (("left", -1.0), ("right", 1.0)):

        def le(y, s=s):
            return [0.04 - 0.08 * abs(y), s * abs(y), 0.0]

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
                "inertia": plate(mw_, yk - Y_HINGE, 0.5),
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
                "cm": [-0.2, s * yl, 0.0],
                "inertia": plate(ml, 1.0 - yk, 0.38),
            }
        )
        # Ruddervon: an all-moving V-tail half hinged along its quarter chord.
        span_dir = np.array([0.0, s * math.cos(g), -math.sin(g)])
        hinge = np.array([TAIL_X, s * TAIL_Y, 0.0])
        normal = np.cross([1.0, 0.0, 0.0], span_dir) * (-s)  # the panel's upper side
        # Both ruddervon axes run inboard-down along the span; with the CM aft
        # of and below the hinge line this gives Table 3's signs.
        ax_r = -span_dir
        cm_r = hinge + 0.5 * TAIL_SPAN * span_dir + np.array([-0.08, 0.0, 0.0]) - 0.03 * normal
        bodies.append(
            {
                "name": f"{side}_ruddervon",
                "parent": "fuselage",
                "joint": {"type": "revolute", "axis": _r(ax_r), "origin": _r(hinge), "q0_deg": 0.0},
                "mass": M_RUDDERVON,
                "cm": _r(cm_r),
                "inertia": plate(M_RUDDERVON, TAIL_SPAN, 0.25),
            }
        )
        surfaces.append(
            {
                "name": f"{side}_wing",
                "body": f"{side}_wing",
                "sections": [
                    {"le": _r(le(Y_HINGE)), "chord": 0.56, "twist_deg": -bw},
                    {"le": _r(le(yk)), "chord": 0.47, "twist_deg": -bl},
                ],
                "chordwise": 8,
                "spanwise": 14,
                "spacing": "cosine",
            }
        )
        surfaces.append(
            {
                "name": f"{side}_winglet",
                "body": f"{side}_winglet",
                "sections": [
                    {"le": _r(le(yk)), "chord": 0.47, "twist_deg": -bl},
                    {"le": _r(le(1.0)), "chord": 0.30, "twist_deg": -bl},
                ],
                "chordwise": 8,
                "spanwise": 12,
                "spacing": "cosine",
            }
        )
        root_le = hinge + np.array([0.07, 0.0, 0.0])
        surfaces.append(
            {
                "name": f"{side}_ruddervon",
                "body": f"{side}_ruddervon",
                "sections": [
                    {"le": _r(root_le), "chord": 0.28},
                    {"le": _r(root_le + TAIL_SPAN * span_dir + [-0.06, 0, 0]), "chord": 0.2},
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


def residuals(p):
    ac = parse_aircraft(build(p))
    t2, t3 = tables(ac)
    r3 = ((t3[:, :4] - TABLE3[:, :4]) / np.abs(TABLE3[:, :4]).max(axis=0)).ravel() / 0.01
    r2 = [(t2[k] - TABLE2[k]) / 3.0 for k in ("Ixx", "Iyy", "Izz", "Ixz")]
    return np.concatenate([r3, r2])


def main() -> int:
    fit = least_squares(residuals, X0, bounds=(LO, HI), x_scale="jac")
    data = shift_to_cm(build(fit.x))
    data.update(PERFORMANCE)
    ac = parse_aircraft(data)
    t2, t3 = tables(ac)
    print("parameters:", {k: round(float(v), 4) for k, v in zip(NAMES, fit.x, strict=True)})
    print("\nTable 2 (about the CM, reference configuration)   paper    morphwing")
    for k, v in TABLE2.items():
        print(f"  {k:<5s} {v:>10.3f} {t2[k]:>10.3f}")
    area = sum(
        0.5 * (s.sections[0].chord + s.sections[1].chord) * abs(s.sections[1].le[1] - s.sections[0].le[1])
        for s in ac.surfaces
        if "ruddervon" not in s.name
    )
    print(f"  wing area (flat: centre section, wings, winglets) {area:.3f} m^2; panels {ac.n_panels}")
    print("\nTable 3 (dr_cm/dq, m/rad)   paper / morphwing")
    for r, axis in enumerate("xyz"):
        print(f"  {axis}: " + "  ".join(f"{TABLE3[r, c]:+.4f}/{t3[r, c]:+.4f}" for c in range(6)))
    worst = np.max(np.abs(t3[:, :4] - TABLE3[:, :4]) / np.abs(TABLE3[:, :4]))
    signs = bool(np.all(np.sign(t3) == np.sign(TABLE3)))
    print(f"\nwing and winglet columns: worst relative error {worst:.3%}; all signs match: {signs}")
    from morphwing.config import dump_aircraft_toml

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
