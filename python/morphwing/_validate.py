"""Argument checks shared by the public functions."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from .errors import InputError


def vector3(name: str, value: Any) -> NDArray[np.float64]:
    """``value`` as a float64 3-vector, or an InputError naming ``name``."""
    v = np.asarray(value, dtype=float)
    if v.shape != (3,) or not np.all(np.isfinite(v)):
        raise InputError(f"{name} = {value!r} is invalid: it must be 3 finite numbers")
    return v
