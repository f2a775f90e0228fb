"""The default accuracies, written once: every signature, option and problem file reads them.

Each is a relative tolerance on the result it names.  The floors beside them are the smallest
tolerance each method can meet (a request below one is refused at once, not refined for ever):
the solvers state their own floors next to the arithmetic that sets them.
"""

from __future__ import annotations

__all__ = ["MODE_TOLERANCE", "HARMONIC_TOLERANCE", "TRANSIENT_TOLERANCE"]

#: Relative accuracy of each natural frequency Λn (``natural_frequencies``, ``--tolerance``).
MODE_TOLERANCE = 1e-11

#: Relative accuracy of the steady harmonic amplitudes (``harmonic_response``, ``frequency_response``).
HARMONIC_TOLERANCE = 1e-8

#: Relative truncation tolerance of the transient modal series (``transient_response``).
TRANSIENT_TOLERANCE = 1e-6
