"""Imported by the fork server of the figure processes
(:class:`morphwing.figure_workers.FigureWorkers`): matplotlib and the
plotting module imported and a figure drawn once
(:func:`morphwing.figure_workers._warm_up`), so that every figure process
forked from the server starts warm and the imports are paid once, not once
per process.

The imports run on a thread of their own at the idle priority (Linux sets
a scheduling policy per thread), so that they take only a core the
caller's work leaves free, and with Ctrl-C ignored (the caller stops the
server); the thread ends before the server forks anything. The server's
own priority is left as it was and its Ctrl-C handling is Python's
default, since it forks the program's other processes too. Each figure
process lowers its own priority as it starts."""

import os
import signal
import threading

from .figure_workers import _warm_up


def _idle_warm_up() -> None:
    try:
        os.sched_setscheduler(0, os.SCHED_IDLE, os.sched_param(0))  # this thread only
    except (AttributeError, OSError):
        pass
    _warm_up()


# The server was started with Ctrl-C ignored (FigureWorkers), so that an
# interrupt during its start-up is left to the caller; it takes Python's
# default handling back once warm, as a fork server the program started
# itself would have it.
signal.signal(signal.SIGINT, signal.SIG_IGN)
try:
    _thread = threading.Thread(target=_idle_warm_up, name="morphwing figure preload")
    _thread.start()
    _thread.join()
finally:
    signal.signal(signal.SIGINT, signal.default_int_handler)
