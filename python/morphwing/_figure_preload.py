"""Imported by the fork server of the figure processes
(:class:`morphwing.figure_workers.FigureWorkers`): matplotlib and the
plotting module imported and a figure drawn once
(:func:`morphwing.figure_workers._warm_up`), so that every figure process
forked from the server starts warm and the imports are paid once, not once
per process. Nothing else of the server changes (its priority and signal
handling stay as they were: it forks the program's other processes too);
each figure process lowers its own priority as it starts."""

from .figure_workers import _warm_up

_warm_up()
