"""What each ``pretwist`` command does, once its options are parsed (:mod:`pretwist.cli.app` parses them).

Every invalid input ends with exit status 2 and a single line on stderr that
begins ``error:`` and names the field and the value; a solver that cannot meet
its tolerance (:class:`~pretwist.errors.ConvergenceError`) ends with status 3
and one such line.  No traceback is shown and no output file is touched (files
are written to a temporary name and renamed).
"""

from __future__ import annotations

import argparse
import math
import os
import sys
from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from .._tables import format_table
from ..errors import NOT_GIVEN, InvalidInputError
from ..io.output import parse_grid, progress_bar, to_json, write_atomically
from ..io.polynomials import modal_report
from ..io.problem_file import Problem, load_problem
from ..model.beam import Beam
from ..model.ends import Ends
from ..responses.control import control, search_controls
from ..responses.harmonic import frequency_response
from ..responses.problems import ModalProblem
from ..solvers.frequencies import MAX_MODES, Modes, natural_frequencies
from ..solvers.identification import flap_fractions, mode_labels
from ..solvers.modes import field_names
from ..solvers.statics import shifting_functions, stiffness_matrix
from ..units import Scaling

__all__ = [
    "run_shifting", "run_modes", "run_campbell", "run_sweep", "run_report", "run_elastodyn",
    "run_datasets", "run_response", "run_harmonic", "run_control", "run_stiffness",
]

#: Lengths [m] and first natural frequencies [Hz] of the beams pretwist is for: compressor and
#: propeller blades of a centimetre to towers of a few hundred metres; a floating tower's platform
#: modes of a few mHz to a small compressor blade's tens of kHz.  Outside, a warning is printed.
PLAUSIBLE_LENGTH_M = (0.005, 500.0)
PLAUSIBLE_FIRST_HZ = (1e-3, 1e5)


def _with_damping(problem: Problem, text: str | None) -> Problem:
    """The problem with ``--damping``: one ratio for every mode, or ``none`` (ζ = 0)."""
    if text is None:
        return problem
    if text.strip().lower() == "none":
        return replace(problem, damping=0.0)
    try:
        zeta = float(text)
    except ValueError:
        zeta = float("nan")
    if not 0 <= zeta < 1:
        raise InvalidInputError("--damping", text, "a modal damping ratio in [0, 1) (0.01 is 1% of critical), or none")
    return replace(problem, damping=zeta)


def _damping_note(damping: object) -> str:
    """How the response was damped, for the text output."""
    from ..responses.damping import FamilyDamping

    if isinstance(damping, FamilyDamping):
        return damping.describe()
    values = np.atleast_1d(np.asarray(damping, dtype=float))
    if not np.any(values):
        return "undamped"
    return f"modal damping {', '.join(f'{100 * z:g}%' for z in values)} of critical"


def _damping_payload(damping: object) -> object:
    from ..responses.damping import FamilyDamping

    return damping.to_dict() if isinstance(damping, FamilyDamping) else damping


def _eigen_options(args: argparse.Namespace) -> dict[str, object]:
    return {
        "eigensolver": args.eigensolver,
        "mode_tolerance": _parse_tolerance(args.mode_tolerance, "--mode-tolerance", args.eigensolver),
    }


def run_shifting(args: argparse.Namespace) -> str:
    problem = load_problem(args.problem)
    xi = parse_grid(args.xi, field="--xi", lower=0.0, upper=1.0)
    sf = shifting_functions(problem.beam, problem.require_ends())
    return to_json(sf.to_dict(xi)) if args.json else sf.to_table(xi)


def _parse_count(text: str, *, field: str = "--count") -> int:
    try:
        count = int(text)
    except ValueError:
        raise InvalidInputError(field, text, f"a whole number of modes from 1 to {MAX_MODES}") from None
    if not 1 <= count <= MAX_MODES:
        raise InvalidInputError(field, count, f"a whole number of modes from 1 to {MAX_MODES}")
    return count


@dataclass(frozen=True)
class _Source:
    """What ``modes`` and ``campbell`` solve: the beam (rotating at ``rpm`` where SI), its ends,
    its SI scaling (None for a dimensionless problem), and, for a deck, its main file."""

    beam: Beam
    ends: Ends
    scaling: Scaling | None
    name: str
    main: Any = None  # pretwist.io.elastodyn.MainFile of --elastodyn
    rpm: float | None = None  # the rotor speed solved at, for an SI source
    deck: Any = None  # pretwist.io.bmodes.BModesDeck of --bmi
    compat: bool = False  # --bmodes-compat: the deck read as BModes reads it


def _modal_source(args: argparse.Namespace) -> _Source:
    """The beam, ends and SI scaling of ``modes``: a problem file, an ElastoDyn main file, or
    a blade file with its length (clamped at the root, free at the tip), at ``--rpm``; or a
    BModes deck (:func:`_bmi_source`)."""
    given = [name for name in ("problem", "elastodyn", "blade", "bmi") if getattr(args, name, None)]
    if len(given) != 1:
        raise InvalidInputError(
            args.command,
            " and ".join(given) or "nothing",
            "one of a problem file, --elastodyn MAIN.dat, --blade BLADE.dat or --bmi DECK.bmi",
        )
    rpm_text = getattr(args, "rpm", None)
    if args.bmi:
        return _bmi_source(args, {"--length": getattr(args, "length", None), "--rpm": rpm_text})
    _refuse_bmodes_compat(args)
    if args.problem:
        for option, value in (("--length", getattr(args, "length", None)), ("--no-twist", args.no_twist),
                              ("--rpm", rpm_text)):  # fmt: skip
            if value:
                raise InvalidInputError(
                    option, value, "only with --blade or --elastodyn (a problem file has [rotation])"
                )
        problem = load_problem(args.problem)
        scaling, rotation = problem.scaling, problem.beam.rotation
        rpm = None
        if scaling is not None:
            rpm = 0.0 if rotation is None else rotation.speed / scaling.eta(1.0)
        return _Source(problem.beam, problem.require_ends(), scaling, args.problem, rpm=rpm)
    from ..io.elastodyn import blade_beam, read_blade_file, read_main_file

    cantilever = Ends.from_restraints(left="clamped", right="free")
    main = None
    if args.elastodyn:
        if getattr(args, "length", None):
            raise InvalidInputError("--length", args.length, "not with --elastodyn (its length is TipRad - HubRad)")
        main = read_main_file(args.elastodyn)
        blade_file, length = main.blade_file, main.length
        hub_radius, precone_deg = main.hub_radius, main.precone_deg
    else:
        if not args.length:
            raise InvalidInputError("--length", None, "the blade length in metres, with --blade")
        blade_file, length = args.blade, _parse_positive(args.length, "--length")
        hub_radius = precone_deg = 0.0
    beam, scaling = blade_beam(read_blade_file(blade_file), length, twist=not args.no_twist)
    rpm = _parse_rpm(rpm_text, main)
    if rpm > 0:
        beam = beam.rotating(
            scaling.eta(rpm), hub_radius=hub_radius / length, precone=math.radians(precone_deg)
        )
    return _Source(beam, cantilever, scaling, blade_file, main=main, rpm=rpm)


def _bmi_source(args: argparse.Namespace, refused: dict[str, object]) -> _Source:
    """A BModes blade deck (``--bmi``) as a coupled beam at the deck's rotor speed, its root as
    hub_conn says (:func:`pretwist.io.bmodes.bmodes_beam`); ``refused`` are options that a deck
    sets itself, refused when given."""
    from ..io.bmodes import bmodes_beam, read_bmodes

    for option, value in {**refused, "--no-twist": args.no_twist}.items():
        if value:
            raise InvalidInputError(
                option, value, "not with --bmi (the deck gives the length, rot_rpm*rpm_mult and the twist)"
            )
    deck = read_bmodes(args.bmi, field="--bmi")
    beam, ends, scaling = bmodes_beam(deck, compat=args.bmodes_compat)
    return _Source(beam, ends, scaling, args.bmi, rpm=deck.rotor_speed_rpm, deck=deck, compat=args.bmodes_compat)


def _refuse_bmodes_compat(args: argparse.Namespace) -> None:
    if getattr(args, "bmodes_compat", False):
        raise InvalidInputError("--bmodes-compat", True, "only with --bmi DECK.bmi (how a BModes deck is read)")


def _parse_rpm(text: str | None, main: Any) -> float:
    """``--rpm``: a speed in rpm, or ``rated`` (the main file's RotSpeed); none is 0 (parked)."""
    if text is None:
        return 0.0
    if text.strip().lower() == "rated":
        if main is None:
            raise InvalidInputError("--rpm", text, "a speed in rpm ('rated' needs --elastodyn, whose RotSpeed it is)")
        return float(main.rotor_speed_rpm)
    try:
        rpm = float(text)
    except ValueError:
        raise InvalidInputError("--rpm", text, "a rotor speed in rpm, 0 or more, or 'rated'") from None
    if not 0 <= rpm < 1e6:
        raise InvalidInputError("--rpm", text, "a rotor speed in rpm, 0 or more and below 1e6, or 'rated'")
    return rpm


def _parse_positive(text: str, field: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise InvalidInputError(field, text, "a positive number") from None
    if not (0 < value < float("inf")):
        raise InvalidInputError(field, text, "a positive, finite number")
    return value


def run_modes(args: argparse.Namespace) -> str:
    count = _parse_count(args.count)
    xi = parse_grid(args.xi, field="--xi", lower=0.0, upper=1.0)
    source = _modal_source(args)
    beam, ends, scaling = source.beam, source.ends, source.scaling
    tolerance = _parse_tolerance(args.tolerance, solver=args.method)
    if source.deck is not None and args.polynomials:
        raise InvalidInputError(
            "--polynomials", True, "not with --bmi (ElastoDyn's polynomials are of bending-only blades)"
        )
    modes = ModalProblem(beam=beam, ends=ends, count=count, method=args.method, tolerance=tolerance).solve()
    if source.deck is not None:
        return _bmi_modes_output(args, source, modes, xi)
    report: dict[str, Any] = modal_report(modes, scaling, polynomials=args.polynomials)
    if scaling is not None:
        warn_implausible(scaling, float(report["frequencies_hz"][0]))
    if args.csv:
        write_mode_csv(args.csv, modes, scaling)
    if args.plot:
        from ..report.plotting import plot_modes

        plot_modes(modes, args.plot, scaling=scaling)
    speed = {} if source.rpm is None else {"rpm": source.rpm}
    if args.json:
        return to_json({**modes.to_dict(xi), **report, **speed})
    return modes.to_table(xi, report, speed="" if source.rpm is None else _speed_line(source))


def _bmi_modes_output(args: argparse.Namespace, source: _Source, modes: Modes, xi: np.ndarray) -> str:
    """What ``modes --bmi`` prints: the frequencies and their error estimates in Hz, the labels,
    whether the deck was read as BModes reads it, and the shapes, as text or JSON."""
    scaling = source.scaling
    assert scaling is not None and source.deck is not None
    hertz = scaling.hertz(modes.frequencies)
    warn_implausible(scaling, float(hertz[0]))
    if args.csv:
        write_mode_csv(args.csv, modes, scaling)
    if args.plot:
        from ..report.plotting import plot_modes

        plot_modes(modes, args.plot, scaling=scaling)
    from ..solvers.identification import FAMILIES, family_labels, field_shares

    shares = field_shares(modes)  # kinetic energy shares: flap, edge, torsion, axial
    labels = family_labels(shares, modes.rigid_body_modes)
    twist, axial = modes.extension(xi)
    report: dict[str, Any] = {
        "frequencies_hz": hertz, "error_estimate_hz": scaling.hertz(modes.error_estimate), "labels": labels,
        "energy_shares": {family: shares[:, k] for k, family in enumerate(FAMILIES)},
        "scaling": scaling.to_dict(), "bmodes_compat": source.compat, "deck": source.deck.path,
        "hub_conn": source.deck.hub_conn, "rpm": source.rpm,
    }  # fmt: skip
    if args.json:
        shapes = {"twist": twist, "axial": axial}  # Φ in radians, U over L, as W and V are
        return to_json({**modes.to_dict(xi), "shapes_twist_axial": shapes, **report})
    deck = source.deck
    reading = "read as BModes v3.00 reads it (--bmodes-compat)" if source.compat else "read as its labels say"
    speed = f"{deck.path}: {reading}; hub_conn {deck.hub_conn}; " + _speed_line(source)
    table = {"frequencies_hz": hertz, "labels": labels, "flap_fraction": shares[:, 0]}
    return modes.to_table(xi, table, speed=speed)


def _speed_line(source: _Source) -> str:
    """Which rotor speed was solved, and where the rated speed would come from."""
    if source.rpm:
        text = f"rotor speed {source.rpm:g} rpm"
        if source.deck is not None:
            deck = source.deck
            precone = "0 (ignored, as BModes does)" if source.compat else f"{deck.precone:g}"
            text += f" (hub radius {deck.hub_rad:g} m, precone {precone} deg, from the deck)"
        if source.main is not None:
            main = source.main
            text += f" (hub radius {main.hub_radius:g} m, precone {main.precone_deg:g} deg, from the main file)"
        return text
    text = "rotor speed 0 rpm (parked)"
    if source.main is not None and source.main.rotor_speed_rpm:
        text += f"; the main file's RotSpeed is {source.main.rotor_speed_rpm:g} rpm: give --rpm rated for it"
    return text


def warn_implausible(scaling: Scaling, first_hz: float | None = None) -> None:
    """One ``warning:`` line on stderr when an SI length or first frequency lies far outside the
    range of the beams pretwist is for (:data:`PLAUSIBLE_LENGTH_M`, :data:`PLAUSIBLE_FIRST_HZ`):
    a length typed in millimetres runs, but is almost certainly a mistake."""
    low, high = PLAUSIBLE_LENGTH_M
    if not low <= scaling.length <= high:
        sys.stderr.write(
            f"warning: the length {scaling.length:g} m lies outside {low:g} to {high:g} m, the range of the "
            "blades and towers pretwist is for; is it in the right unit?\n"
        )
        return
    low, high = PLAUSIBLE_FIRST_HZ
    if first_hz is not None and first_hz > 0 and not low <= first_hz <= high:
        sys.stderr.write(
            f"warning: the first natural frequency {first_hz:.3g} Hz lies outside {low:g} to {high:g} Hz, the range "
            "of the blades and towers pretwist is for; are the section properties in SI units?\n"
        )


def write_mode_csv(path: str | Path, modes: Modes, scaling: Scaling | None, points: int = 101) -> None:
    """The shapes of every mode on ``points`` stations: mode, label, span position (ξ, and x in
    metres for an SI problem), W, V and their slopes, one row per (mode, station), atomically."""
    xi = np.linspace(0.0, 1.0, points)
    shapes = modes.shapes(xi)
    labels = mode_labels(flap_fractions(modes), modes.rigid_body_modes)

    def write(tmp: Path) -> None:
        with tmp.open("w", encoding="utf-8", newline="") as handle:
            head = ["mode", "label", "xi"] + (["x_m"] if scaling is not None else [])
            handle.write(",".join([*head, "W", "V", "slope_W", "slope_V"]) + "\n")
            for k in range(modes.count):
                for j, x in enumerate(xi):
                    row = [str(k + 1), labels[k], repr(float(x))]
                    if scaling is not None:
                        row.append(repr(float(scaling.length * x)))
                    row += [repr(float(f[k, j])) for f in (shapes.W, shapes.V, shapes.slope_W, shapes.slope_V)]
                    handle.write(",".join(row) + "\n")

    write_atomically(path, write)


def run_campbell(args: argparse.Namespace) -> str:
    from ..responses.campbell import campbell_diagram

    count = _parse_count(args.count)
    given = [name for name in ("problem", "elastodyn", "bmi") if getattr(args, name)]
    if len(given) != 1:
        raise InvalidInputError(
            "campbell", " and ".join(given) or "nothing", "a problem file, --elastodyn MAIN.dat or --bmi DECK.bmi"
        )
    if not args.bmi:
        _refuse_bmodes_compat(args)
    if args.problem:
        if args.no_twist:
            raise InvalidInputError("--no-twist", True, "only with --elastodyn")
        problem = load_problem(args.problem)
        # the problem's [rotation] (its hub radius and precone) turns at each speed of the diagram
        scaling, ends, beam = problem.scaling, problem.require_ends(), problem.beam
        hub_radius: float | None = None
        precone: float | None = None
        if args.speeds is None:
            raise InvalidInputError("--speeds", NOT_GIVEN, "the rotor speeds to sweep (eta, or rpm for an SI problem)")
        default_speeds: float | None = None
    elif args.bmi:
        source = _bmi_source(args, {})
        # the deck's rotor (its hub radius and precone) turns at each speed; the beam is solved at rest
        assert source.scaling is not None and source.beam.rotation is not None
        scaling, ends, beam = source.scaling, source.ends, source.beam
        hub_radius, precone = source.beam.rotation.hub_radius, source.beam.rotation.precone
        default_speeds = source.rpm
        if args.speeds is None and not default_speeds:
            raise InvalidInputError("--speeds", NOT_GIVEN, f"rotor speeds in rpm ({args.bmi} has rot_rpm*rpm_mult = 0)")
    else:
        from ..io.elastodyn import blade_beam, read_blade_file, read_main_file

        main = read_main_file(args.elastodyn)
        beam, deck_scaling = blade_beam(read_blade_file(main.blade_file), main.length, twist=not args.no_twist)
        scaling, ends = deck_scaling, Ends.from_restraints(left="clamped", right="free")
        hub_radius, precone = scaling.hub_radius(main.hub_radius), math.radians(main.precone_deg)
        default_speeds = main.rotor_speed_rpm
        if args.speeds is None and not default_speeds > 0:
            raise InvalidInputError("--speeds", NOT_GIVEN, f"rotor speeds in rpm ({main.path} has RotSpeed = 0)")
    if args.speeds is None:
        speeds = np.linspace(0.0, float(default_speeds or 0.0), 25)
    else:
        speeds = parse_grid(args.speeds, field="--speeds", lower=0.0, upper=None)
    if speeds.size > 1 and np.any(np.diff(speeds) <= 0):
        raise InvalidInputError("--speeds", args.speeds, "speeds must increase strictly")
    # SI: rpm in, Hz out; otherwise eta in, Lambda out
    eta = scaling.eta(1.0) * speeds if scaling is not None else speeds
    with progress_bar(eta.size, unit="speed", leave=False) as bar:
        diagram = campbell_diagram(
            beam, ends, eta, count, method=args.method, hub_radius=hub_radius, precone=precone, progress=bar.update,
        )  # fmt: skip
    frequencies = diagram.frequencies if scaling is None else scaling.hertz(diagram.frequencies)
    if scaling is not None:
        warn_implausible(scaling, float(np.min(frequencies[0])))
    if args.csv:
        write_campbell_csv(args.csv, speeds, frequencies, diagram.labels, scaling is not None)
    if args.plot:
        from ..report.plotting import plot_campbell

        rated = float(default_speeds) if default_speeds else None
        plot_campbell(speeds, frequencies, diagram.labels, args.plot, si=scaling is not None, rated=rated)
    if args.json:
        payload = {**diagram.to_dict(), "speeds": speeds, "frequencies": frequencies}
        if scaling is not None:
            payload.update({"units": "SI (rpm, Hz)", "eta": eta, "Lambda": diagram.frequencies, "rpm": speeds})
        if args.bmi and scaling is not None:
            payload.update({  # (the diagram's labels are flap, edge, torsion or axial: family_labels)
                "error_estimate_hz": scaling.hertz(diagram.error_estimate),
                "bmodes_compat": args.bmodes_compat, "deck": args.bmi,
            })  # fmt: skip
        return to_json(payload)
    return diagram.to_table(scaling)


def write_campbell_csv(path: str, speeds: np.ndarray, frequencies: np.ndarray, labels: Sequence[str], si: bool) -> None:
    """One row per (speed, tracked mode), atomically."""

    def write(tmp: Path) -> None:
        with tmp.open("w", encoding="utf-8", newline="") as handle:
            handle.write(("rpm,mode,label,frequency_hz" if si else "eta,mode,label,Lambda") + "\n")
            for s, row in zip(speeds, frequencies, strict=True):
                for j, f in enumerate(row):
                    handle.write(f"{float(s)!r},{j + 1},{labels[j]},{float(f)!r}\n")

    write_atomically(path, write)


def run_sweep(args: argparse.Namespace) -> str:
    from ..sweep import load_sweep_job, run_sweep

    settings: dict[str, Any] = {}
    options: dict[str, Any] = {}
    methods = {"modes": ("galerkin", "transfer"), "harmonic": ("direct", "modal"), "response": ()}[args.what]
    if args.method is not None:
        if args.method not in methods:
            allowed = f"for --what {args.what}: " + (" or ".join(methods) if methods else "no --method")
            raise InvalidInputError("--method", args.method, allowed)
        options["method"] = args.method
    if args.tolerance is not None:
        options["tolerance"] = _parse_tolerance(args.tolerance)
    if args.what == "modes":
        settings["count"] = _parse_count(args.count)
    else:
        settings["stations"] = tuple(parse_grid(args.xi, field="--xi", lower=0.0, upper=1.0).tolist())
        if args.modes is not None:
            options["modes"] = _parse_count(args.modes, field="--modes")
    if args.what == "response":
        tau = parse_grid(args.tau, field="--tau", lower=0.0, upper=None)
        if tau.size > 1 and np.any(np.diff(tau) <= 0):
            raise InvalidInputError("--tau", args.tau, "instants must increase strictly")
        settings["times"] = tuple(tau.tolist())
    workers = None
    if args.workers is not None:
        text = args.workers.strip()
        workers = int(text) if text.isascii() and text.isdigit() else 0  # "²".isdigit() is True, int("²") fails
        if not 1 <= workers <= 256:
            raise InvalidInputError("--workers", args.workers, "a whole number of local worker processes, 1 to 256")
    job = load_sweep_job(args.problem, args.what, options=options, **settings)
    report = run_sweep(
        job, args.out, scheduler=args.scheduler, workers=workers, progress=False if args.no_progress else None,
        fresh=args.fresh,
    )  # fmt: skip
    if args.json:
        return to_json(report.to_dict())
    where = args.scheduler or f"{report.workers} local worker{'s' if report.workers != 1 else ''}"
    return (
        f"{report.cases} cases: {report.computed} computed on {where}, {report.resumed} from the checkpoint, "
        f"{report.failed} failed, in {report.seconds:.1f} s; wrote {' and '.join(report.outputs)}"
    )


def run_report(args: argparse.Namespace) -> str:
    import importlib.util

    from ..report.document import build_report

    if importlib.util.find_spec("matplotlib") is None:
        raise InvalidInputError("report", "matplotlib", "the report's figures need pip install 'pretwist[report]'")
    files = build_report(
        args.folder, elastodyn=args.elastodyn, bench=args.bench, progress=False if args.no_progress else None
    )
    return f"wrote {files.html} and {files.markdown} ({len(files.images)} images) in {files.seconds:.1f} s"


def run_elastodyn(args: argparse.Namespace) -> str:
    from ..io.elastodyn import blade_beam, polynomial_text, read_blade_file, write_polynomials
    from ..io.polynomials import elastodyn_polynomials, modes_for_polynomials, polynomial_check

    out = args.blade if args.in_place and not args.out else args.out
    if not (out or args.check or args.diff):
        raise InvalidInputError("elastodyn", args.blade, "an action: --out NEW.dat, --in-place, --check or --diff")
    if out and _same_file(out, args.blade) and not args.in_place:
        raise InvalidInputError(
            "--out", out, "a new file, not the input deck itself (give --in-place to rewrite BLADE.dat)"
        )
    length = _parse_positive(args.length, "--length")
    blade = read_blade_file(args.blade)
    beam, _ = blade_beam(blade, length, twist=not args.no_twist)
    cantilever = Ends.from_restraints(left="clamped", right="free")
    modes = modes_for_polynomials(natural_frequencies(beam, cantilever, 6))
    polynomials = elastodyn_polynomials(modes)
    absent: dict[str, str] = polynomials["absent"]  # type: ignore[assignment]
    if absent:
        block, reason = next(iter(absent.items()))
        raise InvalidInputError(args.blade, block, f"a blade whose modes give all three blocks ({reason})")
    blocks = {k: polynomials[k] for k in ("BldFl1Sh", "BldFl2Sh", "BldEdgSh")}
    payload: dict[str, Any] = {"elastodyn": polynomials}
    lines: list[str] = []
    if args.check:
        check = polynomial_check(blade, modes)
        payload["check"] = check
        lines.append(f"{args.blade}: the file's polynomials against the computed mode shapes")
        lines.append(format_table(
            ["block", "file vs shape", "new fit vs shape", "file coefficients"],
            [[b, check[b]["file_deviation"], check[b]["fit_residual"],
              " ".join(f"{c:.4g}" for c in blade.polynomials[b])] for b in blocks],
            width=16,
        ))  # fmt: skip
    if args.diff:
        import difflib

        old = polynomial_text(blade, {})
        new = polynomial_text(blade, blocks)  # type: ignore[arg-type]
        diff = "".join(difflib.unified_diff(old, new, fromfile=args.blade, tofile=out or "(new)"))
        payload["diff"] = diff
        lines.append(diff.rstrip("\n") or "(no change)")
    if out:
        write_polynomials(blade, blocks, out)  # type: ignore[arg-type]
        payload["out"] = out
        lines.append(f"wrote {out}: the three mode-shape blocks of {args.blade} replaced")
        for block in blocks:
            numbers = "  ".join(f"{c: .7e}" for c in polynomials[block])  # type: ignore[attr-defined]
            lines.append(f"  {block}: {numbers}   residual {polynomials['residual'][block]:.2e}")  # type: ignore[index]
    if args.json:
        return to_json(payload)
    return "\n".join(lines)


def _same_file(a: str, b: str) -> bool:
    """Whether two paths name one file (a symlink or ``./`` included)."""
    try:
        return Path(a).resolve() == Path(b).resolve() or (Path(a).exists() and os.path.samefile(a, b))
    except OSError:
        return False


def run_datasets(args: argparse.Namespace) -> str:
    from ..datasets import DECKS, copy_deck

    decks = [make() for make in DECKS.values()]
    if args.copy:
        decks = [copy_deck(deck, Path(args.copy) / deck.name) for deck in decks]
    if args.json:
        return to_json({"datasets": [deck.to_dict() for deck in decks]})
    lines = []
    for deck in decks:
        lines += [f"{deck.name}: {deck.description}", f"  main   {deck.main}", f"  blade  {deck.blade}",
                  f"  tower  {deck.tower}", f"  source {deck.notice}"]  # fmt: skip
    if args.copy:
        lines.append(f"copied into {args.copy}")
    return "\n".join(lines)


def run_response(args: argparse.Namespace) -> str:
    xi = parse_grid(args.xi, field="--xi", lower=0.0, upper=1.0)
    tau = parse_grid(args.tau, field="--tau", lower=0.0, upper=None)
    if tau.size > 1 and np.any(np.diff(tau) <= 0):
        raise InvalidInputError("--tau", args.tau, "instants must increase strictly")
    modes = None if args.modes is None else _parse_count(args.modes, field="--modes")
    tolerance = _parse_tolerance(args.tolerance, solver="transient")
    problem = _with_damping(load_problem(args.problem), args.damping)
    scaling = problem.scaling
    seconds = tau
    if scaling is not None:  # an SI problem: --tau is in seconds
        tau = scaling.tau(seconds)
    result = problem.transient_problem(
        tuple(tau.tolist()),
        modes=modes,
        tolerance=tolerance,
        **_eigen_options(args),  # type: ignore[arg-type]
    ).solve()
    w, v = result.displacements(xi)
    qw, qv = result.quasi_static(xi)
    # an SI problem answers in seconds and metres (a coupled blade's twist Phi in radians)
    unit = 1.0 if scaling is None else scaling.length
    extension = _extension_columns(result.field_names, *result.extension(xi), unit)
    if args.csv:
        from ..io.output import write_csv

        columns = {"W": w * unit, "V": v * unit, **extension, "W_quasi_static": qw * unit, "V_quasi_static": qv * unit}
        write_csv(args.csv, seconds, xi * unit, columns, names=("tau", "xi") if scaling is None else ("t_s", "x_m"))
    if args.plot:
        from ..report.plotting import plot_response

        plot_response(result, args.plot, scaling=scaling)
    if args.json:
        payload = {**result.to_dict(xi), "damping": _damping_payload(problem.damping)}
        if scaling is not None:
            payload.update({"t": seconds, "x": xi * unit, "W": w * unit, "V": v * unit, **extension})
            payload["units"] = "SI (s, m, rad)" if extension else "SI (s, m)"
        return to_json(payload)
    return result.to_table(xi, scaling=scaling, note=_damping_note(problem.damping))


def _extension_columns(
    fields: tuple[str, ...], phi: np.ndarray, u: np.ndarray, unit: float
) -> dict[str, np.ndarray]:
    """A coupled blade's twist Phi (radians) and axial U (in the length unit), when it has them."""
    out: dict[str, np.ndarray] = {}
    if "Phi" in fields:
        out["Phi"] = np.asarray(phi, dtype=float)
    if "U" in fields:
        out["U"] = np.asarray(u, dtype=float) * unit
    return out


def _parse_tolerance(text: str, field: str = "--tolerance", solver: str | None = None) -> float:
    """A relative tolerance in (0, 1), at or above the floor of ``solver`` (a key of
    :func:`_tolerance_floors`), refused at once below it rather than refined for ever."""
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not 0 < value < 1:
        raise InvalidInputError(field, text, "a relative tolerance in (0, 1)")
    if solver is not None:
        from ..errors import check_tolerance

        floor, name = _tolerance_floors()[solver]
        check_tolerance(value, floor, name, field)
    return value


def _tolerance_floors() -> dict[str, tuple[float, str]]:
    """Each method's smallest reachable relative tolerance, where the library states it."""
    from ..responses.harmonic import DIRECT_FLOOR, PROJECTION_FLOOR
    from ..responses.transient import TRANSIENT_TOLERANCE_FLOOR
    from ..solvers.frequencies import GalerkinSolver, TransferSolver

    return {
        "galerkin": (GalerkinSolver.tolerance_floor, "the Galerkin solver"),
        "transfer": (TransferSolver.tolerance_floor, "the transfer method"),
        "direct": (DIRECT_FLOOR, "the direct solver"),
        "modal": (PROJECTION_FLOOR, "the modal series"),
        "transient": (TRANSIENT_TOLERANCE_FLOOR, "the transient series"),
    }


def run_harmonic(args: argparse.Namespace) -> str:
    xi = parse_grid(args.xi, field="--xi", lower=0.0, upper=1.0)
    modes = None if args.modes is None else _parse_count(args.modes, field="--modes")
    tolerance = _parse_tolerance(args.tolerance, solver="modal" if args.band or args.method == "modal" else "direct")
    problem = _with_damping(load_problem(args.problem), args.damping)
    ends = problem.require_ends()
    scaling = problem.scaling
    unit = 1.0 if scaling is None else scaling.length
    if args.band:
        band = parse_grid(args.band, field="--band", lower=0.0, upper=None)
        hertz = band
        if scaling is not None:  # an SI problem: --band is in Hz
            band = scaling.frequency(band)
        w, v, phi, u = frequency_response(
            problem.beam, ends, band, problem.harmonic, xi, damping=problem.damping, tolerance=tolerance, modes=modes,
            extension=True, **_eigen_options(args),  # type: ignore[arg-type]
        )  # fmt: skip
        fields = field_names(problem.beam)
        extension = {name: f for name, f in (("Phi", phi), ("U", u * unit)) if name in fields}  # Phi in radians
        if args.plot:
            from ..report.plotting import plot_frf

            plot_frf(band, xi, w, v, args.plot, scaling=scaling)
        payload: dict[str, object] = {
            "omega": band, "xi": xi, "W": w.real * unit, "V": v.real * unit,
            **{name: f.real for name, f in extension.items()}, "damping": _damping_payload(problem.damping),
        }  # fmt: skip
        if np.any(w.imag) or np.any(v.imag) or any(np.any(f.imag) for f in extension.values()):
            payload.update({"W_cos": w.imag * unit, "V_cos": v.imag * unit})
            payload.update({f"{name}_cos": f.imag for name, f in extension.items()})
        if scaling is not None:
            units = "SI (Hz, m, rad)" if extension else "SI (Hz, m)"
            payload.update({"frequency_hz": hertz, "x": xi * unit, "units": units})
        if args.json:
            return to_json(payload)
        rows = [
            [o, x * unit, unit * abs(w[i, j]), unit * abs(v[i, j]), *(abs(f[i, j]) for f in extension.values())]
            for i, o in enumerate(hertz)
            for j, x in enumerate(xi)
        ]
        si = ["|Phi| (rad)" if name == "Phi" else f"|{name}| (m)" for name in extension]
        header = ["omega", "xi", "|W|", "|V|", *(f"|{name}|" for name in extension)]
        if scaling is not None:
            header = ["f (Hz)", "x (m)", "|W| (m)", "|V| (m)", *si]
        return _damping_note(problem.damping) + "\n\n" + format_table(header, rows)
    if args.plot:
        raise InvalidInputError("--plot", args.plot, "harmonic plots draw a frequency response: give --band too")
    omega = problem.require_omega()
    r = problem.harmonic_problem(
        method=args.method,
        tolerance=tolerance,
        modes=modes,
        **_eigen_options(args),  # type: ignore[arg-type]
    ).solve()
    w, v = r.amplitudes(xi)
    if args.json:
        payload = {**r.to_dict(xi), "damping": _damping_payload(problem.damping)}
        if scaling is not None:
            payload.update({"x": xi * unit, "W": w.real * unit, "V": v.real * unit, "units": "SI (m)"})
            if "W_cos" in payload:  # damped: the cosine parts too
                payload.update({"W_cos": w.imag * unit, "V_cos": v.imag * unit})
            if "U" in r.fields:  # a coupled blade's axial motion in metres (its twist Phi in radians)
                u = r.extension(xi)[1]
                payload.update({"U": u.real * unit, "units": "SI (m, rad)"})
                if "U_cos" in payload:
                    payload["U_cos"] = u.imag * unit
            elif "Phi" in r.fields:
                payload["units"] = "SI (m, rad)"
            payload["frequency_hz"] = float(scaling.hertz(omega))
        return to_json(payload)
    return r.to_table(xi, scaling=scaling, note=_damping_note(problem.damping))


def run_control(args: argparse.Namespace) -> str:
    stations = parse_grid(args.zero_at, field="--zero-at", lower=0.0, upper=1.0)
    xi = parse_grid(args.xi, field="--xi", lower=0.0, upper=1.0)
    if len(set(stations.tolist())) != stations.size:
        raise InvalidInputError("--zero-at", args.zero_at, "stations must be distinct")
    if stations.size > 4:
        raise InvalidInputError("--zero-at", args.zero_at, "at most four stations (eight inputs)")
    options = {
        "method": args.method, "tolerance": _parse_tolerance(args.tolerance, solver=args.method),
        "modes": None if args.modes is None else _parse_count(args.modes, field="--modes"), **_eigen_options(args),
    }  # fmt: skip
    problem = load_problem(args.problem)
    ends = problem.require_ends()
    omega = problem.require_omega()
    if args.search:
        ranked = search_controls(problem.beam, ends, omega, problem.harmonic, stations, **options)
        if not ranked:
            raise InvalidInputError(
                "--zero-at", args.zero_at,
                f"no subset of {2 * stations.size} inputs can hold these stations (every one is refused as "
                "unable to act or ill-conditioned); try fewer or other stations",
            )  # fmt: skip
        if args.json:
            return to_json({"ranking": [
                {"inputs": {str(i): v for i, v in c.inputs.items()}, "effort": c.effort,
                 "condition_number": c.condition_number} for c in ranked
            ]})  # fmt: skip
        rows: list[list[float | str]] = [[",".join(map(str, c.inputs)), c.effort, c.condition_number] for c in ranked]
        return format_table(["inputs", "effort", "condition"], rows, width=16)
    if not args.inputs:
        raise InvalidInputError("--inputs", None, "give the inputs to use, e.g. --inputs 2,4 (or --search)")
    try:
        chosen = [int(t) for t in args.inputs.split(",")]
    except ValueError:
        raise InvalidInputError("--inputs", args.inputs, "input indices 1..8 separated by commas") from None
    c = control(problem.beam, ends, omega, problem.harmonic, stations, chosen, **options)
    return to_json(c.to_dict(xi)) if args.json else c.to_table(xi, omega)


def run_stiffness(args: argparse.Namespace) -> str:
    k = stiffness_matrix(load_problem(args.problem, with_ends=False).beam)
    return to_json(k.to_dict()) if args.json else k.to_table()
