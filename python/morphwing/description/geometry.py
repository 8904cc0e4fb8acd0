"""Lifting surfaces described by sections, meshed into panels only when asked.

Every coordinate is in the body frame F of docs/physics.md (x forward, y right, z down),
metres. A :class:`Surface` is a list of :class:`Section` (leading-edge point,
chord, twist, optional NACA 4-digit camber line) with chordwise and spanwise
panel counts; :meth:`Surface.mesh` turns it into :class:`SurfaceMesh` grids of
quadrilateral panels, one for the surface and one for its mirror image when
``mirror`` is set.

Conventions
-----------
- Chord direction at zero twist is -x (leading edge forward).
- ``twist_deg`` is a right-hand rotation of the section about its spanwise axis
  (the y-z projection of the direction to the neighbouring sections, oriented
  from the first section to the last) through the leading edge. For a surface
  whose sections run towards +y, positive twist raises the leading edge
  (nose-up incidence), as in AVL.
- Camber displaces the mean line towards the section's "up" side
  (``chord x spanwise``, -z for a wing spanning +y).
- Spanwise counts and spacings apply to each interval between two consecutive
  sections, so a kink gets its own clustering.
- Spacing laws on an interval [0, 1] with n panels, k = 0..n:
  ``uniform`` k/n; ``cosine`` (1 - cos(pi k/n))/2, clustered at both ends;
  ``sine`` sin(pi k/(2n)), clustered at the interval's end (the second
  section; chordwise: the trailing edge); ``neg-sine`` 1 - cos(pi k/(2n)),
  clustered at its start (the first section; chordwise: the leading edge).
  With a named law each horseshoe sits on its panel's quarter chord and its
  collocation point at the three-quarter chord, mid-span.
- A number instead of a name is AVL's spacing parameter s in [-3, 3] (0 and
  +-3 equal, +-1 cosine, +2 sine clustered at the start, -2 at the end,
  values in between blending the neighbouring laws), with AVL's own points:
  chordwise, each panel's edges, bound leg and collocation point are points
  of one law on a grid four times finer (cosine: the angle grid pi/(4n + 2),
  edges at its points 4i + 1, bound legs at 4i + 2, collocation points at
  4i + 4; sine: (pi/2)/(4n + 1); uniform: 1/(4n), edges at 4i, legs at
  4i + 1, collocation points at 4i + 3; the end edges at 0 and 1), so the
  vortices are not at their panels' quarter chords; spanwise, the strip
  edges at the law's points k/n of its parameter and each collocation point
  at the parameter's midpoint (k + 1/2)/n. The lattice of an AVL file read
  with :func:`~morphwing.io.avl.import_avl` is AVL's lattice, point for
  point.
"""

from __future__ import annotations

import itertools
import math
import re
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from ..errors import ConfigError

SPACINGS = ("uniform", "cosine", "sine", "neg-sine")
#: How a section's twist is applied: turning the section, or turning the normals.
TWIST_MODELS = ("geometric", "normal")
#: How the trailing legs leave a surface's horseshoes (``Surface.trailing_legs``).
TRAILING_LEGS = ("straight", "chord")
#: How the spanwise counts and laws are laid out: per interval, or over the whole surface.
SPANWISE_LAYOUTS = ("intervals", "surface")

_NACA4 = re.compile(r"^NACA\s*(\d)(\d)(\d\d)$", re.IGNORECASE)


def _check_law(kind: str | float, key: str = "spacing") -> None:
    if isinstance(kind, str):
        if kind not in SPACINGS:
            raise ConfigError(f"{key} = {kind!r} is invalid: it must be one of {', '.join(SPACINGS)}")
        return
    if isinstance(kind, bool) or not isinstance(kind, (int, float)) or not math.isfinite(kind):
        raise ConfigError(
            f"{key} = {kind!r} is invalid: it must be one of {', '.join(SPACINGS)} "
            "or AVL's spacing parameter (a number in [-3, 3])"
        )
    if abs(kind) > 3.0:
        raise ConfigError(f"{key} = {kind!r} is invalid: AVL's spacing parameter lies in [-3, 3]")


def _equal(kind: str | float) -> bool:
    """Whether a law is the equal spacing (named, or AVL's 0 and +-3)."""
    return kind == "uniform" or (not isinstance(kind, str) and abs(kind) in (0.0, 3.0))


def _avl_weights(s: float) -> tuple[float, float, float]:
    """Weights of the equal, cosine and sine laws in AVL's parameter ``s``."""
    a = abs(float(s))
    if a <= 1.0:
        return 1.0 - a, a, 0.0
    if a <= 2.0:
        return 0.0, 2.0 - a, a - 1.0
    return a - 2.0, 0.0, 3.0 - a


def spacing(kind: str | float, n: int) -> NDArray[np.float64]:
    """Fractions 0 = t_0 < ... < t_n = 1 of an interval split into ``n`` panels.

    ``kind`` is one of ``uniform``, ``cosine``, ``sine``, ``neg-sine`` or
    AVL's spacing parameter (a number; see the module docstring): the
    spanwise strip edges of that law.
    """
    return span_points(kind, n)[0]


def span_points(kind: str | float, n: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(edges (n + 1,), collocation points (n,)) of ``n`` strips on an
    interval [0, 1]: a named law's collocation points at its strips' middles,
    AVL's at the midpoints of its law's parameter (module docstring)."""
    if not isinstance(n, int) or isinstance(n, bool) or n < 1:
        raise ConfigError(f"panel count n = {n!r} is invalid: it must be an integer >= 1")
    _check_law(kind)
    if _equal(kind):
        kind = "uniform"  # AVL's equal law: the same points
    if isinstance(kind, str):
        k = np.arange(n + 1, dtype=float)
        if kind == "uniform":
            t = k / n
        elif kind == "cosine":
            t = 0.5 * (1.0 - np.cos(np.pi * k / n))
        elif kind == "sine":
            t = np.sin(0.5 * np.pi * k / n)
        else:
            t = 1.0 - np.cos(0.5 * np.pi * k / n)
        t[0], t[-1] = 0.0, 1.0
        return t, 0.5 * (t[:-1] + t[1:])
    w0, w1, w2 = _avl_weights(kind)
    u = np.arange(2 * n + 1, dtype=float) / (2 * n)  # edges at even points, collocation at odd
    sine = 1.0 - np.cos(0.5 * np.pi * u) if kind >= 0 else np.sin(0.5 * np.pi * u)
    t = w0 * u + w1 * 0.5 * (1.0 - np.cos(np.pi * u)) + w2 * sine
    t[0], t[-1] = 0.0, 1.0
    return t[0::2].copy(), t[1::2].copy()


def chord_points(
    kind: str | float, n: int, claf: float = 1.0
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """(edges (n + 1,), bound legs (n,), collocation points (n,)) as chord
    fractions of ``n`` chordwise panels: a named law's legs and points at
    each panel's quarter and three-quarter chord, AVL's on its law's finer
    grid (module docstring). ``claf`` (AVL's ``CLAF``) moves each
    collocation point from its bound leg by ``claf`` times the usual
    distance (two steps of the finer grid; half a panel with a named law)."""
    if not isinstance(n, int) or isinstance(n, bool) or n < 1:
        raise ConfigError(f"panel count n = {n!r} is invalid: it must be an integer >= 1")
    _check_law(kind, "chordwise_spacing")
    if _equal(kind):
        kind = "uniform"  # AVL's equal law: the same points
    if isinstance(kind, str):
        t = span_points(kind, n)[0]
        d = np.diff(t)
        return t, t[:-1] + 0.25 * d, t[:-1] + (0.25 + 0.5 * claf) * d
    w0, w1, w2 = _avl_weights(kind)
    i = np.arange(n, dtype=float)
    inner = i[1:]
    # equal
    e0 = np.r_[4.0 * i, 4.0 * n] / (4 * n)
    v0, c0 = (4.0 * i + 1.0) / (4 * n), (4.0 * i + 1.0 + 2.0 * claf) / (4 * n)
    # cosine, on the angle grid pi/(4n + 2)
    h1 = np.pi / (4 * n + 2)

    def x1(k: NDArray[np.float64]) -> NDArray[np.float64]:
        return 0.5 * (1.0 - np.cos(k * h1))

    e1 = np.r_[0.0, x1(4.0 * inner + 1.0), 1.0]
    v1, c1 = x1(4.0 * i + 2.0), x1(4.0 * i + 2.0 + 2.0 * claf)
    # sine, on the angle grid (pi/2)/(4n + 1): clustered at the leading edge
    # for s > 0, at the trailing edge for s < 0
    h2 = 0.5 * np.pi / (4 * n + 1)
    if kind >= 0:

        def x2(k: NDArray[np.float64]) -> NDArray[np.float64]:
            return 1.0 - np.cos(k * h2)

        e2 = np.r_[0.0, x2(4.0 * inner + 1.0), 1.0]
        v2, c2 = x2(4.0 * i + 2.0), x2(4.0 * i + 2.0 + 2.0 * claf)
    else:
        e2 = np.r_[np.sin(4.0 * i * h2), 1.0]
        v2, c2 = np.sin((4.0 * i + 1.0) * h2), np.sin((4.0 * i + 1.0 + 2.0 * claf) * h2)
    edges = w0 * e0 + w1 * e1 + w2 * e2
    edges[0], edges[-1] = 0.0, 1.0
    return edges, w0 * v0 + w1 * v1 + w2 * v2, w0 * c0 + w1 * c1 + w2 * c2


def naca4_camber(code: str) -> tuple[float, float]:
    """(maximum camber m, its chordwise position p), as fractions of the chord,
    of a NACA 4-digit designation such as ``"NACA2412"`` (thickness ignored:
    the vortex lattice is a thin surface)."""
    match = _NACA4.match(code.strip()) if isinstance(code, str) else None
    if match is None:
        raise ConfigError(
            f"camber = {code!r} is invalid: it must be a NACA 4-digit designation like 'NACA2412'"
        )
    m = int(match.group(1)) / 100.0
    p = int(match.group(2)) / 10.0
    if m > 0.0 and not 0.0 < p < 1.0:
        raise ConfigError(
            f"camber = {code!r} is invalid: a cambered NACA section needs its second digit "
            "(position of maximum camber, tenths of chord) between 1 and 9"
        )
    return m, p


def naca4_mean_line(code: str, x: NDArray[np.float64]) -> NDArray[np.float64]:
    """Height of the NACA 4-digit mean line above the chord at chord fractions
    ``x``, as a fraction of the chord (Abbott and von Doenhoff 1959, Sec. 6.4)."""
    m, p = naca4_camber(code)
    x = np.asarray(x, dtype=float)
    if m == 0.0:
        return np.zeros_like(x)
    fore = m / p**2 * (2.0 * p * x - x**2)
    aft = m / (1.0 - p) ** 2 * ((1.0 - 2.0 * p) + 2.0 * p * x - x**2)
    return np.where(x < p, fore, aft)


def naca4_mean_line_slope(code: str, x: NDArray[np.float64]) -> NDArray[np.float64]:
    """Slope d(height)/d(chord fraction) of the NACA 4-digit mean line at
    chord fractions ``x`` (the derivative of :func:`naca4_mean_line`)."""
    m, p = naca4_camber(code)
    x = np.asarray(x, dtype=float)
    if m == 0.0:
        return np.zeros_like(x)
    return np.where(x < p, 2.0 * m / p**2 * (p - x), 2.0 * m / (1.0 - p) ** 2 * (p - x))


def _rotate(v: NDArray[np.float64], axis: NDArray[np.float64], angle: float) -> NDArray[np.float64]:
    """Rodrigues rotation of ``v`` about the unit ``axis`` by ``angle`` (rad)."""
    c, s = math.cos(angle), math.sin(angle)
    return v * c + np.cross(axis, v) * s + axis * float(np.dot(axis, v)) * (1.0 - c)


@dataclass(frozen=True)
class Section:
    """One cross-section of a lifting surface.

    Attributes:
        le: leading-edge point, m, body frame.
        chord: chord length, m (> 0).
        twist_deg: incidence about the spanwise axis through the leading edge, deg.
        camber: NACA 4-digit designation of the mean line, or None (flat plate).
        claf: the section's lift-slope factor, as AVL's ``CLAF``: each
            collocation point lies ``claf`` times its usual distance behind
            its bound leg (lofted between sections with their chords; 1: the
            usual placement).
    """

    le: tuple[float, float, float]
    chord: float
    twist_deg: float = 0.0
    camber: str | None = None
    claf: float = 1.0

    def __post_init__(self) -> None:
        le = tuple(float(v) for v in self.le)
        if len(le) != 3 or not all(math.isfinite(v) for v in le):
            raise ConfigError(f"le = {self.le!r} is invalid: it must be three finite numbers (m)")
        object.__setattr__(self, "le", le)
        if not (math.isfinite(self.chord) and self.chord > 0.0):
            raise ConfigError(f"chord = {self.chord!r} is invalid: it must be a finite number > 0 (m)")
        if not math.isfinite(self.twist_deg):
            raise ConfigError(f"twist_deg = {self.twist_deg!r} is invalid: it must be finite")
        if self.camber is not None:
            naca4_camber(self.camber)
        if isinstance(self.claf, bool) or not (
            isinstance(self.claf, int | float) and math.isfinite(self.claf) and 0.0 < self.claf <= 1.5
        ):
            raise ConfigError(f"claf = {self.claf!r} is invalid: it must be a number in (0, 1.5]")


@dataclass(frozen=True)
class SurfaceMesh:
    """A structured grid of quadrilateral panels on one lifting surface.

    Attributes:
        name: the surface's name (``<name>:mirror`` for a mirror image).
        points: (n_chord + 1, n_span + 1, 3) grid points on the mean surface,
            m, body frame; index 0 along the chord is the leading edge, and
            the spanwise index runs so that panel normals point to the
            surface's "up" side (-z for a wing).
        incidence: (n_span, n_chord) incidence of each panel's normal, rad,
            for a surface whose twist (and camber) is applied to the normals
            (``twist_model = "normal"``; the grid then is flat); None when
            the twist is in the grid.
        placement: (n_span, n_chord, 3) each horseshoe's place in its panel,
            ``[f_b, f_c, f_s]`` (bound leg at the chord fraction ``f_b`` of
            the panel, collocation point at ``f_c`` of its chord and ``f_s``
            of its span); None for the quarter-chord rule ``[0.25, 0.75,
            0.5]``.
    """

    name: str
    points: NDArray[np.float64] = field(repr=False)
    incidence: NDArray[np.float64] | None = field(default=None, repr=False)
    placement: NDArray[np.float64] | None = field(default=None, repr=False)

    def panel_incidence(self) -> NDArray[np.float64]:
        """(n_panels,) incidence of each panel's normal, rad (0 where the
        twist is in the grid), in :meth:`panel_corners` order."""
        if self.incidence is None:
            return np.zeros(self.n_panels)
        return self.incidence.reshape(-1)

    def panel_placement(self) -> NDArray[np.float64]:
        """(n_panels, 3) each horseshoe's place in its panel, in
        :meth:`panel_corners` order."""
        if self.placement is None:
            return np.tile(np.array([0.25, 0.75, 0.5]), (self.n_panels, 1))
        return self.placement.reshape(-1, 3)

    @property
    def n_chordwise(self) -> int:
        return int(self.points.shape[0] - 1)

    @property
    def n_spanwise(self) -> int:
        return int(self.points.shape[1] - 1)

    @property
    def n_panels(self) -> int:
        return self.n_chordwise * self.n_spanwise

    def panel_corners(self) -> NDArray[np.float64]:
        """(n_panels, 4, 3) corners ``[le_a, le_b, te_a, te_b]`` of each panel,
        strip by strip (spanwise), leading edge to trailing edge within a strip."""
        p = self.points
        le_a = p[:-1, :-1]
        le_b = p[:-1, 1:]
        te_a = p[1:, :-1]
        te_b = p[1:, 1:]
        corners = np.stack([le_a, le_b, te_a, te_b], axis=2)  # (nc, ns, 4, 3)
        return np.ascontiguousarray(corners.transpose(1, 0, 2, 3).reshape(-1, 4, 3))


def _surface_layout(
    name: str, secs: tuple[Section, ...], law: str | float, n: int, scale: tuple[float, float] = (1.0, 1.0)
) -> list[tuple[NDArray[np.float64], NDArray[np.float64]]]:
    """One spacing law of ``n`` strips over a whole surface, its parameter
    the distance along the leading edges in the y-z plane; each inner
    section moved onto the strip edge nearest to it and the strips between
    two sections stretched to fit. Returns each interval's (edges,
    collocation points) as fractions of the interval."""
    le = np.array([sec.le for sec in secs])
    d = np.linalg.norm(np.diff(le[:, 1:] / np.asarray(scale)[None, :], axis=0), axis=1)
    at = np.r_[0.0, np.cumsum(d)] / d.sum()
    edges, coll = span_points(law, n)
    snapped = [0]
    for k in range(1, len(secs) - 1):
        j = int(np.argmin(np.abs(edges - at[k])))
        if j <= snapped[-1] or j >= n:
            raise ConfigError(
                f'surface {name!r}: spanwise = {n} is invalid for spanwise_layout = "surface": '
                f"section {k} (at {at[k]:.3g} of the span) falls on strip edge {j} of {n}, leaving "
                "an interval without strips; give more strips or per-interval counts"
            )
        snapped.append(j)
    snapped.append(n)
    out = []
    for j0, j1 in itertools.pairwise(snapped):
        e0, e1 = edges[j0], edges[j1]
        e = (edges[j0 : j1 + 1] - e0) / (e1 - e0)
        e[0], e[-1] = 0.0, 1.0
        out.append((e, (coll[j0:j1] - e0) / (e1 - e0)))
    return out


@dataclass(frozen=True)
class Surface:
    """A lifting surface: sections joined by straight (ruled) panels.

    Attributes:
        name: unique name.
        sections: two or more :class:`Section`, in spanwise order.
        chordwise: number of chordwise panels (>= 1).
        spanwise: panels per interval between consecutive sections; one
            integer for every interval, or one per interval. With
            ``spanwise_layout = "surface"``: one integer, the strips of the
            whole surface.
        spacing: spanwise spacing law per interval (one law or one per
            interval): a name or AVL's spacing parameter (module docstring).
        chordwise_spacing: chordwise spacing law, a name or AVL's parameter.
        mirror: also mesh the image of the surface in the x-z plane (y -> -y).
        body: name of the rigid body that carries the surface (None: the root).
        twist_model: how the sections' ``twist_deg`` is applied:
            ``"geometric"`` (the default) turns the sections themselves;
            ``"normal"`` leaves the panels in the untwisted chord plane and
            turns their normals by the twist in the boundary condition, the
            linearized incidence of AVL's ``ANGLE`` and ``AINC``
            (docs/physics.md section 5); a NACA camber line then turns the
            normals by its slope too, the grid staying flat.
        spanwise_layout: ``"intervals"`` (the default): ``spanwise`` and
            ``spacing`` per interval; ``"surface"``: one law over the whole
            surface, its parameter the distance along the leading edges in
            the y-z plane, and each inner section on the strip edge nearest
            to it, the strips between two sections stretched to fit (AVL's
            surface-level ``Nspanwise Sspace``). ``spanwise`` then becomes
            the strips of each interval.
        layout_scale: (s_y, s_z), with ``spanwise_layout = "surface"``: the
            distance along the leading edges measured with y / s_y and z /
            s_z (AVL measures it on the sections as written, before its
            ``SCALE``; the import passes the scale here).
        wake: the surface sheds a wake (trailing legs); False: each of its
            strips' circulations sum to zero in place of the trailing-edge
            panel's flow tangency, so that its trailing legs cancel (AVL's
            ``NOWAKE``, for a fuselage modelled as a surface: moments, no
            lift of its own; the steady and flight lattices).
        component: the surface's component (an integer >= 0; None is 0,
            where every surface is by default). Surfaces of one component
            see each other's horseshoes bare; those of different components
            see them through a finite core of twice each bound leg's width
            in the y-z plane (AVL's components; docs/physics.md section 5).
        trailing_legs: ``"straight"`` (default): the trailing legs leave
            each bound leg's ends along the lattice's trailing direction (-x
            of the body, as in AVL); ``"chord"``: they first follow the
            strip's side edges to its trailing-edge corners, then leave along
            that direction. The same lines where the chords lie along x;
            needed where they do not (a panel turned about an axis normal to
            it, as a variable-sweep wing's outer panel), or the straight legs
            cross the neighbouring strips' rear panels (docs/physics.md
            section 5). The steady and flight lattices; the unsteady
            lattice's rings follow the panels in any case.
    """

    name: str
    sections: tuple[Section, ...]
    chordwise: int
    spanwise: tuple[int, ...] | int
    spacing: tuple[str | float, ...] | str | float = "uniform"
    chordwise_spacing: str | float = "uniform"
    mirror: bool = False
    body: str | None = None
    twist_model: str = "geometric"
    spanwise_layout: str = "intervals"
    component: int | None = None
    layout_scale: tuple[float, float] = (1.0, 1.0)
    wake: bool = True
    trailing_legs: str = "straight"

    def __post_init__(self) -> None:
        secs = tuple(self.sections)
        object.__setattr__(self, "sections", secs)
        if len(secs) < 2:
            raise ConfigError(
                f"surface {self.name!r}: sections has {len(secs)} entries; a surface needs at least 2"
            )
        n_int = len(secs) - 1
        if self.spanwise_layout not in SPANWISE_LAYOUTS:
            raise ConfigError(
                f"surface {self.name!r}: spanwise_layout = {self.spanwise_layout!r} is invalid: "
                f"it must be one of {', '.join(SPANWISE_LAYOUTS)}"
            )
        spac = self.spacing
        spac_t = tuple(spac) if isinstance(spac, tuple | list) else (spac,) * n_int
        if len(spac_t) != n_int:
            raise ConfigError(
                f"surface {self.name!r}: spacing has {len(spac_t)} entries for {n_int} intervals"
            )
        for k, law in enumerate(spac_t):
            try:
                _check_law(law, f"spacing[{k}]")
            except ConfigError as exc:
                raise ConfigError(f"surface {self.name!r}: {exc}") from None
        ls = tuple(self.layout_scale)
        if len(ls) != 2 or not all(isinstance(v, int | float) and math.isfinite(v) and v > 0 for v in ls):
            raise ConfigError(
                f"surface {self.name!r}: layout_scale = {self.layout_scale!r} is invalid: "
                "it must be two finite numbers > 0"
            )
        object.__setattr__(self, "layout_scale", (float(ls[0]), float(ls[1])))
        if ls != (1.0, 1.0) and self.spanwise_layout != "surface":
            raise ConfigError(
                f"surface {self.name!r}: layout_scale = {list(ls)} is invalid here: it measures a "
                'spanwise_layout = "surface"; this surface is laid out per interval'
            )
        span = self.spanwise
        if self.spanwise_layout == "surface":
            self._spanwise_axes()  # sections apart in y-z, before the layout measures them
            if len(set(spac_t)) != 1:
                raise ConfigError(
                    f"surface {self.name!r}: spacing = {spac!r} is invalid: with spanwise_layout = "
                    '"surface" one law runs over the whole surface'
                )
            total = span if isinstance(span, int) else sum(span) if isinstance(span, tuple | list) else span
            if not isinstance(total, int) or isinstance(total, bool) or total < 1:
                raise ConfigError(
                    f"surface {self.name!r}: spanwise = {span!r} is invalid: with spanwise_layout = "
                    '"surface" it is one integer >= 1, the strips of the whole surface'
                )
            layout = _surface_layout(self.name, secs, spac_t[0], total, self.layout_scale)
            if isinstance(span, tuple | list) and tuple(span) != tuple(len(e) - 1 for e, _ in layout):
                raise ConfigError(
                    f"surface {self.name!r}: spanwise = {span!r} is invalid: with spanwise_layout = "
                    f'"surface" it is one integer (the strips of the whole surface), here {total}'
                )
            object.__setattr__(self, "_layout", layout)
            span = tuple(len(e) - 1 for e, _ in layout)
        span_t = (span,) * n_int if isinstance(span, int) else tuple(span)
        if len(span_t) != n_int:
            raise ConfigError(
                f"surface {self.name!r}: spanwise has {len(span_t)} entries for {n_int} intervals"
            )
        for k, n in enumerate(span_t):
            if not isinstance(n, int) or isinstance(n, bool) or n < 1:
                raise ConfigError(
                    f"surface {self.name!r}: spanwise[{k}] = {n!r} is invalid: it must be an integer >= 1"
                )
        c = self.chordwise
        if not isinstance(c, int) or isinstance(c, bool) or c < 1:
            raise ConfigError(
                f"surface {self.name!r}: chordwise = {c!r} is invalid: it must be an integer >= 1"
            )
        try:
            _check_law(self.chordwise_spacing, "chordwise_spacing")
        except ConfigError as exc:
            raise ConfigError(f"surface {self.name!r}: {exc}") from None
        if not isinstance(self.wake, bool):
            raise ConfigError(
                f"surface {self.name!r}: wake = {self.wake!r} is invalid: it must be true or false"
            )
        comp = self.component
        if comp is not None and (not isinstance(comp, int) or isinstance(comp, bool) or comp < 0):
            raise ConfigError(
                f"surface {self.name!r}: component = {comp!r} is invalid: it must be an integer >= 0"
            )
        if self.trailing_legs not in TRAILING_LEGS:
            raise ConfigError(
                f"surface {self.name!r}: trailing_legs = {self.trailing_legs!r} is invalid: "
                f"it must be one of {', '.join(TRAILING_LEGS)}"
            )
        if self.twist_model not in TWIST_MODELS:
            raise ConfigError(
                f"surface {self.name!r}: twist_model = {self.twist_model!r} is invalid: "
                f"it must be one of {', '.join(TWIST_MODELS)}"
            )
        if self.twist_model == "normal":
            for k, sec in enumerate(secs):
                if abs(sec.twist_deg) >= 90.0:
                    raise ConfigError(
                        f"surface {self.name!r}: sections[{k}].twist_deg = {sec.twist_deg!r} is invalid: "
                        'with twist_model = "normal" the twist turns the normals and must lie within '
                        "(-90, 90) deg"
                    )
        object.__setattr__(self, "spanwise", span_t)
        object.__setattr__(self, "spacing", spac_t)
        self._spanwise_axes()  # validates that the sections do not stack in x

    def _spanwise_axes(self) -> list[NDArray[np.float64]]:
        le = np.array([s.le for s in self.sections])
        d = np.diff(le, axis=0)
        d[:, 0] = 0.0  # y-z projection
        norms = np.linalg.norm(d, axis=1)
        for k, nk in enumerate(norms):
            if nk < 1e-12:
                raise ConfigError(
                    f"surface {self.name!r}: sections {k} and {k + 1} have the same y and z "
                    f"(le = {self.sections[k].le} and {self.sections[k + 1].le}); consecutive "
                    "sections must be apart in the y-z plane"
                )
        u = d / norms[:, None]
        axes = []
        for k in range(len(self.sections)):
            if k == 0:
                a = u[0]
            elif k == len(self.sections) - 1:
                a = u[-1]
            else:
                a = u[k - 1] + u[k]
                if np.linalg.norm(a) < 1e-12:
                    a = u[k]
            axes.append(a / np.linalg.norm(a))
        return axes

    @staticmethod
    def _station(le, chord, twist_deg, camber_z, axis, t_chord) -> NDArray[np.float64]:
        """(n_chord + 1, 3) mean-line points of one spanwise station."""
        chord_dir = _rotate(np.array([-1.0, 0.0, 0.0]), axis, math.radians(twist_deg))
        up = np.cross(chord_dir, axis)
        return (
            np.asarray(le)[None, :]
            + chord * t_chord[:, None] * chord_dir[None, :]
            + chord * camber_z[:, None] * up[None, :]
        )

    @staticmethod
    def _stations(le, chord, twist_deg, camber_z, axis, t_chord) -> NDArray[np.float64]:
        """:meth:`_station` for ``m`` stations at once: ``le`` and ``axis``
        (m, 3), ``chord`` and ``twist_deg`` (m,), ``camber_z`` (m, n_chord +
        1); returns (m, n_chord + 1, 3)."""
        angle = np.radians(twist_deg)
        c, s = np.cos(angle)[:, None], np.sin(angle)[:, None]
        v = np.array([-1.0, 0.0, 0.0])
        # Rodrigues: v c + (axis x v) s + axis (axis . v)(1 - c)
        chord_dir = v[None, :] * c + np.cross(axis, v[None, :]) * s + axis * (axis @ v)[:, None] * (1.0 - c)
        up = np.cross(chord_dir, axis)
        return (
            le[:, None, :]
            + (chord[:, None] * t_chord[None, :])[:, :, None] * chord_dir[:, None, :]
            + (chord[:, None] * camber_z)[:, :, None] * up[:, None, :]
        )

    @property
    def n_panels(self) -> int:
        """Panels of the surface, its mirror image included."""
        n = self.chordwise * sum(self.spanwise)  # type: ignore[arg-type]
        return 2 * n if self.mirror else n

    def _interval_points(self, k: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """(edges, collocation points) of interval ``k``'s strips as
        fractions of the interval."""
        layout = self.__dict__.get("_layout")
        if layout is not None:
            return layout[k]
        return span_points(self.spacing[k], self.spanwise[k])  # type: ignore[index]

    def mesh(self) -> list[SurfaceMesh]:
        """The panel grids: the surface, then its mirror image if ``mirror``."""
        nc = self.chordwise
        t_chord, t_bound, t_coll = chord_points(self.chordwise_spacing, nc)
        secs = self.sections
        axes = self._spanwise_axes()
        normal = self.twist_model == "normal"
        geo = 0.0 if normal else 1.0  # the share of the twist and camber in the grid
        flat = np.zeros_like(t_chord)
        cambers = [naca4_mean_line(c.camber, t_chord) if c.camber and not normal else flat for c in secs]
        slopes = [naca4_mean_line_slope(c.camber, t_coll) if c.camber else np.zeros(nc) for c in secs]
        le = [np.asarray(c.le) for c in secs]
        first = self._station(le[0], secs[0].chord, geo * secs[0].twist_deg, cambers[0], axes[0], t_chord)
        columns = [first[None]]
        incidence, span_fraction, strip_claf = [], [], []
        placed = not _equal(self.chordwise_spacing) and not isinstance(self.chordwise_spacing, str)
        for k in range(len(secs) - 1):
            a, b = secs[k], secs[k + 1]
            edges, coll = self._interval_points(k)
            placed = placed or not (_equal(self.spacing[k]) or isinstance(self.spacing[k], str))
            # Stations inside an interval twist about the interval's own axis.
            d = le[k + 1] - le[k]
            d[0] = 0.0
            interval_axis = d / np.linalg.norm(d)
            tk = edges[1:]
            axis = np.where((tk == 1.0)[:, None], axes[k + 1][None, :], interval_axis[None, :])
            columns.append(
                self._stations(
                    (1.0 - tk)[:, None] * le[k] + tk[:, None] * le[k + 1],
                    (1.0 - tk) * a.chord + tk * b.chord,
                    geo * ((1.0 - tk) * a.twist_deg + tk * b.twist_deg),
                    (1.0 - tk)[:, None] * cambers[k] + tk[:, None] * cambers[k + 1],
                    axis,
                    t_chord,
                )
            )
            span_fraction.append((coll - edges[:-1]) / np.diff(edges))
            if a.claf != 1.0 or b.claf != 1.0:
                placed = True
                # lofted with the chords, as the camber is
                ca, cb = (1.0 - coll) * a.chord, coll * b.chord
                strip_claf.append((ca * a.claf + cb * b.claf) / (ca + cb))
            else:
                strip_claf.append(np.ones(coll.size))
            if normal:
                # each strip's chord line where the sections' chords are lofted
                # straight, at its collocation points, and the camber slope
                # lofted with the chord, less its angle
                f = coll[:, None]
                ca, cb = a.chord * (1.0 - f), b.chord * f
                ta, tb = math.radians(a.twist_deg), math.radians(b.twist_deg)
                inc = np.arctan2(ca * math.sin(ta) + cb * math.sin(tb), ca * math.cos(ta) + cb * math.cos(tb))
                sa, sb = slopes[k][None, :], slopes[k + 1][None, :]
                if np.any(strip_claf[-1] != 1.0) and (a.camber or b.camber):
                    # the slopes at each strip's own collocation points (CLAF moves them)
                    tc = np.stack(
                        [chord_points(self.chordwise_spacing, nc, float(c))[2] for c in strip_claf[-1]]
                    )
                    sa = naca4_mean_line_slope(a.camber, tc) if a.camber else np.zeros_like(tc)
                    sb = naca4_mean_line_slope(b.camber, tc) if b.camber else np.zeros_like(tc)
                slope = (ca * sa + cb * sb) / (ca + cb)
                incidence.append(inc - np.arctan(slope))
        grid = np.ascontiguousarray(np.concatenate(columns, axis=0).transpose(1, 0, 2))  # (nc+1, ns+1, 3)
        inc_grid = np.concatenate(incidence, axis=0) if normal else None  # (ns, nc)
        place = None
        if placed:
            d = np.diff(t_chord)
            fs = np.concatenate(span_fraction)
            claf = np.concatenate(strip_claf)
            place = np.empty((fs.size, nc, 3))
            place[:, :, 0] = ((t_bound - t_chord[:-1]) / d)[None, :]
            place[:, :, 1] = ((t_coll - t_chord[:-1]) / d)[None, :]
            for j in np.nonzero(claf != 1.0)[0]:
                coll_j = chord_points(self.chordwise_spacing, nc, float(claf[j]))[2]
                place[j, :, 1] = (coll_j - t_chord[:-1]) / d
            place[:, :, 2] = fs[:, None]
        meshes = [SurfaceMesh(self.name, grid, inc_grid, place)]
        if self.mirror:
            image = grid[:, ::-1, :].copy()
            image[..., 1] *= -1.0
            image_inc = None if inc_grid is None else inc_grid[::-1].copy()
            image_place = None
            if place is not None:
                image_place = place[::-1].copy()
                image_place[:, :, 2] = 1.0 - image_place[:, :, 2]
            meshes.append(
                SurfaceMesh(f"{self.name}:mirror", np.ascontiguousarray(image), image_inc, image_place)
            )
        return meshes
