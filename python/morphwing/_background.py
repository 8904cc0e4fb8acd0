"""Start-up of a background process (the figure processes of
:class:`morphwing.figure_workers.FigureWorkers`): its priority lowered and
keyboard interrupts left to the caller before it imports its heavy modules,
so that its start-up does not slow down the work that runs meanwhile in the
caller."""

from __future__ import annotations

import importlib
import os
import signal


def start(module: str, function: str) -> None:
    """Lower this process's priority (where the system allows it), ignore
    Ctrl-C (the caller stops the process), then import ``module`` and call
    its ``function`` (the process's own start-up)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        os.nice(10)
    except (AttributeError, OSError):
        pass
    getattr(importlib.import_module(module), function)()
