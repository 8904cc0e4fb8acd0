"""Figures (matplotlib, headless backend)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from .aero import SteadyResult


def plot_spanwise_loading(result: SteadyResult, title: str = "") -> Figure:
    """Spanwise lift loading (cl c, m) and local cl against y (m), per surface."""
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
    ax1.set_ylabel("cl c (m)")
    ax2.set_ylabel("local cl (-)")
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
