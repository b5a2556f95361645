"""Loom from Python: the command line's subcommands as functions and the fiber models as
objects (docs/python.md).

Each function takes the CLI's flags as keyword arguments (dashes as underscores), with the
same defaults and checks, and returns the result as Python data, every list of numbers a
numpy array. Errors raise loom.Error (a ValueError) with the CLI's message; Ctrl-C raises
loom.Interrupted (a KeyboardInterrupt) after the work finished so far is written.
"""

from ._loom import Error
from ._commands import (Interrupted, fit, furnace, help, invert, merge, predict, render,
                        sim2d, sim3d, weave)
from ._bcsdf import ChiangBcsdf, ThreadBcsdf, read_fiber

__all__ = ["Error", "Interrupted", "furnace", "sim2d", "sim3d", "merge", "fit", "weave",
           "render", "invert", "predict", "help", "ChiangBcsdf", "ThreadBcsdf",
           "read_fiber"]
