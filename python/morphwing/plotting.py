"""Figures (matplotlib, headless backend)."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from .errors import InputError

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from .aero.steady import SteadyResult


def plot_spanwise_loading(result: SteadyResult, title: str = "") -> Figure:
    """Spanwise lift loading (cl c, m) and local cl against y (m), per surface
    (per unit span in the y-z plane, on the streamwise chord:
    :class:`~morphwing.aero.SpanwiseLoading`)."""
    s = result.spanwise
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7.5, 6.0), sharex=True, constrained_layout=True)
    names = sorted(set(s.surface), key=s.surface.index)
    for name in names:
        k = np.array([n == name for n in s.surface])
        order = np.argsort(s.point[k, 1])
        y = s.point[k, 1][order]
        ax1.plot(y, (s.cl * s.chord)[k][order], marker=".", label=name)
        ax2.plot(y, s.cl[k][order], marker=".", label=name)
    op = result.operating_point
    ax1.set_ylabel("cl c (m), per y-z span")
    ax2.set_ylabel("local cl, streamwise chord (-)")
    ax2.set_xlabel("y, body axes (m)")
    ax1.set_title(
        f"{title}  CL = {result.CL:.4f}, CD_i = {result.CD_i:.5f}  "
        f"(V = {op.speed:g} m/s, alpha = {op.alpha_deg:g} deg)"
    )
    ax1.legend(fontsize="small")
    for ax in (ax1, ax2):
        ax.grid(True, alpha=0.3)
    return fig


def plot_aircraft(aircraft, q=None, title: str | None = None) -> Figure:
    """The aircraft in 3D at joint coordinates ``q`` (default ``q0``): panels
    coloured by body, joint axes (dashed), body CMs (dots). Drawn with z up
    (the body frame's -z) so that the picture reads like a photograph."""
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    fig = plt.figure(figsize=(8.0, 6.0), constrained_layout=True)
    ax = fig.add_subplot(projection="3d")
    corners = aircraft.panel_corners(q)
    quads = corners[:, [0, 1, 3, 2], :] * np.array([1.0, 1.0, -1.0])
    body_names = aircraft.body_order if aircraft.bodies else ("aircraft",)
    colours = plt.get_cmap("tab10")
    panel_body = []
    for s in aircraft.surfaces:
        name = s.body or body_names[0]
        panel_body.extend([body_names.index(name)] * s.n_panels)
    panel_body = np.asarray(panel_body)
    for k in np.unique(panel_body):  # one collection per body sorts depth better
        ax.add_collection3d(
            Poly3DCollection(
                quads[panel_body == k], facecolor=colours(k % 10), edgecolor="k", linewidths=0.2, alpha=0.8
            )
        )
    if aircraft.bodies:
        model = aircraft.compile()
        qv = aircraft.q0 if q is None else np.asarray(q, dtype=float)
        rot, trans = model.body_poses(qv)
        by_name = {b.name: b for b in aircraft.bodies}
        for k, name in enumerate(body_names):
            b = by_name[name]
            el = b.mass_elements()
            if len(el) and el[:, 0].sum() > 0:
                cm0 = (el[:, 0, None] * el[:, 1:]).sum(axis=0) / el[:, 0].sum()
                cm = rot[k] @ cm0 + trans[k]
                ax.scatter(cm[0], cm[1], -cm[2], color=colours(k % 10), s=30, depthshade=False)
            if b.joint is not None:
                p = by_name[b.parent] if b.parent else None
                kp = body_names.index(p.name) if p is not None else 0
                s_dir = rot[kp] @ (np.asarray(b.joint.axis) / np.linalg.norm(b.joint.axis))
                o = rot[kp] @ np.asarray(b.joint.origin) + trans[kp]
                seg = np.array([o - 0.15 * s_dir, o + 0.15 * s_dir]) * np.array([1.0, 1.0, -1.0])
                ax.plot(seg[:, 0], seg[:, 1], seg[:, 2], "--", color="k", lw=1.2)
    pts = quads.reshape(-1, 3)
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    mid, half = (lo + hi) / 2, (hi - lo).max() / 2
    ax.set_xlim(mid[0] - half, mid[0] + half)
    ax.set_ylim(mid[1] - half, mid[1] + half)
    ax.set_zlim(mid[2] - half, mid[2] + half)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("x, forward (m)")
    ax.set_ylabel("y, right (m)")
    ax.set_zlabel("-z, up (m)")
    ax.view_init(elev=22, azim=-40)  # from ahead, left and above
    handles = [
        plt.Line2D([], [], marker="s", ls="", color=colours(k % 10), label=n)
        for k, n in enumerate(body_names)
    ]
    ax.legend(handles=handles, fontsize="small", loc="upper left", bbox_to_anchor=(0.0, 1.0))
    ax.set_title(title or aircraft.name)
    return fig


def plot_wake(snapshot, title: str | None = None, extent: float | None = None) -> Figure:
    """The lattice and its shed wake at one instant (a
    :class:`~morphwing.aero.unsteady.WakeSnapshot`) in 3D, earth axes drawn
    with z up: the panels grey, the wake rings coloured by their
    circulation (m^2/s). ``extent`` (m): draw only the wake rings whose
    nodes all lie within that distance of the lattice's centre (a flight's
    near wake; default the whole wake)."""
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    if extent is not None and not (math.isfinite(extent) and extent > 0.0):
        raise InputError(f"extent = {extent!r} is invalid: it must be a distance > 0 m")
    up = np.array([1.0, 1.0, -1.0])
    fig = plt.figure(figsize=(9.0, 6.0))
    fig.subplots_adjust(left=0.0, right=1.0, bottom=0.1, top=0.95)
    ax = fig.add_subplot(projection="3d")
    quads = snapshot.panel_corners[:, [0, 1, 3, 2], :] * up
    ax.add_collection3d(Poly3DCollection(quads, facecolor="0.75", edgecolor="0.3", linewidths=0.2))
    pts = [quads.reshape(-1, 3)]
    g = snapshot.wake_gamma
    if g.size and extent is not None:
        centre = snapshot.panel_corners.reshape(-1, 3).mean(axis=0)
        far = np.linalg.norm(snapshot.wake_nodes - centre, axis=-1).max(axis=(1, 2))  # per node row
        rows = int(np.argmax(far > extent)) if np.any(far > extent) else len(far)
        g = g[: max(rows - 1, 0)]
    if g.size:
        nd = snapshot.wake_nodes[: g.shape[0] + 1] * up
        wq = np.stack([nd[:-1, :, 0], nd[:-1, :, 1], nd[1:, :, 1], nd[1:, :, 0]], axis=2).reshape(-1, 4, 3)
        lim = float(np.abs(g).max()) or 1.0
        cmap = plt.get_cmap("coolwarm")
        norm = plt.Normalize(-lim, lim)
        ax.add_collection3d(
            Poly3DCollection(
                wq, facecolor=cmap(norm(g.reshape(-1))), edgecolor="0.4", linewidths=0.1, alpha=0.85
            )
        )
        sm = plt.cm.ScalarMappable(norm=norm, cmap=cmap)
        fig.colorbar(
            sm, ax=ax, orientation="horizontal", shrink=0.5, pad=0.02, label="wake ring circulation, m^2/s"
        )
        pts.append(wq.reshape(-1, 3))
    allp = np.concatenate(pts)
    lo, hi = allp.min(axis=0), allp.max(axis=0)
    mid, half = (lo + hi) / 2, (hi - lo) / 2
    ax.set_xlim(mid[0] - half[0], mid[0] + half[0])
    ax.set_ylim(mid[1] - half[1], mid[1] + half[1])
    ax.set_zlim(mid[2] - max(half[2], 0.05 * half.max()), mid[2] + max(half[2], 0.05 * half.max()))
    ax.set_box_aspect(tuple(np.maximum(2 * half, 0.15 * (2 * half).max())), zoom=1.2)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("-z, up (m)")
    ax.view_init(elev=28, azim=-125)  # from behind, left and above
    ax.set_title(title or f"lattice and wake at t = {snapshot.time:g} s")
    return fig


def _deg(x):
    return np.degrees(x)


# --- time histories -------------------------------------------------------
#
# Drawn for speed as well as for reading: fixed margins (no layout engine,
# which measured most of a figure's time), legends at a fixed place, y
# limits set from the data with a floor so that round-off is not magnified,
# and the zoomed views drawn by re-limiting a figure already built.

_MARGINS = {"left": 0.85, "right": 0.2, "bottom": 0.55, "top": 0.75}  # inches


def _figure(
    rows: int,
    cols: int,
    width: float,
    row_height: float,
    *,
    sharex: bool = True,
    right: float | None = None,
    top: float | None = None,
):
    """A grid of axes with fixed margins (inches; ``right`` wider for legends
    beside the axes, ``top`` taller for a legend above them)."""
    right = _MARGINS["right"] if right is None else right
    top = _MARGINS["top"] if top is None else top
    height = rows * row_height + _MARGINS["bottom"] + top
    fig, axes = plt.subplots(rows, cols, figsize=(width, height), sharex=sharex, squeeze=False)
    fig.subplots_adjust(
        left=_MARGINS["left"] / width,
        right=1.0 - right / width,
        bottom=_MARGINS["bottom"] / height,
        top=1.0 - top / height,
        hspace=0.32,
        wspace=0.22 if cols > 1 else 0.0,
    )
    return fig, axes


_LEGEND_RIGHT = 1.75  # inches beside single-column time histories, for their legends


def _legend_beside(ax, **kw) -> None:
    """The axes' legend to the right of it, outside the data."""
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0, **kw)


def _legend_above(fig, ax, ncol: int) -> None:
    """The legend of ``ax``'s labelled lines in the figure's top margin,
    above every axes (for a grid whose cells share it)."""
    top = fig.subplotpars.top
    fig.legend(
        *ax.get_legend_handles_labels(),
        loc="lower center",
        bbox_to_anchor=(0.5, top + 0.27 / fig.get_figheight()),  # above the axes titles
        ncol=ncol,
        fontsize=7,
        frameon=False,
    )


def joint_styles(names) -> list[dict]:
    """Line styles per joint: one colour per joint pair (``left_X`` and
    ``right_X`` share it), the left joint a wide pale solid line, the right
    one a narrow dashed line on top, so that identical left and right curves
    both stay visible."""
    bases: list[str] = []
    styles = []
    for name in names:
        side, _, rest = name.partition("_")
        base = rest if side in ("left", "right") and rest else name
        if base not in bases:
            bases.append(base)
        color = f"C{bases.index(base) % 10}"
        if side == "left" and rest:
            styles.append({"color": color, "lw": 2.4, "alpha": 0.45, "ls": "-"})
        elif side == "right" and rest:
            styles.append({"color": color, "lw": 1.1, "ls": (0, (4, 2))})
        else:
            styles.append({"color": color, "lw": 1.3, "ls": "-"})
    return styles


def command_events(result, tol: float = 1e-12) -> list[float]:
    """The times at which the joint commands start to change, read from the
    recorded commands: the first recorded time with a new command (for a
    ramp, one output interval after its start), and the start of the run if
    the prescribed joints begin away from their commands (a load-driven
    joint starts off its command by its static error under load)."""
    qc = np.asarray(result.q_command)
    t = np.asarray(result.time)
    if len(t) == 0 or qc.ndim != 2 or qc.shape[1] == 0:
        return []
    events = []
    drives = result.attrs.get("drives") or {}
    prescribed = np.array([name not in drives for name in result.joint_names], dtype=bool)
    away = np.abs(qc[0] - np.asarray(result.q)[0]) > tol * (1.0 + np.abs(qc[0]))
    if np.any(away & prescribed):
        events.append(float(t[0]))
    if len(t) > 1:
        changing = np.any(np.abs(np.diff(qc, axis=0)) > tol * (1.0 + np.abs(qc[:-1])), axis=1)
        starts = np.flatnonzero(changing & ~np.concatenate([[False], changing[:-1]]))
        events += [float(t[i + 1]) for i in starts]
    return events


#: At most this many zoomed views per figure (the first command events).
MAX_ZOOMS = 6


def zoom_windows(result, settle: float = 0.01, before: float = 0.2) -> list[tuple[float, float]]:
    """A time window per command event (:func:`command_events`; events less
    than 1.5 s apart share one), for the first :data:`MAX_ZOOMS`: from
    ``before`` s ahead of the event to 0.5 s after the joints settle (every
    |qdot_j| below ``settle`` of its peak until the next event), at least
    1.5 s, rounded up to 0.1 s, and ending ``before`` s ahead of the next
    event (where its own window starts) or at the end of the run."""
    t = np.asarray(result.time)
    qd = np.abs(np.asarray(result.qdot))
    events: list[float] = []
    for te in command_events(result):
        if not events or te - events[-1] >= 1.5:
            events.append(te)
    out = []
    for k, te in enumerate(events[:MAX_ZOOMS]):
        last_event = k + 1 == len(events)
        stop = float(t[-1]) if last_event else events[k + 1]
        w = (t >= te) & (t < stop)
        if not w.any():
            continue
        peak = qd[w].max(axis=0)
        moving = np.any(qd[w] > settle * np.where(peak > 0, peak, np.inf), axis=1)
        last = float(t[w][np.flatnonzero(moving)[-1]]) if moving.any() else te
        t1 = math.ceil(10.0 * max(last + 0.5, te + 1.5)) / 10.0
        t1 = min(t1, float(t[-1]) if last_event else stop - before)
        out.append((max(float(t[0]), te - before), t1))
    return out


def _phases_shaded(result) -> list[tuple[str, float, float]]:
    """The declared phases that are shaded: all of them, but the first
    where there are several and it starts the run (the trimmed flight
    before any command)."""
    phases = [(str(p[0]), float(p[1]), float(p[2])) for p in result.attrs.get("phases", []) or [] if p]
    if len(phases) > 1 and phases[0][1] <= float(result.time[0]):
        phases = phases[1:]
    return phases


def _shade_phases(ax, result) -> None:
    """Light bands over the shaded phases, alternately darker and lighter."""
    for k, (_, t0, t1) in enumerate(_phases_shaded(result)):
        ax.axvspan(t0, t1, color="0.45" if k % 2 == 0 else "0.75", alpha=0.12, lw=0, zorder=0)


def _set_limits(fig, t0: float, t1: float) -> None:
    """x limits [t0, t1] on every axes of a time-history figure and y limits
    from the lines' data inside them, padded 5 %, spanning at least the
    axes' ``morphwing_min_span`` (so that a constant or round-off-sized
    signal is drawn flat, not magnified)."""
    for ax in fig.axes:
        lo, hi = np.inf, -np.inf
        for line in ax.get_lines():
            x, y = line.get_data()
            x = np.asarray(x, dtype=float)
            y = np.asarray(y, dtype=float)
            if x.size == 0:
                continue
            k = (x >= t0) & (x <= t1) & np.isfinite(y)
            if k.any():
                lo, hi = min(lo, float(y[k].min())), max(hi, float(y[k].max()))
        ax.set_xlim(t0, t1)
        if not np.isfinite(lo):
            continue
        span = max(hi - lo, getattr(ax, "morphwing_min_span", 0.0), 1e-300)
        mid = 0.5 * (lo + hi)
        ax.set_ylim(mid - 0.55 * span, mid + 0.55 * span)


def _phases_line(phases, t0: float, t1: float) -> str:
    """The line under a figure's title naming the shaded phases in view."""
    shown = [(n, max(a, t0), min(b, t1)) for n, a, b in phases if b > t0 and a < t1]
    if not shown:
        return ""
    return "shaded (darker, lighter alternately): " + ", ".join(f"{n} {a:g}-{b:g} s" for n, a, b in shown)


def _zoom_to(fig, t0: float, t1: float) -> None:
    """The figure limited to [t0, t1], its titles saying so."""
    _set_limits(fig, t0, t1)
    fig._suptitle.set_text(f"{getattr(fig, 'morphwing_title', '')} ({t0:g}-{t1:g} s)")
    line = getattr(fig, "morphwing_phases", None)
    if line is not None:
        line[0].set_text(_phases_line(line[1], t0, t1))


def _finish(fig, axes, result, title: str, min_spans=None) -> None:
    for k, ax in enumerate(np.ravel(axes)):
        if not ax.get_visible():
            continue
        ax.grid(alpha=0.3)
        ax.morphwing_min_span = min_spans[k] if isinstance(min_spans, list | tuple) else (min_spans or 0.0)
        _shade_phases(ax, result)
    for ax in np.atleast_2d(axes)[-1]:
        ax.set_xlabel("time, s")
    title = title.removeprefix(": ")  # a run without a named maneuver
    fig.suptitle(title, fontsize=11, y=1.0 - 0.12 * _MARGINS["top"] / fig.get_figheight(), va="top")
    fig.morphwing_title = title
    phases = _phases_shaded(result)
    if phases:
        top = 1.0 - 0.5 * _MARGINS["top"] / fig.get_figheight()
        text = fig.text(0.5, top, "", ha="center", va="top", fontsize=7.5, color="0.3")
        text.set_text(_phases_line(phases, float(result.time[0]), float(result.time[-1])))
        fig.morphwing_phases = (text, phases)
    _set_limits(fig, float(result.time[0]), float(result.time[-1]))


def _span_floor(arrays, rel: float = 1e-3, floor: float = 1e-9) -> float:
    peak = max((float(np.nanmax(np.abs(a))) for a in arrays if np.size(a)), default=0.0)
    return max(rel * peak, floor)


def plot_joint_angles(result) -> Figure:
    """Joint angles (deg) and their commands against time (the paper's
    Figs. 3, 13): one colour per joint pair, left solid and wide, right
    dashed on top, the commands dotted; prismatic joints' extensions (m) on
    axes of their own."""
    types = result.joint_types
    groups = [
        (kind, [k for k, t in enumerate(types) if t == kind], scale, label, floor)
        for kind, scale, label, floor in (
            ("revolute", 180.0 / np.pi, "joint angle, deg (dotted: command)", 0.5),
            ("prismatic", 1.0, "joint displacement, m (dotted: command)", 0.005),
        )
    ]
    groups = [g for g in groups if g[1]] or groups[:1]
    fig, axes = _figure(len(groups), 1, 10.0, 3.6 if len(groups) == 1 else 2.8, right=_LEGEND_RIGHT)
    styles = joint_styles(result.joint_names)
    for ax, (_, joints, scale, label, _) in zip(axes[:, 0], groups, strict=True):
        for k in joints:
            st = styles[k]
            ax.plot(result.time, scale * result.q[:, k], label=result.joint_names[k], **st)
            ax.plot(result.time, scale * result.q_command[:, k], ls=":", color=st["color"], lw=0.9)
        ax.set_ylabel(label)
        if joints:
            _legend_beside(ax)
    floors = [g[4] for g in groups]
    what = "joint angles" if groups[0][0] == "revolute" and len(groups) == 1 else "joint coordinates"
    _finish(fig, axes, result, f"{result.attrs.get('maneuver', '')}: {what}", floors)
    return fig


def plot_state(result) -> Figure:
    """Pitch rate, altitude, airspeed, angle of attack, pitch and roll
    angles against time (the paper's Figs. 5, 15); the y scales span at
    least 0.5 deg/s, 1 m, 0.5 m/s, 0.2 deg, 0.5 deg and 0.2 deg, so that a
    signal at round-off level (the sideslip of a symmetric maneuver) is drawn
    flat."""
    fig, axes = _figure(3, 2, 10.0, 2.2)
    panels = [
        (_deg(result.omega_body), ("p", "q", "r"), "body rates, deg/s", 0.5),
        (result.altitude, None, "altitude, m", 1.0),
        (result.airspeed, None, "airspeed, m/s", 0.5),
        (_deg(result.alpha), None, "angle of attack, deg", 0.2),
        (_deg(result.euler_angles[:, :2]), ("roll", "pitch"), "attitude, deg", 0.5),
        (_deg(result.beta), None, "sideslip, deg", 0.2),
    ]
    for ax, (y, labels, ylabel, _) in zip(axes.ravel(), panels, strict=True):
        if labels is None:
            ax.plot(result.time, y, lw=1.2)
        else:
            for i, lab in enumerate(labels):
                ax.plot(result.time, y[:, i], lw=1.2, label=lab)
            ax.legend(fontsize=7, loc="upper right")
        ax.set_ylabel(ylabel)
    _finish(fig, axes, result, f"{result.attrs.get('maneuver', '')}: aircraft state", [p[3] for p in panels])
    return fig


def plot_morphing_moments(result, t_range: tuple[float, float] | None = None) -> Figure:
    """Aerodynamic pitching moment (change from its initial value) against
    the morphing moments M1..M4 (pitch components, N m; the paper's Figs.
    6, 7), and the morphing forces F1..F4 (x and z)."""
    t = result.time
    fig, axes = _figure(2, 1, 10.0, 2.8, right=_LEGEND_RIGHT)
    ax1, ax2 = axes[:, 0]
    aero = result.aero_moment_body[:, 1] - result.aero_moment_body[0, 1]
    ax1.plot(t, aero, color="k", lw=1.6, label="aerodynamic\n(change from trim)")
    moments = [getattr(result, f"morphing_moment_m{i}")[:, 1] for i in range(1, 5)]
    for i, m in enumerate(moments, start=1):
        ax1.plot(t, m, lw=1.1, label=f"M{i}")
    ax1.set_ylabel("pitching moment about O, N m")
    _legend_beside(ax1)
    forces = []
    for i in range(1, 5):
        f = getattr(result, f"morphing_force_f{i}")
        forces += [f[:, 0], f[:, 2]]
        ax2.plot(t, f[:, 0], color=f"C{i}", lw=1.1, label=f"F{i} x")
        ax2.plot(t, f[:, 2], color=f"C{i}", lw=1.1, ls="--", label=f"F{i} z")
    ax2.set_ylabel("morphing force, N (body axes)")
    _legend_beside(ax2, ncol=2)
    spans = [_span_floor([aero, *moments]), _span_floor(forces)]
    _finish(fig, axes, result, f"{result.attrs.get('maneuver', '')}: morphing moments and forces", spans)
    if t_range is not None:
        _zoom_to(fig, *t_range)
    return fig


def plot_trajectory(result, aircraft=None, snapshots: int = 7) -> Figure:
    """3D flight path (north, east, altitude) with aircraft snapshots drawn
    at their attitude and shape (the paper's Figs. 4, 14). The axes are
    scaled separately (altitude changes are small beside the distance flown)
    and each snapshot is drawn undistorted at a readable size, not to the
    trajectory's scale."""
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    from .flight.model import quaternion_to_matrix

    fig = plt.figure(figsize=(10.0, 6.5))
    ax = fig.add_axes((0.0, 0.0, 1.0, 0.93), projection="3d")
    p = result.position_ned
    north, east, up = p[:, 0], p[:, 1], -p[:, 2]
    rn = max(float(np.ptp(north)), 1.0)
    half_e = max(0.5 * float(np.ptp(east)), 0.1 * rn)
    mid_e = 0.5 * (east.max() + east.min())
    half_u = max(0.5 * float(np.ptp(up)), 1.0) * 1.3
    mid_u = 0.5 * (up.max() + up.min())
    box = (1.0, 0.45, 0.35)
    limits = [
        (north.min() - 0.05 * rn, north.max() + 0.05 * rn),
        (mid_e - half_e, mid_e + half_e),
        (mid_u - half_u, mid_u + half_u),
    ]
    ax.plot(north, east, up, color="C0", lw=1.2)
    if aircraft is not None and aircraft.bodies and snapshots > 0:
        per_box = np.array([(hi - lo) / b for (lo, hi), b in zip(limits, box, strict=True)])
        size = 0.06 / aircraft.reference.span  # a span is 6 % of the box's length
        ks = np.linspace(0, len(result) - 1, snapshots).round().astype(int)
        phases = [pp for pp in result.attrs.get("phases", []) or [] if pp and pp[0] != "trimmed"]
        if phases:  # one snapshot inside the first morphing phase
            t_m = float(phases[0][1]) + 0.5
            ks = np.unique(np.append(ks, int(np.argmin(np.abs(result.time - t_m)))))
        flip = np.array([1.0, 1.0, -1.0])  # NED down -> altitude up
        for k in ks:
            corners = aircraft.panel_corners(result.q[k])[:, [0, 1, 3, 2], :]  # le_a, le_b, te_b, te_a
            ned = corners @ quaternion_to_matrix(result.attitude[k]).T
            origin = np.array([north[k], east[k], up[k]])
            polys = origin + size * (ned * flip) * per_box
            ax.add_collection3d(Poly3DCollection(polys, facecolor="0.6", edgecolor="0.2", linewidths=0.2))
    ax.set_xlim(*limits[0])
    ax.set_ylim(*limits[1])
    ax.set_zlim(*limits[2])
    ax.set_box_aspect(box)
    ax.set_xlabel("north, m")
    ax.set_ylabel("east, m")
    ax.set_zlabel("altitude, m")
    ax.set_title(
        f"{result.attrs.get('maneuver', '')}: trajectory (axes scaled apart; aircraft enlarged, not to scale)"
    )
    return fig


EXACT_LABELS = {
    "cm": "cm (Q_CM)",
    "rotation": "rotation",
    "coriolis": "coriolis",
    "morph_accel": "morph accel",
    "morph_hessian": "morph hessian",
    "aero": "aero",
    "gravity": "gravity",
}
PAPER_LABELS = {
    "cm": "Q_CM",
    "paper_panel": "Q_Panel",
    "paper_panel_rate": "Q_Panel-Rate",
    "paper_mixed": "Q_Mixed",
    "aero": "aero",
    "gravity": "gravity",
}


def _mirror_pairs(result, names: list[str], rtol: float = 1e-10) -> dict[int, int]:
    """Right joints whose every named history equals their left twin's to
    ``rtol`` of the largest of them: {right index: left index} (drawn once,
    titled for both)."""
    idx = {n: k for k, n in enumerate(result.joint_names)}
    pairs = {}
    for n, k in idx.items():
        kl = idx.get(f"left_{n[6:]}") if n.startswith("right_") else None
        if kl is None:
            continue
        scale = max(float(np.abs(result.data[name][:, [kl, k]]).max()) for name in names)
        if all(
            np.abs(result.data[name][:, kl] - result.data[name][:, k]).max() <= rtol * scale for name in names
        ):
            pairs[k] = kl
    return pairs


def _joint_grid(result, names: list[str], row_height: float = 2.3):
    """Axes for the joints: a right joint identical to its left twin shares
    its axes (those come first, two per row), then each left joint beside
    its right twin, then the rest; unused cells hidden. Returns (fig, axes,
    [(ax, joint index, title)])."""
    n = len(result.joint_names)
    twins = _mirror_pairs(result, names)
    shown = [k for k in range(n) if k not in twins]
    titles = {
        k: result.joint_names[k]
        + "".join(f" = {result.joint_names[r]} (identical)" for r, kl in twins.items() if kl == k)
        for k in shown
    }
    names = result.joint_names
    cols = 2 if len(shown) > 1 else 1
    # Joints drawn for both sides first (in pairs of cells), then each left
    # joint beside its right twin, then the rest.
    merged = [k for k in shown if any(kl == k for kl in twins.values())]
    order = merged + ([-1] if len(merged) % 2 and cols == 2 else [])
    placed = set(merged)
    for k in shown:
        if k in placed or not names[k].startswith("left_"):
            continue
        twin = names.index(f"right_{names[k][5:]}") if f"right_{names[k][5:]}" in names else None
        order += [k, twin if twin is not None and twin in shown else -1] if cols == 2 else [k]
        placed.update({k, twin})
    order += [k for k in shown if k not in placed]
    rows = (len(order) + cols - 1) // cols
    fig, axes = _figure(rows, cols, 11.0, row_height, top=1.15)
    cells = []
    for i, ax in enumerate(axes.ravel()):
        k = order[i] if i < len(order) else -1
        if k < 0:
            ax.set_visible(False)
            continue
        cells.append((ax, k, titles[k]))
    for c in range(cols):  # x tick labels on each column's lowest drawn axes
        visible = [r for r in range(rows) if axes[r, c].get_visible()]
        if visible and visible[-1] < rows - 1:
            axes[visible[-1], c].xaxis.set_tick_params(labelbottom=True)
            axes[visible[-1], c].set_xlabel("time, s")
    return fig, axes, cells


def plot_joint_moments(result, view: str = "exact", t_range: tuple[float, float] | None = None) -> Figure:
    """Per joint, the actuator moment split by term (the paper's Figs. 8, 16,
    17): ``view="exact"`` shows the exact terms that sum to Q_j;
    ``view="paper"`` the paper's Eqs. 27-30 beside the exact total. A right
    joint whose history equals its left twin's is drawn once."""
    t = result.time
    labels = EXACT_LABELS if view == "exact" else PAPER_LABELS
    what = "exact terms" if view == "exact" else "the paper's Eqs. 27-30"
    keys = ["joint_moment"] + (["joint_moment_paper"] if view == "paper" else [])
    keys += [f"joint_moment_{term}" for term in labels]
    fig, axes, cells = _joint_grid(result, keys)
    floor = _span_floor([result.data[key] for key in keys])
    for ax, j, title in cells:
        ax.plot(t, result.joint_moment[:, j], color="k", lw=1.8, label="total (exact)")
        if view == "paper":
            ax.plot(t, result.joint_moment_paper[:, j], color="0.5", lw=1.2, ls="--", label="paper total")
        for term, lab in labels.items():
            ax.plot(t, result.data[f"joint_moment_{term}"][:, j], lw=1.0, label=lab)
        ax.set_title(title, fontsize=9)
        ax.set_ylabel(result.unit("joint_moment", result.joint_names[j]))
    _legend_above(fig, cells[0][0], ncol=9)
    loads = "joint moments" if "prismatic" not in result.joint_types else "joint loads (moments, forces)"
    _finish(fig, axes, result, f"{result.attrs.get('maneuver', '')}: {loads}, {what}", floor)
    if t_range is not None:
        _zoom_to(fig, *t_range)
    return fig


def plot_joint_power(result, t_range: tuple[float, float] | None = None) -> Figure:
    """Per joint, the actuator power Q_j qdot_j (W; Eq. 35; the paper's
    Figs. 9, 10; > 0 drawn by the actuator, < 0 returned to it) and the
    energy drawn and returned (J, both positive). One colour per joint pair,
    left wide and pale, right dashed; in the energy panel the drawn energy
    in the joints' styles, the returned energy dotted."""
    t = result.time
    fig, axes = _figure(2, 1, 10.0, 2.8, right=_LEGEND_RIGHT)
    ax1, ax2 = axes[:, 0]
    styles = joint_styles(result.joint_names)
    for j, (name, st) in enumerate(zip(result.joint_names, styles, strict=True)):
        ax1.plot(t, result.joint_power[:, j], label=name, **st)
        ax2.plot(t, result.joint_energy_drawn[:, j], **st)
        ax2.plot(t, result.joint_energy_returned[:, j], color=st["color"], lw=1.0, ls=":")
    ax1.set_ylabel("actuator power, W")
    _legend_beside(ax1)
    ax2.set_ylabel("energy, J")
    ax2.plot([], [], color="0.3", lw=1.4, label="drawn")
    ax2.plot([], [], color="0.3", lw=1.0, ls=":", label="returned")
    _legend_beside(ax2)
    floors = [
        _span_floor([result.joint_power], floor=1e-3),
        _span_floor([result.joint_energy_drawn, result.joint_energy_returned], floor=1e-3),
    ]
    _finish(fig, axes, result, f"{result.attrs.get('maneuver', '')}: actuator power and energy", floors)
    if t_range is not None:
        _zoom_to(fig, *t_range)
    return fig


def plot_drives(result, t_range: tuple[float, float] | None = None) -> Figure:
    """The load-driven joints (``result.attrs["drives"]``): a servo's
    tracking error q - q_command, its torque at the joint against its torque
    limit (dotted) with the saturated records marked, and its motor's
    electrical power; a spring's moment, the structural load (its
    deflection is in the joint angles' figure). One colour per joint pair,
    left wide and pale, right dashed; a panel only where some joint has
    it."""
    t = result.time
    drives = result.attrs.get("drives", {}) or {}
    names = list(result.joint_names)
    styles = joint_styles(names)
    servos = [names.index(n) for n, kind in drives.items() if kind == "servo" and n in names]
    springs = [names.index(n) for n, kind in drives.items() if kind == "spring" and n in names]
    limits = result.attrs.get("servo_torque_max", {}) or {}
    power = result.data.get("joint_electrical_power")
    motors = [j for j in servos if power is not None and np.isfinite(power[:, j]).all()]
    which = (("error", servos), ("torque", servos), ("power", motors), ("spring", springs))
    panels = [panel for panel, joints in which if joints]
    if not panels:
        raise InputError("result: it has no load-driven joint (servo, spring) to draw")
    fig, axes = _figure(len(panels), 1, 10.0, 2.5, right=_LEGEND_RIGHT)
    floors = []
    for ax, panel in zip(axes[:, 0], panels, strict=True):
        if panel == "error":
            for j in servos:
                revolute = result.joint_types[j] == "revolute"
                err = result.q[:, j] - result.q_command[:, j]  # deg for a revolute joint, m for a prismatic
                ax.plot(t, _deg(err) if revolute else err, label=names[j], **styles[j])
            kinds = {result.joint_types[j] for j in servos}
            unit = "deg | m" if len(kinds) > 1 else ("m" if kinds == {"prismatic"} else "deg")
            ax.set_ylabel(f"tracking error q - q_c\n{unit}")
            floors.append(0.01)
        elif panel == "torque":
            for j in servos:
                tau = result.joint_drive_torque[:, j]
                ax.plot(t, tau, label=names[j], **styles[j])
                sat = result.joint_saturated[:, j] > 0.5
                if sat.any():  # the saturated records, drawn over the line
                    ax.plot(t[sat], tau[sat], ls="none", marker="o", ms=3.5, mfc="none", mew=0.9,
                            color=styles[j]["color"], zorder=3)  # fmt: skip
                limit = limits.get(names[j])
                if limit is not None:
                    for sign in (1.0, -1.0):
                        ax.axhline(sign * limit, color=styles[j]["color"], lw=0.8, ls=":")
            ax.set_ylabel("servo torque at the joint\n" + result.unit("joint_moment", names[servos[0]]))
            ax.plot([], [], ls="none", marker="o", ms=3.5, mfc="none", color="0.3", label="saturated")
            ax.plot([], [], color="0.3", lw=0.8, ls=":", label="torque limit")
            floors.append(_span_floor([result.joint_drive_torque[:, servos]], floor=1e-3))
        elif panel == "power":
            for j in motors:
                ax.plot(t, power[:, j], label=names[j], **styles[j])  # type: ignore[index]
            ax.set_ylabel("electrical power, W")
            floors.append(_span_floor([power[:, motors]], floor=1e-3))  # type: ignore[index]
        else:
            for j in springs:
                ax.plot(t, result.joint_drive_torque[:, j], label=names[j], **styles[j])
            ax.set_ylabel("spring moment (structural)\n" + result.unit("joint_moment", names[springs[0]]))
            floors.append(_span_floor([result.joint_drive_torque[:, springs]], floor=1e-3))
        _legend_beside(ax)
    _finish(fig, axes, result, f"{result.attrs.get('maneuver', '')}: load-driven joints", floors)
    if t_range is not None:
        _zoom_to(fig, *t_range)
    return fig


def plot_servo_sizing(sizing, title: str = "") -> Figure:
    """:meth:`morphwing.ServoSizing.plot`: per joint sized, its peak
    tracking error (deg for a revolute joint, m for a prismatic one) against
    its torque limit over the flights tried, on a log axis; a failed flight
    marked at the top; the error asked for dashed (on a revolute joint's
    scale where any is sized), each joint's limit found dotted."""
    from .sizing import UNLIMITED

    types = sizing.joint_types or {}
    base = sizing.base_torque_max or {}
    fig, axes = _figure(1, 1, 8.0, 3.8, right=_LEGEND_RIGHT)
    ax = axes[0, 0]
    styles = joint_styles(sizing.joints)
    tries = [(sc, e) for sc, e in sizing.tries if sc < UNLIMITED]  # the unlimited flight: the floor line

    def scale_of(j):
        return 1.0 if types.get(j) == "prismatic" else 180.0 / math.pi

    errors = [e[j] * scale_of(j) for _, e in tries if e is not None for j in sizing.joints]
    top = max(errors, default=1.0)
    for j, st in zip(sizing.joints, styles, strict=True):
        f = scale_of(j)
        pts = sorted((sc * base.get(j, 1.0), e[j] * f) for sc, e in tries if e is not None)
        if pts:
            x, y = zip(*pts, strict=True)
            ax.plot(x, y, marker="o", ms=4, label=j, **st)
        failed = [sc * base.get(j, 1.0) for sc, e in tries if e is None]
        if failed:
            ax.plot(failed, [1.05 * top] * len(failed), ls="none", marker="x", color=st["color"])
        ax.axvline(sizing.torque_max[j], color=st["color"], lw=0.9, ls=":")
        ax.axhline(sizing.unlimited_error[j] * f, color=st["color"], lw=0.6, ls="-.", alpha=0.6)
    kinds = {"m" if types.get(j) == "prismatic" else "deg" for j in sizing.joints}
    unit = "deg | m" if len(kinds) > 1 else kinds.pop()
    asked = sizing.max_error * (180.0 / math.pi if "deg" in unit else 1.0)
    ax.axhline(asked, color="k", lw=1.0, ls="--", label="error asked for")
    ax.plot([], [], color="0.3", lw=0.9, ls=":", label="limit found")
    ax.plot([], [], color="0.3", lw=0.6, ls="-.", label="no torque limit")
    if any(e is None for _, e in tries):
        ax.plot([], [], ls="none", marker="x", color="0.3", label="flight failed")
    ax.set_xscale("log")
    ax.xaxis.set_major_formatter(matplotlib.ticker.ScalarFormatter())
    ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    ax.set_xlabel("torque limit, " + ("N m" if unit == "deg" else "N" if unit == "m" else "N m | N"))
    against = "q_command" if sizing.reference == "command" else "q (no torque limit)"
    ax.set_ylabel(f"peak |q - {against}|, {unit}")
    ax.grid(alpha=0.3, which="both")
    _legend_beside(ax)
    fig.suptitle(title or f"servo sizing: {sizing.flights} flights", fontsize=11)
    return fig


def plot_peak_power_vs_bandwidth(omega_scale, peak_power, joint_names, fit=None, quantity="abs") -> Figure:
    """Peak actuator power against actuator bandwidth (the paper's Fig. 11):
    ``omega_scale`` (n,), ``peak_power`` (n, n_joints) W, ``quantity`` what
    it is: ``"abs"`` peak |power|, ``"drawn"``, ``"returned"`` (positive).
    ``fit``: per joint (a, b, R^2) or (a, b, R^2, x_min, x_max), a line drawn
    over the range it was fitted on."""
    fig, ax = plt.subplots(figsize=(7.0, 4.5), constrained_layout=True)
    x = np.asarray(omega_scale)
    styles = joint_styles(joint_names)
    drawn: list[tuple[tuple[float, float, float], list[str]]] = []  # fits drawn, and whose
    for j, (name, st) in enumerate(zip(joint_names, styles, strict=True)):
        p = np.asarray(peak_power)[:, j]
        if np.abs(p).max() <= 0.0:
            continue
        right = st["ls"] != "-"  # the right joint of a pair: small crosses over the left's discs
        marker = (
            {"marker": "x", "ms": 6} if right else {"marker": "o", "ms": 8, "alpha": st.get("alpha", 1.0)}
        )
        ax.plot(x, p, ls="", color=st["color"], label=name, **marker)
        if fit is not None and name in fit:
            same = [d for d in drawn if np.allclose(d[0], fit[name], rtol=1e-9, atol=1e-12)]
            if same:  # a mirror twin's fit: one line, named for both
                same[0][1].append(name)
                continue
            drawn.append((tuple(fit[name]), [name]))
    for line, names in drawn:
        a, b, r2 = line[:3]
        color = styles[list(joint_names).index(names[0])]["color"]
        if len(line) == 5:  # fitted over a range: drawn over it, and said so
            lo, hi = line[3:]
            xs = np.linspace(lo, hi, 2)
            where = f" over {lo:g}-{hi:g}" if (lo, hi) != (x.min(), x.max()) else ""
        else:
            xs, where = x, ""
        ax.plot(
            xs, a * xs + b, color=color, lw=0.9, label=f"fit ({' = '.join(names)}){where}, R^2 = {r2:.4f}"
        )
    ax.set_xlabel("actuator bandwidth (natural frequency / nominal)")
    label = {"abs": "peak |actuator power|", "drawn": "peak power drawn", "returned": "peak power returned"}
    ax.set_ylabel(f"{label.get(quantity, quantity)}, W")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return fig


def plot_modes_along(along, title: str | None = None) -> Figure:
    """The flight modes along a morphing path (a ``ModesAlong``): real part
    and damped frequency of each mode against the path coordinate, and the
    root locus (eigenvalues in the complex plane, coloured by the coordinate).
    The actuator modes do not depend on the shape and are left out."""
    names = along.mode_names()
    c = along.coordinate
    unit = along.coordinate_unit
    x = np.degrees(c) if unit == "rad" else c
    xlabel = f"{along.coordinate_name} ({'deg' if unit == 'rad' else unit})"
    fig, (ax1, ax2, ax3) = plt.subplots(1, 3, figsize=(15.0, 4.8), constrained_layout=True)
    for k, name in enumerate(names):
        lam = along.eigenvalues(name)
        color = f"C{k % 10}"
        ax1.plot(x, lam.real, marker=".", color=color, label=name)
        ax2.plot(x, np.abs(lam.imag) / (2 * np.pi), marker=".", color=color, label=name)
        ok = np.isfinite(lam.real)
        ax3.plot(lam.real[ok], lam.imag[ok], color=color, lw=0.8, alpha=0.6)
        ax3.plot(lam.real[ok], -lam.imag[ok], color=color, lw=0.8, alpha=0.6)
        sc = ax3.scatter(lam.real[ok], lam.imag[ok], c=x[ok], cmap="viridis", s=14, zorder=3)
        ax3.scatter(lam.real[ok], -lam.imag[ok], c=x[ok], cmap="viridis", s=14, zorder=3)
    for ax in (ax1, ax3):
        ax.axvline(0.0, color="k", lw=0.6) if ax is ax3 else ax.axhline(0.0, color="k", lw=0.6)
    ax1.set_xlabel(xlabel)
    ax1.set_ylabel("Re lambda (1/s)  (> 0: unstable)")
    ax2.set_xlabel(xlabel)
    ax2.set_ylabel("damped frequency (Hz)")
    ax3.set_xlabel("Re lambda (1/s)")
    ax3.set_ylabel("Im lambda (rad/s)")
    ax3.set_title("root locus")
    if names:
        fig.colorbar(sc, ax=ax3, label=xlabel)
        ax1.legend(fontsize="small")
    for ax in (ax1, ax2, ax3):
        ax.grid(True, alpha=0.3)
    retrim = "re-trimmed at each shape" if along.retrimmed else "not re-trimmed"
    fig.suptitle(title or f"flight modes along the path ({retrim})")
    return fig


def result_figures(result, aircraft=None, stems=None):
    """Every figure of a simulation result as ``(file stem, figure)`` pairs,
    drawn one after the other (``aircraft``: for the snapshots along the
    trajectory). After each time history with a zoomed view (morphing
    moments, joint moments, joint power) come its zooms, one per command
    event (:func:`zoom_windows`), ``<stem>_zoom`` for the first and
    ``<stem>_zoom2``, ... for the others: the same figure re-limited, so
    save (or copy) each pair before asking for the next. ``stems``: only the
    figures (with their zooms) of these stems."""
    from .figure_workers import FIGURES

    windows = zoom_windows(result) if "q_command" in result.data else []
    joints = len(result.joint_names) > 0
    has_loads = joints and "joint_moment" in result.data
    makers = {
        "state": lambda: plot_state(result),
        "morphing_moments": lambda: plot_morphing_moments(result),
        "trajectory": lambda: plot_trajectory(result, aircraft),
    }
    if joints:
        makers["joint_angles"] = lambda: plot_joint_angles(result)
    if has_loads:
        makers["joint_moments"] = lambda: plot_joint_moments(result, "exact")
        makers["joint_moments_paper"] = lambda: plot_joint_moments(result, "paper")
        makers["joint_power"] = lambda: plot_joint_power(result)
        driven = any(k in ("servo", "spring") for k in (result.attrs.get("drives") or {}).values())
        if driven and "joint_drive_torque" in result.data:  # (results saved before it had none)
            makers["drives"] = lambda: plot_drives(result)
    for stem, (_, zoomed) in FIGURES.items():
        if stem not in makers or (stems is not None and stem not in stems):
            continue
        fig = makers[stem]()
        try:
            yield stem, fig
            if zoomed:
                for k, (t0, t1) in enumerate(windows):
                    _zoom_to(fig, t0, t1)
                    yield f"{stem}_zoom" + (str(k + 1) if k else ""), fig
        finally:
            plt.close(fig)


def write_result_figures(result, out, aircraft=None, dpi: int = 110, stems=None) -> list:
    """Write :func:`result_figures` (of ``stems``, if given) as PNGs into the
    folder ``out``; returns their paths."""
    from pathlib import Path

    out = Path(out)
    paths = []
    for stem, fig in result_figures(result, aircraft, stems):
        path = out / f"{stem}.png"
        fig.savefig(path, dpi=dpi, pil_kwargs={"compress_level": 1})  # 7 % larger, faster
        paths.append(path)
    return paths
