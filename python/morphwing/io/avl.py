"""Import the lifting surfaces of an AVL input file.

:func:`import_avl` reads the surface part of an AVL ``.avl`` file (the header
with the reference values, and ``SURFACE`` / ``SECTION`` blocks with
``NACA`` camber, ``YDUPLICATE``, ``SCALE``, ``TRANSLATE``, ``ANGLE``,
``COMPONENT``/``INDEX``) into an :class:`~morphwing.description.Aircraft`
whose surfaces all lie on one rigid body, so that an existing AVL model can
be analysed and then given joints. With the default ``twist_model =
"normal"`` the lattice is AVL's, point for point (sections with an
``AFILE`` aside, imported flat), and the steady solution AVL's to 1e-8
(tests/integration/test_avl_reference.py, against AVL's own numbers).

Conversions:

- Axes: AVL's geometry axes are X aft, Y right, Z up; morphwing's body frame
  is x forward, y right, z down, so ``(x, y, z) = (-X, Y, -Z)`` for every
  point (sections and the moment reference point).
- ``Ainc`` and ``ANGLE`` (deg, nose-up about the spanwise axis) become
  ``twist_deg`` (the same convention), applied as AVL applies them: to the
  panels' normals, the lattice staying flat in the untwisted chord plane,
  the NACA camber lines' slopes turning the normals too (``twist_model =
  "normal"``; ``import_avl(path, twist_model="geometric")`` turns the
  sections and bends them by the camber instead). ``SCALE`` multiplies the
  section leading edges and chords (chords by the X factor), ``TRANSLATE``
  shifts the leading edges, both in AVL axes before the conversion.
- ``YDUPLICATE 0.0`` becomes ``mirror = true``; another duplication plane is
  refused (morphwing mirrors about y = 0 only).
- Spacing parameters (``Cspace``, ``Sspace``) are kept as AVL's numbers:
  AVL's laws with AVL's vortex and collocation points
  (docs/aircraft-format.md, spacing laws).
- Per-section ``Nspan Sspace`` give each interval's panels (the interval
  starting at that section). A surface-level ``Nspanwise Sspace`` runs over
  the whole surface as in AVL (``spanwise_layout = "surface"``: the inner
  sections on the nearest strip edges, the distance measured on the
  sections before ``SCALE``), and the sections' ``Nspan Sspace`` are then
  ignored (``0 0`` included) and optional; a ``Nspanwise`` of 0 on the
  SURFACE line counts as not given.
- A section's ``CLAF`` becomes its ``claf`` (the collocation points moved
  from the bound legs by that factor, as AVL moves them).
- ``NOWAKE`` becomes ``wake = false``: the surface's strips sum their
  circulations to zero in place of their trailing-edge conditions, as in
  AVL.
- Components: a ``SURFACE`` is in a component of its own, numbered as AVL
  numbers its surfaces (a ``YDUPLICATE`` image after its surface, in the
  same component), unless ``COMPONENT`` (or ``INDEX``) joins it to others;
  surfaces of different components see each other's vortices through
  AVL's finite core (docs/physics.md section 5). A file whose surfaces are
  all in one component imports without components.
- Not imported, and named in one warning per file with their lines:
  ``AFILE``/``AIRFOIL`` camber lines (the section is flat), ``CONTROL``,
  ``CDCL``, ``BODY`` blocks, ``NOALBE``, ``NOLOAD``,
  ``DESIGN``, ``iZsym`` (a ground plane; morphwing flies in free air) and
  ``iYsym = -1``. ``iYsym = 1`` (a symmetry plane at y = 0) mirrors every
  surface, with a warning (AVL then keeps only the symmetric part of an
  asymmetric flow).
- The header's Mach number is a run case's (a warning names it when not
  0): ``OperatingPoint(mach=...)`` gives AVL's Prandtl-Glauert lattice.
- The header's optional ``CDp`` becomes ``[drag] cd0`` (both a profile drag
  coefficient on the reference area).
- A data line's numbers are read up to the first word that is not a number
  (an annotation such as ``| Mach`` after the header's numbers; AVL itself
  accepts those on the header lines only), Fortran ``D`` exponents as ``E``.
- AVL's run cases (alpha, beta and the stability-axis rates ``pb/2V``,
  ``qc/2V``, ``rb/2V`` about the reference point) are
  :func:`~morphwing.aero.avl_operating_point`. AVL's ``CD`` is the force
  along the stability x axis plus ``CDp``, and its ``CY`` includes ``-CDp
  sin(beta)``.
- :func:`aircraft_to_avl` writes an aircraft's surfaces at a shape as an AVL
  file that this reader reads back to the same lattice, and AVL to the same
  numbers (every surface in the component morphwing gives it).
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from dataclasses import dataclass, field
from pathlib import Path

from ..description.aircraft import Aircraft, Drag, Reference
from ..description.geometry import TWIST_MODELS, Section, Surface
from ..errors import ConfigError, MorphwingWarning

# Keywords are recognized by their first four characters, as AVL does.
_DATA_LINES = {"CONT": 1, "CDCL": 1, "DESI": 1, "AFIL": 1}
_FLAGS = {"NOAL", "NOLO"}
#: The keywords read but not imported, by their first four characters.
_DROPPED = {
    "CONT": "CONTROL (no control surfaces: give a hinged body instead)",
    "CDCL": "CDCL (no profile drag polar: use [drag])",
    "DESI": "DESIGN",
    "AFIL": "AFILE (the section is flat)",
    "AIRF": "AIRFOIL (the section is flat)",
    "NOAL": "NOALBE",
    "NOLO": "NOLOAD",
    "BODY": "BODY (no slender-body model)",
}


@dataclass
class _Line:
    number: int
    text: str

    @property
    def key(self) -> str:
        return self.text.split()[0][:4].upper()


@dataclass
class _SurfaceBlock:
    name: str
    line: int
    nchord: int = 0
    cspace: float = 1.0
    nspan: int | None = None
    sspace: float = 1.0
    ydup: float | None = None
    scale: tuple[float, float, float] = (1.0, 1.0, 1.0)
    translate: tuple[float, float, float] = (0.0, 0.0, 0.0)
    angle: float = 0.0
    component: int | None = None
    wake: bool = True
    sections: list[dict] = field(default_factory=list)


def import_avl(path: str | Path, twist_model: str = "normal") -> Aircraft:
    """Read the lifting surfaces of an AVL input file (see the module
    docstring). ``twist_model``: ``"normal"`` (AVL's incidence, the default)
    or ``"geometric"`` (the sections turned by it)."""
    path = Path(path)
    if twist_model not in TWIST_MODELS:
        raise ConfigError(
            f"twist_model = {twist_model!r} is invalid: it must be one of {', '.join(TWIST_MODELS)}"
        )
    try:
        raw = path.read_text(encoding="utf-8", errors="replace").splitlines()
    except OSError as e:
        raise ConfigError(f"{path}: cannot read the AVL file: {e.strerror}") from None
    lines = []
    for i, text in enumerate(raw, start=1):
        for mark in ("#", "!"):
            if mark in text:
                text = text[: text.index(mark)]
        if text.strip():
            lines.append(_Line(i, text.strip()))

    def fail(line: _Line, rule: str) -> ConfigError:
        return ConfigError(f"{path}:{line.number}: {line.text!r}: {rule}")

    def numbers(line: _Line, n_min: int, what: str) -> list[float]:
        # the numbers up to the first word that is not one (an annotation such
        # as "| Mach"); Fortran's D exponents read as E; a malformed number
        # is an error, not the end of the line
        vals = []
        for token in line.text.replace(",", " ").split():
            try:
                vals.append(float(token.replace("D", "e").replace("d", "e")))
            except ValueError:
                if token[0] in "+-.0123456789":
                    raise fail(line, f"expected {what} ({token!r} is not a number)") from None
                break
        if len(vals) < n_min or not all(math.isfinite(v) for v in vals):
            raise fail(line, f"expected {what}")
        return vals

    if len(lines) < 5:
        raise ConfigError(f"{path}: too short for an AVL file (title, Mach, symmetry, Sref Cref Bref, Xref)")
    title = lines[0].text
    dropped: dict[str, list[int]] = {}  # what is read but not imported -> its lines

    def drop(what: str, line: _Line) -> None:
        dropped.setdefault(what, []).append(line.number)

    mach = numbers(lines[1], 1, "the Mach number")[0]
    if mach != 0.0:
        warnings.warn(
            f"{path}:{lines[1].number}: Mach {mach:g} is a run-case value: give mach={mach:g} to "
            "OperatingPoint (or avl_operating_point, or morphwing aero --mach) for AVL's "
            "Prandtl-Glauert lattice; the flight kernel flies incompressible",
            MorphwingWarning,
            stacklevel=2,
        )
    isym = numbers(lines[2], 3, "iYsym iZsym Zsym")
    wall = isym[0] == 1.0  # a symmetry plane at y = 0: every surface with its image
    if isym[0] not in (0.0, 1.0):
        drop(f"iYsym = {isym[0]:g} (an antisymmetric plane; imported in free air)", lines[2])
    if isym[1] != 0.0:
        drop(f"iZsym = {isym[1]:g} (a ground plane; imported in free air)", lines[2])
    sref, cref, bref = numbers(lines[3], 3, "Sref Cref Bref")[:3]
    xref, yref, zref = numbers(lines[4], 3, "Xref Yref Zref")[:3]
    k = 5
    cdp = 0.0
    if k < len(lines) and lines[k].key not in ("SURF", "BODY"):
        try:
            cdp = float(lines[k].text.split()[0])  # optional CDp line: the aircraft's [drag] cd0
            if not (math.isfinite(cdp) and cdp >= 0.0):
                raise fail(lines[k], "CDp must be a finite number >= 0")
            k += 1
        except ValueError:
            pass
    blocks: list[_SurfaceBlock] = []
    cur: _SurfaceBlock | None = None
    in_body = False
    while k < len(lines):
        line = lines[k]
        key = line.key
        k += 1
        if key == "SURF":
            if k >= len(lines):
                raise fail(line, "SURFACE needs a name line and a Nchordwise Cspace line")
            cur = _SurfaceBlock(name=lines[k].text, line=line.number)
            dims = numbers(lines[k + 1], 2, "Nchordwise Cspace [Nspan Sspace]")
            if dims[0] < 1 or dims[0] != int(dims[0]):
                raise fail(lines[k + 1], "Nchordwise must be an integer >= 1")
            cur.nchord, cur.cspace = int(dims[0]), dims[1]
            if len(dims) >= 4 and dims[2] != 0.0:  # 0: not given, the sections' counts apply
                if dims[2] < 1 or dims[2] != int(dims[2]):
                    raise fail(lines[k + 1], "Nspanwise must be an integer >= 1 (or 0: the sections')")
                cur.nspan, cur.sspace = int(dims[2]), dims[3]
            blocks.append(cur)
            in_body = False
            k += 2
        elif key == "BODY":
            drop(_DROPPED["BODY"], line)
            in_body = True
            cur = None
        elif in_body:
            continue
        elif cur is None:
            raise fail(line, "expected SURFACE before this line")
        elif key == "YDUP":
            cur.ydup = numbers(lines[k], 1, "Ydupl")[0]
            k += 1
        elif key == "SCAL":
            cur.scale = tuple(numbers(lines[k], 3, "Xscale Yscale Zscale")[:3])  # type: ignore[assignment]
            k += 1
        elif key == "TRAN":
            cur.translate = tuple(numbers(lines[k], 3, "dX dY dZ")[:3])  # type: ignore[assignment]
            k += 1
        elif key == "ANGL":
            cur.angle = numbers(lines[k], 1, "dAinc (deg)")[0]
            k += 1
        elif key == "CLAF":
            if not cur.sections:
                raise fail(line, "CLAF must follow a SECTION")
            value = numbers(lines[k], 1, "CLaf")[0]
            cur.sections[-1]["claf"] = value
            k += 1
        elif key == "NOWA":
            cur.wake = False
        elif key in ("COMP", "INDE"):
            value = numbers(lines[k], 1, "Lcomp")[0]
            if value != int(value) or value < 0:
                raise fail(lines[k], "a COMPONENT (INDEX) is an integer >= 0")
            cur.component = int(value)
            k += 1
        elif key == "SECT":
            vals = numbers(lines[k], 5, "Xle Yle Zle Chord Ainc [Nspan Sspace]")
            sec = {"le": vals[:3], "chord": vals[3], "ainc": vals[4], "line": lines[k].number, "camber": None}
            if len(vals) >= 7:  # checked by _surface: ignored when the SURFACE line gives Nspanwise
                sec["nspan"], sec["sspace"] = vals[5], vals[6]
            cur.sections.append(sec)
            k += 1
        elif key == "NACA":
            if not cur.sections:
                raise fail(line, "NACA must follow a SECTION")
            digits = lines[k].text.split()[0]
            if len(digits) != 4 or not digits.isdigit():
                raise fail(lines[k], "morphwing reads 4-digit NACA designations only")
            cur.sections[-1]["camber"] = f"NACA{digits}"
            k += 1
        elif key in ("AIRF",):
            drop(_DROPPED["AIRF"], line)
            while k < len(lines) and _is_number_line(lines[k].text):
                k += 1
        elif key in _DATA_LINES:
            drop(_DROPPED[key], line)
            k += _DATA_LINES[key]
        elif key in _FLAGS:
            drop(_DROPPED[key], line)
        else:
            raise fail(line, "not an AVL keyword morphwing knows")
    if not blocks:
        raise ConfigError(f"{path}: no SURFACE in the file")

    # AVL's components: a SURFACE without COMPONENT is its own, numbered as
    # AVL numbers its surfaces (a YDUPLICATE image counted after its
    # surface, in the same component)
    number = 1
    for b in blocks:
        if b.component is None:
            b.component = number
        number += 2 if b.ydup is not None else 1
    if wall:
        doubled = [b.name for b in blocks if b.ydup is not None]
        if doubled:
            raise ConfigError(
                f"{path}: iYsym = 1 and YDUPLICATE on {', '.join(doubled)}: the symmetry plane already "
                "images every surface; give one or the other"
            )
        for b in blocks:
            b.ydup = 0.0
        warnings.warn(
            f"{path}:{lines[2].number}: iYsym = 1 (a symmetry plane at y = 0) is imported as every surface "
            "mirrored: the same numbers in symmetric flight; with sideslip or roll and yaw rates AVL keeps "
            "only the flow's symmetric part, morphwing the whole",
            MorphwingWarning,
            stacklevel=2,
        )
    surfaces = [_surface(path, b, twist_model) for b in blocks]
    if len({s.component for s in surfaces}) == 1:
        surfaces = [dataclasses.replace(s, component=None) for s in surfaces]
    if dropped:
        listed = "; ".join(
            f"{what} (line{'s' if len(at) > 1 else ''} {', '.join(map(str, at))})"
            for what, at in dropped.items()
        )
        warnings.warn(f"{path}: read but not imported: {listed}", MorphwingWarning, stacklevel=2)
    ref = Reference(area=sref, span=bref, chord=cref, point=(-xref, yref, -zref))
    return Aircraft(name=title, reference=ref, surfaces=tuple(surfaces), drag=Drag(cd0=cdp))


def _is_number_line(text: str) -> bool:
    try:
        [float(t) for t in text.split()]
    except ValueError:
        return False
    return True


def _surface(path: Path, b: _SurfaceBlock, twist_model: str) -> Surface:
    where = f"{path}:{b.line}: SURFACE {b.name!r}"
    if len(b.sections) < 2:
        raise ConfigError(f"{where}: needs at least 2 SECTIONs, has {len(b.sections)}")
    if b.ydup is not None and b.ydup != 0.0:
        raise ConfigError(f"{where}: YDUPLICATE {b.ydup} is invalid: morphwing mirrors about y = 0 only")
    sx, sy, sz = b.scale
    tx, ty, tz = b.translate
    sections = []
    for s in b.sections:
        x, y, z = s["le"]
        le_avl = (x * sx + tx, y * sy + ty, z * sz + tz)
        sections.append(
            Section(
                le=(-le_avl[0], le_avl[1], -le_avl[2]),
                chord=s["chord"] * sx,
                twist_deg=s["ainc"] + b.angle,
                camber=s["camber"],
                claf=s.get("claf", 1.0),
            )
        )
    layout = "intervals"
    if b.nspan is not None:
        if b.nspan < 1 or b.nspan != int(b.nspan):
            raise ConfigError(f"{where}: Nspanwise = {b.nspan:g} is invalid: it must be an integer >= 1")
        spanwise: int | tuple[int, ...] = int(b.nspan)
        spacing: float | tuple[float, ...] = float(b.sspace)
        layout = "surface"
    else:
        # Each interval's count comes from the section that starts it (the last one's is unused).
        missing = [s["line"] for s in b.sections[:-1] if "nspan" not in s]
        if missing:
            raise ConfigError(
                f"{where}: the SECTION on line {missing[0]} gives no Nspan Sspace and the surface has no "
                "Nspanwise: AVL needs one or the other"
            )
        for s in b.sections[:-1]:
            if s["nspan"] < 1 or s["nspan"] != int(s["nspan"]):
                raise ConfigError(
                    f"{path}:{s['line']}: Nspan = {s['nspan']:g} is invalid: it must be an integer >= 1 "
                    "when the SURFACE line gives no Nspanwise"
                )
        spanwise = tuple(int(s["nspan"]) for s in b.sections[:-1])
        spacing = tuple(float(s["sspace"]) for s in b.sections[:-1])
    try:
        return Surface(
            name=b.name,
            sections=tuple(sections),
            chordwise=b.nchord,
            spanwise=spanwise,
            spacing=spacing,
            chordwise_spacing=float(b.cspace),
            mirror=b.ydup == 0.0,
            twist_model=twist_model,
            spanwise_layout=layout,
            component=b.component,
            layout_scale=(sy, sz) if layout == "surface" else (1.0, 1.0),
            wake=b.wake,
        )
    except ConfigError as e:
        raise ConfigError(f"{where}: {e}") from None


#: morphwing's named spacing laws as the nearest AVL spacing parameters.
_AVL_SPACING = {"uniform": 0.0, "cosine": 1.0, "neg-sine": 2.0, "sine": -2.0}


def _avl_law(law: str | float, reverse: bool, approximate: set[str], surface: str) -> float:
    """AVL's spacing parameter of a law, run the other way if ``reverse``
    (a mirror image's interval: the sine part changes sides); a named law
    other than ``uniform`` is AVL's nearest law, not its lattice (noted in
    ``approximate``)."""
    if isinstance(law, str):
        if law != "uniform":
            approximate.add(surface)
        value = _AVL_SPACING[law]
    else:
        value = float(law)
    return -value if reverse and 1.0 < abs(value) < 3.0 else value


def aircraft_to_avl(aircraft: Aircraft, q=None) -> str:
    """The lifting surfaces of ``aircraft`` at joint coordinates ``q``
    (default ``q0``) as an AVL input file, which :func:`import_avl` reads
    back to the same lattice, and AVL solves to the same numbers, for
    surfaces whose spacing laws are AVL's parameters (numbers) and whose
    twist and camber are in the normals, where no body turns a chord;
    otherwise with a warning that says what differs (a named law written as
    AVL's nearest; a geometric twist or camber written to the normals).

    Every surface is written as a rigid AVL ``SURFACE`` in AVL's axes (X aft,
    Y right, Z up: ``(X, Y, Z) = (-x, y, -z)``), its sections posed with
    their body at ``q``: leading edge, chord, ``Ainc`` (the section's twist,
    plus the body's rotation of the chord in the x-z plane), the NACA camber,
    and each interval's ``Nspan Sspace``. A mirrored surface on the root body
    becomes ``YDUPLICATE 0.0``; on a moving body its image is written as a
    surface of its own (the two halves need not be mirror images at ``q``).
    AVL applies ``Ainc`` to the normals (``twist_model = "normal"``); a
    surface whose twist is geometric in morphwing is written the same way,
    with a warning. The header carries the reference values and ``CDp`` (the
    aircraft's ``cd0``). Joints, masses, thrust and fuselage drag have no AVL
    counterpart and are not written. A body rotation that turns a surface's
    chords about its spanwise axis is written as an incidence of the normals
    (AVL keeps every chord along X; a warning says so); one that turns them
    out of the x-z plane or along the span (sweep) cannot be written as AVL
    sections and is refused.
    """
    import numpy as np

    nj = len(aircraft.joint_names)
    qv = np.asarray(aircraft.q0 if q is None else q, dtype=float)
    if qv.shape != (nj,) or not np.all(np.isfinite(qv)):
        raise ConfigError(f"q = {np.asarray(q).tolist()} is invalid: expected {nj} finite joint coordinates")
    order = aircraft.body_order if aircraft.bodies else ()
    if aircraft.bodies:
        rot, trans = aircraft.compile().body_poses(np.ascontiguousarray(qv))
    root = order[0] if order else None

    def avl(p) -> str:
        return f"{-p[0]:.12g} {p[1]:.12g} {-p[2]:.12g}"

    def name_of(text: str, default: str) -> str:
        # a name line AVL and import_avl read back: no comment marks, not empty
        clean = text.replace("!", " ").replace("#", " ").strip()
        return clean or default

    ref = aircraft.reference
    out = [
        name_of(aircraft.name, "aircraft"),
        "0.0                     ! Mach",
        "0 0 0.0                 ! iYsym iZsym Zsym",
        f"{ref.area:.12g} {ref.chord:.12g} {ref.span:.12g}   ! Sref Cref Bref",
        f"{avl(ref.point)}   ! Xref Yref Zref",
        f"{aircraft.drag.cd0:.12g}   ! CDp",
    ]
    geometric: list[str] = []
    turned: list[str] = []
    approximate: set[str] = set()
    for s in aircraft.surfaces:
        k = order.index(s.body) if s.body is not None and order else 0
        r, t = (rot[k], trans[k]) if aircraft.bodies else (np.eye(3), np.zeros(3))
        moving = aircraft.bodies and s.body not in (None, root)
        chord_dir = r @ np.array([-1.0, 0.0, 0.0])
        # the surface's posed spanwise axis (y-z projection, first to last section)
        span = r @ (np.asarray(s.sections[-1].le, dtype=float) - np.asarray(s.sections[0].le, dtype=float))
        span[0] = 0.0
        axis = span / np.linalg.norm(span)
        if abs(chord_dir[1]) > 1e-9 or abs(chord_dir @ axis) > 1e-9:
            raise ConfigError(
                f"surface {s.name!r} on body {s.body!r} at q = {qv.tolist()}: its chords turn out of the x-z "
                f"plane or along its span (direction {chord_dir.tolist()}); an AVL section's chord lies "
                "along X: write the aircraft at q = 0 (the bodies' reference positions) or at a shape "
                "whose joints keep the chords there (axes along x, or along y for a horizontal surface)"
            )
        # the body's turn of the chord about the spanwise axis, nose up positive
        # (twist_deg's sense: the right-hand rotation about the axis)
        up = np.cross(axis, np.array([-1.0, 0.0, 0.0]))
        extra = math.degrees(math.atan2(chord_dir @ up, -chord_dir[0]))
        if abs(extra) > 1e-9:
            turned.append(s.name)
        if s.twist_model == "geometric" and any(sec.twist_deg != 0.0 or sec.camber for sec in s.sections):
            geometric.append(s.name)
        halves = [(s.name, s.sections, False)]
        if s.mirror and moving:
            halves.append((f"{s.name}:mirror", tuple(reversed(s.sections)), True))
        for name, sections, image in halves:
            counts = list(reversed(s.spanwise)) if image else list(s.spanwise)  # type: ignore[arg-type]
            laws = [_avl_law(law, image, approximate, s.name) for law in s.spacing]
            laws = list(reversed(laws)) if image else laws
            chord_law = _avl_law(s.chordwise_spacing, False, approximate, s.name)
            whole = s.spanwise_layout == "surface"
            head = f"{s.chordwise} {chord_law:.12g}"
            if whole:
                head += f" {sum(counts)} {laws[0]:.12g}   ! Nchordwise Cspace Nspanwise Sspace"
            else:
                head += "   ! Nchordwise Cspace"
            out += ["#", "SURFACE", name_of(name, "surface"), head]
            # AVL puts each SURFACE in a component of its own unless told
            out += ["COMPONENT", f"{(s.component or 0) + 1}   ! morphwing component {s.component or 0}"]
            if s.mirror and not moving:
                out += ["YDUPLICATE", "0.0"]
            if not s.wake:
                out += ["NOWAKE"]
            # a whole-surface layout measured on scaled sections: AVL's SCALE
            unscale = np.ones(3)
            if whole and s.layout_scale != (1.0, 1.0):
                sy, sz = s.layout_scale
                out += ["SCALE", f"1.0 {sy:.12g} {sz:.12g}"]
                unscale = np.array([1.0, sy, sz])
            for i, sec in enumerate(sections):
                le = np.asarray(sec.le, dtype=float)
                if image:
                    le = le * np.array([1.0, -1.0, 1.0])
                le = (r @ le + t) / unscale
                line = f"{avl(le)} {sec.chord:.12g} {sec.twist_deg + extra:.12g}"
                if i < len(sections) - 1 and not whole:
                    line += f" {counts[i]} {laws[i]:.12g}"
                out += ["SECTION", line + "   ! Xle Yle Zle Chord Ainc [Nspan Sspace]"]
                if sec.camber is not None:
                    out += ["NACA", _naca_digits(sec.camber)]
                if sec.claf != 1.0:
                    out += ["CLAF", f"{sec.claf:.12g}"]
    if geometric:
        warnings.warn(
            f"surfaces {', '.join(geometric)}: their twist or camber is geometric in morphwing; AVL applies "
            "AINC and camber to the panels' normals (twist_model = \"normal\"): AVL's lattice is flat, "
            "its numbers differ (by a fraction of a per cent in lift for a few degrees of twist, more "
            "where a wake passes a tail)",
            MorphwingWarning,
            stacklevel=2,
        )
    if approximate:
        warnings.warn(
            f"surfaces {', '.join(sorted(approximate))}: their spacing laws are morphwing's named laws, "
            "written as the nearest AVL spacing parameter; AVL places its vortices and collocation "
            "points by its own laws, so its lattice differs from this one (give the spacing as AVL's "
            "parameter, a number, for the same lattice)",
            MorphwingWarning,
            stacklevel=2,
        )
    if turned:
        warnings.warn(
            f"surfaces {', '.join(turned)}: their bodies turn their chords at this shape; AVL keeps every "
            "chord along X, so the turn is written as an incidence of the normals (Ainc), the panels "
            "untwisted",
            MorphwingWarning,
            stacklevel=2,
        )
    return "\n".join(out) + "\n"


def _naca_digits(code: str) -> str:
    """The four digits of a NACA 4-digit designation (validated)."""
    from ..description.geometry import naca4_camber

    naca4_camber(code)
    return "".join(c for c in code if c.isdigit())
