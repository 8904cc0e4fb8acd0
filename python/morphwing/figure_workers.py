"""Processes that draw a simulation result's figures in parallel
(:class:`FigureWorkers`), and the registry of those figures
(:data:`FIGURES`). This module does not import matplotlib: the processes
(or the fork server they are forked from) do, while the caller is still
simulating."""

from __future__ import annotations

import multiprocessing
import os
import re
import signal
import threading
from pathlib import Path

from . import _background

#: The figures of :func:`morphwing.plotting.result_figures`, in their order:
#: stem -> (relative drawing time with its zooms, whether it has zooms).
FIGURES: dict[str, tuple[float, bool]] = {
    "joint_angles": (0.4, False),
    "state": (1.0, False),
    "morphing_moments": (1.7, True),
    "trajectory": (0.8, False),
    "joint_moments": (2.4, True),
    "joint_moments_paper": (1.2, False),
    "joint_power": (1.2, True),
    "drives": (1.0, True),
}


def _warm_up() -> None:
    """A figure process's start (its priority already lowered): matplotlib
    and the plotting module imported, the fonts loaded."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from . import plotting  # noqa: F401

    fig = plt.figure(figsize=(1, 1))
    fig.text(0.5, 0.5, "0")
    fig.canvas.draw()
    plt.close(fig)


def _draw_group(result, out: str, aircraft, dpi: int, stems: list[str]) -> list[str]:
    from .plotting import write_result_figures

    return [str(p) for p in write_result_figures(result, out, aircraft, dpi, stems)]


def _order(path: Path) -> tuple[int, int]:
    """A figure file's place in the order of ``result_figures``."""
    stem, _, zoom = path.stem.partition("_zoom")
    rank = list(FIGURES).index(stem) if stem in FIGURES else len(FIGURES)
    return rank, (0 if path.stem == stem else int(zoom) if re.fullmatch(r"\d+", zoom) else 1)


def _context():
    """The figure processes' start method: forked from the fork server, with
    morphwing's figure modules added to its preload (``_figure_preload``,
    which imports matplotlib once for all of them), where the system has
    one; else spawned. A fork server already running in this process keeps
    its own preload, and the processes then import matplotlib each."""
    if "forkserver" not in multiprocessing.get_all_start_methods():
        return multiprocessing.get_context("spawn")
    from multiprocessing import forkserver

    ctx = multiprocessing.get_context("forkserver")
    preload = list(getattr(getattr(forkserver, "_forkserver", None), "_preload_modules", ["__main__"]))
    if "morphwing._figure_preload" not in preload:
        ctx.set_forkserver_preload([*preload, "morphwing._figure_preload"])
    if threading.current_thread() is threading.main_thread():
        # Start the server now, with Ctrl-C ignored (inherited through its
        # exec): an interrupt while it starts is the caller's to handle, and
        # its preload takes Python's default handling back once warm.
        interrupt = signal.signal(signal.SIGINT, signal.SIG_IGN)
        try:
            forkserver.ensure_running()
        finally:
            signal.signal(signal.SIGINT, interrupt)
    return ctx


class FigureWorkers:
    """Processes that draw a result's figures in parallel (the work of
    :func:`morphwing.plotting.write_result_figures` split by figure).
    Started ahead of the work that makes the result, they import
    matplotlib meanwhile and run at the lowest priority; use as a context
    manager, or call :meth:`close` (or :meth:`terminate`). They are forked
    from the fork server (spawned where the system has none) and re-import
    the calling script, so a script creates them under
    ``if __name__ == "__main__":``, as for any process pool. A process's
    fork server starts with the environment of the first process it forks
    for; morphwing's figure modules are added to its preload, nothing else
    of it changes."""

    #: Longest wait (s) for the processes' start when they are terminated.
    START_TIMEOUT = 30.0

    def __init__(self, processes: int | None = None) -> None:
        self.processes = max(1, processes or min(2, os.cpu_count() or 1))
        self._pool = None
        self._failed: BaseException | None = None
        self._closing = False
        self._lock = threading.Lock()
        # The pool is made on a thread: making it waits for the fork server's
        # imports, which run beside the caller's work (a simulation).
        self._starting = threading.Thread(target=self._start, args=(_context(),), daemon=True)
        self._starting.start()

    def _start(self, ctx) -> None:
        try:
            pool = ctx.Pool(
                self.processes,
                initializer=_background.start,
                initargs=("morphwing.figure_workers", "_warm_up"),
            )
        except BaseException as e:  # raised to the caller by the first call that needs the pool
            self._failed = e
            return
        with self._lock:
            if self._closing:  # terminated while starting
                pool.terminate()
            else:
                self._pool = pool

    def _ready(self):
        self._starting.join()
        if self._pool is None:
            raise RuntimeError(f"the figure processes did not start: {self._failed!r}") from self._failed
        return self._pool

    def write(self, result, out, aircraft=None, dpi: int = 110) -> list[Path]:
        """The figures of ``result`` as PNGs in ``out``, drawn in the
        processes; returns their paths in the order of ``result_figures``."""
        return self.submit(result, out, aircraft, dpi)()

    def submit(self, result, out, aircraft=None, dpi: int = 110):
        """:meth:`write` without waiting: returns a function that waits for
        the figures and returns their paths (or raises a process's error).
        ``out`` is made if it does not exist."""
        Path(out).mkdir(parents=True, exist_ok=True)
        groups: list[list[str]] = [[] for _ in range(self.processes)]
        load = [0.0] * self.processes
        for stem in sorted(FIGURES, key=lambda s: FIGURES[s][0], reverse=True):
            k = load.index(min(load))
            groups[k].append(stem)
            load[k] += FIGURES[stem][0]
        try:
            pool = self._ready()
        except RuntimeError as e:
            failure = e

            def failed() -> list[Path]:
                raise failure

            return failed
        jobs = [pool.apply_async(_draw_group, (result, str(out), aircraft, dpi, g)) for g in groups if g]

        def wait() -> list[Path]:
            return sorted((Path(p) for job in jobs for p in job.get()), key=_order)

        return wait

    def close(self) -> None:
        """Wait for the figures submitted, then stop the processes (nothing
        to do if they never started)."""
        self._starting.join()
        if self._pool is not None:
            self._pool.close()
            self._pool.join()

    def terminate(self) -> None:
        """Stop the processes now, waiting at most :attr:`START_TIMEOUT` for
        their start (a pool that starts later is stopped as it comes)."""
        with self._lock:
            self._closing = True
        self._starting.join(self.START_TIMEOUT)
        with self._lock:
            pool = self._pool
        if pool is not None:
            pool.terminate()
            pool.join()

    def __enter__(self) -> FigureWorkers:
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is None:
            self.close()
        else:
            self.terminate()
