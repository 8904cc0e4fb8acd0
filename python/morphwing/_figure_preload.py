"""Imported by the fork server of the figure processes
(:class:`morphwing.figure_workers.FigureWorkers`): the server lowers its own
priority, then imports matplotlib and the plotting module and draws once
(:func:`morphwing.figure_workers._warm_up`), so that every figure process
forked from it starts warm and the imports are paid once, not once per
process."""

from ._background import start

start("morphwing.figure_workers", "_warm_up")
