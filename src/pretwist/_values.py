"""Results are values: their arrays are made read-only when they are built."""

from __future__ import annotations

import dataclasses

import numpy as np


def freeze_arrays(result: object) -> None:
    """Make every NumPy array field of the dataclass ``result`` read-only (in place).

    A caller that wants to change one takes a copy; nothing can alter a result that a
    cache, a sweep or another result still holds.
    """
    for item in dataclasses.fields(result):  # type: ignore[arg-type]
        value = getattr(result, item.name)
        if isinstance(value, np.ndarray):
            value.flags.writeable = False
