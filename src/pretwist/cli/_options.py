"""The command line's options, declared once: each flag with its default and its help.

A command lists the options it takes (:data:`pretwist.cli.app.COMMANDS`); an option that
several commands share is written here once, and a command that needs another default or help
says so where it lists it.  The defaults of accuracy come from :mod:`pretwist.defaults`.
"""

from __future__ import annotations

import argparse
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from ..defaults import HARMONIC_TOLERANCE, MODE_TOLERANCE, TRANSIENT_TOLERANCE
from ..solvers.frequencies import MAX_MODES

__all__ = ["Option", "flag"]


@dataclass(frozen=True)
class Option:
    """One command-line option (or positional argument): its flags and argparse settings.

    Examples
    --------
    >>> parser = argparse.ArgumentParser()
    >>> JSON.add(parser)
    >>> parser.parse_args(["--json"]).json
    True
    """

    flags: tuple[str, ...]
    settings: Mapping[str, Any] = field(default_factory=dict)

    def add(self, parser: argparse.ArgumentParser, **overrides: Any) -> None:
        """Add the option to ``parser``, with ``overrides`` of its settings (a default, a help)."""
        parser.add_argument(*self.flags, **{**self.settings, **overrides})

    def with_(self, **overrides: Any) -> Option:
        """The same option with other settings."""
        return Option(self.flags, {**self.settings, **overrides})


def flag(*flags: str, **settings: Any) -> Option:
    """An :class:`Option` of these flags and settings."""
    return Option(flags, settings)


_STATIONS_HELP = "stations: a list 0,0.5,1 or a range start:stop:step"

PROBLEM = flag("problem")
XI = flag("--xi", default="0:1:0.1", help=_STATIONS_HELP)
JSON = flag("--json", action="store_true", help="print JSON")
NO_PROGRESS = flag("--no-progress", action="store_true", help="no progress bar, even on a terminal")
NO_TWIST = flag("--no-twist", action="store_true", help="drop the structural twist (ElastoDyn practice)")
ELASTODYN = flag("--elastodyn", metavar="MAIN.dat", help="an OpenFAST ElastoDyn main file and the blade file it names")
BMI = flag(
    "--bmi", metavar="DECK.bmi",
    help="a BModes v3 blade deck (.bmi) and the section-property file it names: a coupled flap-lag-torsion-axial "
    "beam at the deck's rotor speed, root as its hub_conn",
)  # fmt: skip
BMODES_COMPAT = flag(
    "--bmodes-compat", action="store_true",
    help="with --bmi: read the deck as BModes v3.00 does (cg offset from the reference line, precone ignored, "
    "the tip offset from the cm_axial line), not as its labels say",
)  # fmt: skip
COUNT = flag("--count", default="6", help=f"number of modes, 1..{MAX_MODES} (default 6)")
EIGENSOLVER = flag("--method", default="galerkin", choices=["galerkin", "transfer"], help="eigen-solver")
MODE_ACCURACY = flag(
    "--tolerance", default=f"{MODE_TOLERANCE:g}",
    help=f"relative accuracy of each frequency (default {MODE_TOLERANCE:g})",
)  # fmt: skip
HARMONIC_METHOD = flag(
    "--method", default="direct", choices=["direct", "modal"], help="direct BVP (exact) or modal series"
)
HARMONIC_ACCURACY = flag(
    "--tolerance", default=f"{HARMONIC_TOLERANCE:g}",
    help=f"relative accuracy of the amplitudes (default {HARMONIC_TOLERANCE:g})",
)  # fmt: skip
TRANSIENT_ACCURACY = flag(
    "--tolerance", default=f"{TRANSIENT_TOLERANCE:g}",
    help=f"relative truncation tolerance (default {TRANSIENT_TOLERANCE:g})",
)  # fmt: skip
MODE_COUNT = flag("--modes", default=None, help="modal series: number of modes (default: chosen to meet --tolerance)")
DAMPING = flag(
    "--damping", metavar="ZETA|none",
    help="modal damping ratio of every mode, or 'none' (default: the problem's [damping]; for an ElastoDyn "
    "deck, its BldFlDmp and BldEdDmp)",
)  # fmt: skip
#: the eigen-solver of a modal command's modes, under the name the command gives it
MODES_EIGENSOLVER = flag(
    "--eigensolver", dest="eigensolver", default="galerkin", choices=["galerkin", "transfer"],
    help="eigen-solver of the modes (default galerkin)",
)  # fmt: skip
MODES_ACCURACY = flag(
    "--mode-tolerance", default=f"{MODE_TOLERANCE:g}",
    help=f"relative accuracy of each natural frequency (default {MODE_TOLERANCE:g})",
)  # fmt: skip
PLOT = flag("--plot", metavar="PNG")
CSV = flag("--csv", metavar="CSV")
