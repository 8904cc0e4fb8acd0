"""morphwing's steady vortex lattice against two open-source peers, in one process.

    pip install ".[bench]" && python benches/compare_peers.py [--sizes 100 400 800]

Same rectangular flat wing (span 8 m, chord 1 m, both halves, uniform panels;
4 chordwise panels below 200 panels, 8 above), alpha = 5 deg, V = 30 m/s.
Times a cold solve (geometry to coefficients) in each code: the median of
--repeat runs after one warm-up run (which also triggers the peers' JIT
compilation). Prints each peer's time, the ratio to morphwing, and the
difference in CL. morphwing is timed three ways: built in code; from the
file, as a user calls it (``load_aircraft`` of the wing's aircraft file +
``AeroModel`` + ``analyze``), the time the peers' ratios are taken
against; and the re-solve, ``AeroModel.analyze`` of a model already made at
a new angle of attack (the median of 200, alternating between two angles).

Compare like with like: AeroSandbox's VortexLatticeMethod with
``align_trailing_vortices_with_wind=False`` sheds its trailing legs along the
geometry x axis, morphwing's model. PteraSoftware's steady horseshoe solver
sheds them along the freestream, which alone moves CL by a few percent at 5 deg;
its CL is therefore compared with morphwing run with ``trailing`` along the
freestream, while its time is compared with the default model (the cost is
the same).
"""

from __future__ import annotations

import argparse
import math
import statistics
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

import morphwing as mw

SPAN, CHORD, ALPHA_DEG, SPEED = 8.0, 1.0, 5.0, 30.0


def mesh(n: int) -> tuple[int, int]:
    nc = 4 if n < 200 else 8
    return nc, n // nc // 2  # spanwise panels per half


def morphwing_cl(nc: int, ns: int, trailing=(-1.0, 0.0, 0.0)) -> float:
    secs = (mw.Section((0.0, 0.0, 0.0), CHORD), mw.Section((0.0, SPAN / 2, 0.0), CHORD))
    wing = mw.Surface("wing", secs, chordwise=nc, spanwise=ns, mirror=True)
    ac = mw.Aircraft("rect", mw.Reference(SPAN * CHORD, SPAN, CHORD), (wing,))
    return mw.AeroModel(ac, trailing=trailing).analyze(mw.OperatingPoint(SPEED, ALPHA_DEG)).CL


def wing_file(nc: int, ns: int, path: Path) -> Path:
    """The rectangular wing as an aircraft file."""
    path.write_text(
        f"""name = "rect"

[reference]
area = {SPAN * CHORD}
span = {SPAN}
chord = {CHORD}

[[surface]]
name = "wing"
sections = [
  {{ le = [0.0, 0.0, 0.0], chord = {CHORD} }},
  {{ le = [0.0, {SPAN / 2}, 0.0], chord = {CHORD} }},
]
chordwise = {nc}
spanwise = {ns}
spacing = "uniform"
mirror = true
""",
        encoding="utf-8",
    )
    return path


def morphwing_file_cl(path: Path) -> float:
    """The cold solve from the file, as a user calls it."""
    ac = mw.load_aircraft(path)
    return mw.AeroModel(ac).analyze(mw.OperatingPoint(SPEED, ALPHA_DEG)).CL


def resolve_time(nc: int, ns: int, calls: int = 200) -> float:
    """Median time of ``AeroModel.analyze`` at a new angle of attack on a
    model already made (two angles, alternated)."""
    secs = (mw.Section((0.0, 0.0, 0.0), CHORD), mw.Section((0.0, SPAN / 2, 0.0), CHORD))
    wing = mw.Surface("wing", secs, chordwise=nc, spanwise=ns, mirror=True)
    model = mw.AeroModel(mw.Aircraft("rect", mw.Reference(SPAN * CHORD, SPAN, CHORD), (wing,)))
    points = [mw.OperatingPoint(SPEED, ALPHA_DEG), mw.OperatingPoint(SPEED, ALPHA_DEG + 1.0)]
    for op in points:
        model.analyze(op)
    times = []
    for k in range(calls):
        t0 = time.perf_counter()
        model.analyze(points[k % 2])
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def aerosandbox_cl(nc: int, ns: int) -> float:
    import aerosandbox as asb

    af = asb.Airfoil("naca0012")  # symmetric: a flat mean line, as morphwing's wing
    wing = asb.Wing(
        symmetric=True,
        xsecs=[
            asb.WingXSec(xyz_le=[0, 0, 0], chord=CHORD, airfoil=af),
            asb.WingXSec(xyz_le=[0, SPAN / 2, 0], chord=CHORD, airfoil=af),
        ],
    )
    airplane = asb.Airplane(wings=[wing], s_ref=SPAN * CHORD, c_ref=CHORD, b_ref=SPAN)
    vlm = asb.VortexLatticeMethod(
        airplane,
        asb.OperatingPoint(velocity=SPEED, alpha=ALPHA_DEG),
        spanwise_resolution=ns,
        chordwise_resolution=nc,
        spanwise_spacing_function=np.linspace,
        chordwise_spacing_function=np.linspace,
        align_trailing_vortices_with_wind=False,
    )
    return float(vlm.run()["CL"])


def pterasoftware_cl(nc: int, ns: int) -> float:
    import pterasoftware as ps

    af = ps.geometry.airfoil.Airfoil(name="naca0012")
    section = ps.geometry.wing_cross_section.WingCrossSection
    root = section(
        airfoil=af,
        num_spanwise_panels=ns,
        chord=CHORD,
        spanwise_spacing="uniform",
        control_surface_symmetry_type="symmetric",
    )
    tip = section(
        airfoil=af,
        num_spanwise_panels=None,
        chord=CHORD,
        Lp_Wcsp_Lpp=(0.0, SPAN / 2, 0.0),
        control_surface_symmetry_type="symmetric",
    )
    wing = ps.geometry.wing.Wing(
        wing_cross_sections=[root, tip],
        symmetric=True,
        symmetryNormal_G=(0, 1, 0),
        symmetryPoint_G_Cg=(0, 0, 0),
        num_chordwise_panels=nc,
        chordwise_spacing="uniform",
    )
    airplane = ps.geometry.airplane.Airplane(wings=[wing], s_ref=SPAN * CHORD, c_ref=CHORD, b_ref=SPAN)
    op = ps.operating_point.OperatingPoint(rho=1.225, vCg__E=SPEED, alpha=ALPHA_DEG)
    problem = ps.problems.SteadyProblem(airplanes=[airplane], operating_point=op)
    solver = ps.steady_horseshoe_vortex_lattice_method.SteadyHorseshoeVortexLatticeMethodSolver(problem)
    solver.run(calculate_streamlines=False)
    return float(-airplane.forceCoefficients_W[2])


# A kinked, swept, tapered, twisted wing with dihedral (AeroSandbox geometry
# axes: x aft, z up), for the agreement check with body rates.
KINKED = [(0.0, 0.0, 0.0, 1.2, 2.0), (0.3, 2.0, 0.2, 1.0, 1.0), (0.9, 4.0, 0.7, 0.5, -1.0)]
KINKED_REF = (6.5, 8.0, 0.9, (0.4, 0.0, 0.1))  # S, b, c, xyz_ref (AeroSandbox axes)


def agreement_with_aerosandbox() -> None:
    """CL, Cm, Cl, Cn of the kinked wing at several attitudes and body rates."""
    import aerosandbox as asb

    af = asb.Airfoil("naca0012")
    s_ref, b_ref, c_ref, xyz = KINKED_REF
    wing = asb.Wing(
        symmetric=True,
        xsecs=[asb.WingXSec(xyz_le=[x, y, z], chord=c, twist=t, airfoil=af) for x, y, z, c, t in KINKED],
    )
    airplane = asb.Airplane(wings=[wing], s_ref=s_ref, c_ref=c_ref, b_ref=b_ref, xyz_ref=list(xyz))
    secs = tuple(mw.Section((-x, y, -z), c, t) for x, y, z, c, t in KINKED)
    surf = mw.Surface("wing", secs, chordwise=4, spanwise=(12, 12), mirror=True)
    ref = mw.Reference(s_ref, b_ref, c_ref, (-xyz[0], xyz[1], -xyz[2]))
    model = mw.AeroModel(mw.Aircraft("kinked", ref, (surf,)))
    print("\nkinked, swept, tapered, twisted dihedral wing, 192 panels: morphwing - AeroSandbox")
    print(f"{'alpha beta p q r':>24} {'dCL':>10} {'dCm':>10} {'dCl':>10} {'dCn':>10}")
    for alpha, beta, p, q, r in [(4, 0, 0, 0, 0), (5, 3, 0.2, 0, 0), (3, 0, 0, 0.3, 0), (4, -2, 0, 0, 0.25)]:
        vlm = asb.VortexLatticeMethod(
            airplane,
            asb.OperatingPoint(velocity=SPEED, alpha=alpha, beta=beta, p=p, q=q, r=r),
            spanwise_resolution=12,
            chordwise_resolution=4,
            spanwise_spacing_function=np.linspace,
            chordwise_spacing_function=np.linspace,
            align_trailing_vortices_with_wind=False,
        )
        a = vlm.run()
        m = model.analyze(mw.OperatingPoint(SPEED, alpha, beta, (p, q, r)))
        print(
            f"{alpha:>6} {beta:>4} {p:>4} {q:>4} {r:>4} {m.CL - a['CL']:>+10.1e} {m.Cm - a['Cm']:>+10.1e} "
            f"{m.Cl - a['Cl']:>+10.1e} {m.Cn - a['Cn']:>+10.1e}"
        )


def timed(fn: Callable[[], float], repeat: int) -> tuple[float, float]:
    value = fn()  # warm-up (JIT compilation, imports, caches)
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), value


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--sizes", type=int, nargs="+", default=[100, 400, 800])
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    a = math.radians(ALPHA_DEG)
    freestream = (-math.cos(a), 0.0, -math.sin(a))  # direction the air moves, body axes
    peers = {"aerosandbox": aerosandbox_cl, "pterasoftware": pterasoftware_cl}
    print(f"{'panels':>6} {'code':<18} {'median ms':>10} {'x morphwing':>12} {'CL':>9} {'dCL':>10}")
    for n in args.sizes:
        nc, ns = mesh(n)
        t_code, cl_code = timed(lambda nc=nc, ns=ns: morphwing_cl(nc, ns), args.repeat)
        with tempfile.TemporaryDirectory() as tmp:
            path = wing_file(nc, ns, Path(tmp) / "rect.toml")
            t_mw, cl_mw = timed(lambda path=path: morphwing_file_cl(path), args.repeat)
        cl_mw_free = morphwing_cl(nc, ns, trailing=freestream)
        print(f"{2 * nc * ns:>6} {'morphwing (file)':<18} {1e3 * t_mw:>10.3f} {1.0:>12.1f} {cl_mw:>9.5f}")
        code = "morphwing (code)"
        print(f"{'':>6} {code:<18} {1e3 * t_code:>10.3f} {t_code / t_mw:>12.2f} {cl_code:>9.5f}")
        t_re = resolve_time(nc, ns)
        print(f"{'':>6} {'morphwing re-solve':<18} {1e3 * t_re:>10.3f} {t_re / t_mw:>12.3f}")
        for name, fn in peers.items():
            try:
                t, cl = timed(lambda fn=fn, nc=nc, ns=ns: fn(nc, ns), args.repeat)
            except ImportError:
                print(f"{'':>6} {name:<18} not installed (pip install '.[bench]')")
                continue
            ref = cl_mw_free if name == "pterasoftware" else cl_mw
            print(f"{'':>6} {name:<18} {1e3 * t:>10.3f} {t / t_mw:>12.1f} {cl:>9.5f} {cl - ref:>+10.2e}")
    try:
        agreement_with_aerosandbox()
    except ImportError:
        print("aerosandbox not installed: agreement check skipped")


if __name__ == "__main__":
    main()
