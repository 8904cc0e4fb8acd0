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
