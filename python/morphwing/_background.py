"""Start-up of a background process (the figure processes of
:class:`morphwing.plotting.FigureWorkers`): its priority lowered before it
imports anything heavy, so that its start-up does not slow down the work
that runs meanwhile in the caller."""

from __future__ import annotations

import importlib
import os


def start(module: str, function: str) -> None:
    """Lower this process's priority, then import ``module`` and call its
    ``function`` (the process's own start-up)."""
    if hasattr(os, "nice"):
        os.nice(10)
    getattr(importlib.import_module(module), function)()
