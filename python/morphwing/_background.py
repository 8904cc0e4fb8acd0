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
    """Lower this process's priority (where the system allows it: Linux's
    idle scheduling class, which runs it only on a core nothing else wants,
    else the lowest niceness), ignore Ctrl-C (the caller stops the
    process), then import ``module`` and call its ``function`` (the
    process's own start-up)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        os.sched_setscheduler(0, os.SCHED_IDLE, os.sched_param(0))
    except (AttributeError, OSError):
        try:
            os.nice(19)
        except (AttributeError, OSError):
            pass
    getattr(importlib.import_module(module), function)()
