"""The ``pretwist`` command line: its commands as one table, and the entry point :func:`main`.

Every invalid input ends with exit status 2 and a single line on stderr that
begins ``error:`` and names the field and the value; a solver that cannot meet
its tolerance (:class:`~pretwist.errors.ConvergenceError`) ends with status 3
and one such line.  No traceback is shown and no output file is touched (files
are written to a temporary name and renamed).
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, NoReturn

import numpy as np

from .. import __version__
from ..defaults import HARMONIC_TOLERANCE, MODE_TOLERANCE, TRANSIENT_TOLERANCE
from ..errors import ConvergenceError, InvalidInputError, PretwistError
from ..io.output import check_output
from . import _commands as run
from ._options import (
    BMI,
    BMODES_COMPAT,
    COUNT,
    CSV,
    DAMPING,
    EIGENSOLVER,
    ELASTODYN,
    HARMONIC_ACCURACY,
    HARMONIC_METHOD,
    JSON,
    MODE_ACCURACY,
    MODE_COUNT,
    MODES_ACCURACY,
    MODES_EIGENSOLVER,
    NO_PROGRESS,
    NO_TWIST,
    PLOT,
    PROBLEM,
    TRANSIENT_ACCURACY,
    XI,
    Option,
    flag,
)

__all__ = ["main", "COMMANDS"]

EXIT_USAGE = 2
EXIT_NOT_CONVERGED = 3


class _Parser(argparse.ArgumentParser):
    """argparse, but a usage mistake is one ``error:`` line and exit status 2."""

    def error(self, message: str) -> NoReturn:
        sys.stderr.write(f"error: {message} (see 'pretwist --help')\n")
        raise SystemExit(EXIT_USAGE)


@dataclass(frozen=True)
class Command:
    """One subcommand: its help, the function that runs it, and its options (each an
    :class:`~pretwist.cli._options.Option`, or a pair of one and the settings this command changes)."""

    name: str
    help: str
    run: Callable[[argparse.Namespace], str]
    options: tuple[Option | tuple[Option, dict[str, Any]], ...]


_SPEEDS_HELP = (
    "rotor speeds: eta, or rpm for an SI problem (list or start:stop:step, which ends at stop); "
    "with --elastodyn the default is 0 to RotSpeed in 24 steps"
)
_SWEEP_TOLERANCE_HELP = (
    f"relative accuracy (defaults: modes {MODE_TOLERANCE:g}, harmonic {HARMONIC_TOLERANCE:g}, "
    f"response {TRANSIENT_TOLERANCE:g})"
)

#: Every subcommand, in the order of ``pretwist --help``.
COMMANDS: tuple[Command, ...] = (
    Command("shifting", "shifting functions g_i and gbar_i (Eqs. 16-25, A1-A8)", run.run_shifting, (PROBLEM, XI, JSON)),
    Command("modes", "natural frequencies and mode shapes (Eqs. 38-44)", run.run_modes, (
        (PROBLEM, {"nargs": "?", "help": "a problem file (or give --elastodyn, or --blade with --length)"}),
        ELASTODYN, BMI, BMODES_COMPAT,
        flag("--blade", metavar="BLADE.dat", help="an ElastoDyn blade file alone (with --length)"),
        flag("--length", help="the blade length in metres (with --blade)"),
        NO_TWIST,
        flag("--rpm", metavar="N|rated", help="with --elastodyn or --blade: the rotor speed in rpm, or 'rated' "
              "(the main file's RotSpeed), default 0"),
        COUNT, XI, EIGENSOLVER, MODE_ACCURACY,
        (PLOT, {"help": "draw W and V of each mode to this PNG file"}),
        (CSV, {"help": "write the shapes (span position, W, V, slopes) of every mode"}),
        flag("--polynomials", action=argparse.BooleanOptionalAction, default=None,
              help="fit the ElastoDyn mode-shape polynomials (default: for blades in SI units and ElastoDyn decks)"),
        JSON,
    )),
    Command("campbell", "Campbell diagram: frequencies against rotor speed, modes tracked", run.run_campbell, (
        (PROBLEM, {"nargs": "?",
                   "help": "a problem file; [rotation] gives hub_radius and precone (or give --elastodyn)"}),
        (ELASTODYN, {"help": "an ElastoDyn main file: its blade, HubRad, PreCone(1) and RotSpeed"}),
        (BMI, {"help": "a BModes v3 blade deck: its coupled blade, hub_rad, precone and rot_rpm*rpm_mult"}),
        BMODES_COMPAT,
        (NO_TWIST, {"help": "with --elastodyn: drop the structural twist"}),
        flag("--speeds", help=_SPEEDS_HELP),
        (COUNT, {"help": "number of tracked modes (default 6)"}),
        EIGENSOLVER,
        (PLOT, {"help": "draw the tracked modes and the 1P-6P lines"}),
        (CSV, {"help": "write speed, mode, label and frequency rows"}),
        JSON,
    )),
    Command("sweep", "a parameter study: every case of the problem's [sweep] table, on Dask", run.run_sweep, (
        (PROBLEM, {"help": "a problem file with a [sweep] table naming the parameters"}),
        flag("--what", required=True, choices=["modes", "harmonic", "response"], help="what each case computes"),
        flag("--out", required=True, metavar="results.parquet", help="the table (Parquet, and a CSV twin)"),
        (COUNT, {"help": "modes: number of frequencies per case (default 6)"}),
        flag("--xi", "--at", dest="xi", default="1",
             help="harmonic, response: stations xi, a list or range (default 1)"),
        flag("--tau", default="0:5:0.5", help="response: instants (seconds for SI problems), list or range"),
        flag("--method", help="modes: galerkin or transfer; harmonic: direct or modal"),
        flag("--tolerance", help=_SWEEP_TOLERANCE_HELP),
        (MODE_COUNT, {"help": "harmonic (modal), response: number of modes"}),
        flag("--scheduler", metavar="tcp://HOST:8786", help="run on this Dask scheduler (default: local workers)"),
        flag("--workers", default=None, help="local worker processes (default: one per core)"),
        flag("--fresh", action="store_true", help="discard the checkpoint and compute every case"),
        NO_PROGRESS,
        (JSON, {"help": "print the run's summary as JSON"}),
    )),
    Command("report", "the paper reproduced, the NREL blade analysed, the evidence: HTML + Markdown", run.run_report, (
        flag("--out", required=True, dest="folder", metavar="DIR",
             help="the folder for report.html, report.md and images/"),
        (ELASTODYN, {"help": "the NREL 5-MW ElastoDyn main file (default: the copy shipped)"}),
        flag("--bench", metavar="DIR", help="benchmark JSON files (default benchmarks/results)"),
        NO_PROGRESS,
    )),
    Command("elastodyn", "ElastoDyn mode-shape polynomials of a blade file, written into a copy", run.run_elastodyn, (
        flag("blade", metavar="BLADE.dat", help="an ElastoDyn blade file"),
        flag("--length", required=True, help="the blade length in metres (TipRad - HubRad)"),
        flag("--out", metavar="NEW.dat", help="the copy, with the three blocks replaced"),
        flag("--in-place", action="store_true", help="rewrite BLADE.dat itself (or allow --out BLADE.dat)"),
        flag("--check", action="store_true", help="how far the file's polynomials are from the computed mode shapes"),
        flag("--diff", action="store_true", help="show what --out would change, as a unified diff"),
        NO_TWIST, JSON,
    )),
    Command("datasets", "the decks shipped with pretwist (the NREL 5-MW ElastoDyn files)", run.run_datasets, (
        flag("--copy", metavar="DIR", help="copy every deck into DIR, keeping its folder layout"),
        JSON,
    )),
    Command("response", "forced vibration under time-dependent boundary conditions (Eqs. 15-49)", run.run_response, (
        PROBLEM, XI,
        flag("--tau", default="0:5:0.05", help="instants: a list or a range start:stop:step"),
        (MODE_COUNT, {"help": "number of modes (default: chosen to meet --tolerance)"}),
        TRANSIENT_ACCURACY, DAMPING,
        (MODES_EIGENSOLVER, {"flags": ("--method",)}), MODES_ACCURACY,
        (PLOT, {"help": "draw W and V over (xi, tau) to this PNG file"}),
        (CSV, {"metavar": "FILE", "help": "write a tidy table tau, xi, W, V, quasi-static W, V"}),
        JSON,
    )),
    Command("harmonic", "steady harmonic response (Eqs. 60-63)", run.run_harmonic, (
        PROBLEM, XI, HARMONIC_METHOD, MODE_COUNT, HARMONIC_ACCURACY, DAMPING, MODES_EIGENSOLVER, MODES_ACCURACY,
        flag("--band", help="sweep omega over a list or range start:stop:step (modal series)"),
        (PLOT, {"help": "with --band: draw the frequency response at the last station"}),
        JSON,
    )),
    Command("control", "boundary inputs that hold stations still (Eqs. 64-66)", run.run_control, (
        PROBLEM,
        flag("--zero-at", required=True, help="one to four stations, e.g. 1.0 or 0.3,1.0"),
        flag("--inputs", help="input indices 1..8, e.g. 2,4 (omit with --search)"),
        flag("--search", action="store_true", help="rank every admissible input subset by effort"),
        (XI, {"help": "stations of the controlled response"}),
        HARMONIC_METHOD, MODE_COUNT, HARMONIC_ACCURACY, MODES_EIGENSOLVER, MODES_ACCURACY, JSON,
    )),
    Command("stiffness", "exact 8x8 element stiffness matrix (Eqs. 57-58)", run.run_stiffness, (PROBLEM, JSON)),
)  # fmt: skip


def build_parser() -> argparse.ArgumentParser:
    """The parser of every command of :data:`COMMANDS`."""
    parser = _Parser(prog="pretwist", description="Dynamics of pretwisted nonuniform beams (Lin, AIAA J.)")
    parser.add_argument("--version", action="version", version=f"pretwist {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for command in COMMANDS:
        p = sub.add_parser(command.name, help=command.help)
        for entry in command.options:
            option, given = entry if isinstance(entry, tuple) else (entry, {})
            settings = dict(given)  # the table is a value: its entries are never changed
            flags = tuple(settings.pop("flags", option.flags))
            Option(flags, option.settings).add(p, **settings)
        p.set_defaults(run=command.run)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``pretwist`` command; returns the exit status.

    Parameters
    ----------
    argv
        The arguments after ``pretwist`` (default: ``sys.argv[1:]``).

    Returns
    -------
    int
        The exit status: 0, 2 for invalid input, 3 for a solver that could not meet its tolerance.

    Examples
    --------
    >>> main(["modes", "--count", "0"])  # a bad count: one error line on stderr, status 2
    2
    """
    from .._startup import restore_interrupt
    from ..io.output import StdoutError, as_option, output_options, print_output, system_error

    args: argparse.Namespace | None = None
    try:
        restore_interrupt()  # Ctrl-C is a KeyboardInterrupt again from here (one line while importing)
        args = build_parser().parse_args(argv)
        _check_outputs(args)
        with np.errstate(all="ignore"):
            output = args.run(args)
        if output:
            print_output(output)
    except InvalidInputError as exc:
        return _fail(str(as_option(exc, output_options(args))))
    except ConvergenceError as exc:  # "not converged" is not "your input is wrong"
        return _fail(str(exc), status=EXIT_NOT_CONVERGED)
    except PretwistError as exc:
        return _fail(str(exc))
    except KeyboardInterrupt as exc:
        return _fail(str(exc) or "interrupted", status=130)
    except StdoutError as exc:  # a closed stdout, a pipe whose reader has gone (| head), a full disk
        return _fail(str(exc))
    except OSError as exc:  # the system refused a path the user gave (a folder as a checkpoint, a read-only disk)
        return _fail(str(system_error(exc, output_options(args))))
    except Exception as exc:  # a bug: still one line, but not status 2, and a way to see it
        if os.environ.get("PRETWIST_DEBUG"):
            raise
        return _fail(f"internal error ({type(exc).__name__}: {exc}); set PRETWIST_DEBUG=1 for details", status=1)
    return 0


def _check_outputs(args: argparse.Namespace) -> None:
    """Every output path is checked before anything is solved or written, so a bad second
    output (``--csv ok.csv --plot nodir/x.png``) leaves no first file behind."""
    for option in ("csv", "plot", "out"):
        value = getattr(args, option, None)
        if value:
            check_output(value, f"--{option}")
    if getattr(args, "plot", None):
        import importlib.util

        if importlib.util.find_spec("matplotlib") is None:
            raise InvalidInputError("--plot", args.plot, "plotting needs matplotlib: pip install 'pretwist[plot]'")


#: The library's keyword spellings in messages, and the CLI's options that set the same thing.
_CLI_SPELLING = (
    ("pass modes= or", "pass --modes N or"),
    ("(e.g. tolerance=1e-8, --tolerance 1e-8)", "(e.g. --tolerance 1e-8)"),
    ("use method='galerkin'", "use --method galerkin"),
    ("use method='modal'", "use --method modal"),
)


def _fail(message: str, *, status: int = EXIT_USAGE) -> int:
    """One ``error:`` line, in the CLI's spelling of options (``--modes``, not ``modes=``)."""
    import contextlib

    text = " ".join(message.split())
    for library, command in _CLI_SPELLING:
        text = text.replace(library, command)
    with contextlib.suppress(OSError, AttributeError):  # a closed stderr (2>&-): the status still tells
        sys.stderr.write("error: " + text + "\n")
        sys.stderr.flush()
    return status
