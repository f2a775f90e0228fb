"""OpenFAST ElastoDyn blade and main files: read a blade, write its mode-shape polynomials.

An ElastoDyn blade file tabulates, at NBlInpSt stations of the span fraction BlFract,
the structural twist StrcTwst [deg], the mass per length BMassDen [kg/m] and the
flapwise and edgewise rigidities FlpStff, EdgStff [N m²] (with or without a PitchAxis
column), and scales them by AdjBlMs, AdjFlSt and AdjEdSt.  The main file gives the
blade length TipRad − HubRad and names the blade file.  Columns are read by their header
names; station data are read piecewise linear, as ElastoDyn reads them.

The blade becomes a principal beam (:meth:`Beam.principal`) with B1 the flapwise and B2
the edgewise rigidity, both over the root's flapwise rigidity, and θ the structural twist
(:mod:`pretwist.units` gives the scaling).  The flap mode shapes of ElastoDyn are the
out-of-plane displacement W and the edge mode shape the in-plane V, in the root's frame,
each fitted by x² … x⁶ with coefficients that sum to 1 (:func:`mode_polynomial`).

Every mistake in a file raises :class:`~pretwist.errors.InvalidInputError` naming the file
and the line.
"""

from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from .._values import freeze_arrays
from ..errors import InvalidInputError
from ..model.beam import Beam
from ..units import Scaling

__all__ = [
    "BladeFile", "MainFile", "read_blade_file", "read_main_file", "blade_beam", "mode_polynomial", "polynomial_text",
    "write_polynomials", "POLYNOMIAL_BLOCKS",
]  # fmt: skip

FloatArray = NDArray[np.float64]

#: The three mode-shape blocks of a blade file, each BlockName(2) … BlockName(6).
POLYNOMIAL_BLOCKS: tuple[str, ...] = ("BldFl1Sh", "BldFl2Sh", "BldEdgSh")
_DAMPING = ("BldFlDmp(1)", "BldFlDmp(2)", "BldEdDmp(1)")
_REQUIRED = ("BlFract", "StrcTwst", "BMassDen", "FlpStff", "EdgStff")
_MAX_BYTES = 16 * 1024 * 1024
_NUMBER = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)([eEdD][+-]?\d+)?$")


@dataclass(frozen=True, kw_only=True)
class BladeFile:
    """The contents of an ElastoDyn blade file, as given (before the adjustment factors).

    Examples
    --------
    >>> from pretwist.datasets import nrel_5mw
    >>> blade = read_blade_file(nrel_5mw().blade)
    >>> blade.fraction.size, blade.adjust_mass, blade.damping_percent
    (49, 1.04536, (0.477465, 0.477465, 0.477465))
    """

    path: str
    fraction: FloatArray  # BlFract, (n,)
    twist_deg: FloatArray  # StrcTwst [deg]
    mass: FloatArray  # BMassDen [kg/m]
    flap: FloatArray  # FlpStff [N m²]
    edge: FloatArray  # EdgStff [N m²]
    adjust_mass: float  # AdjBlMs
    adjust_flap: float  # AdjFlSt
    adjust_edge: float  # AdjEdSt
    polynomials: dict[str, tuple[float, ...]]  # BldFl1Sh: (c2..c6), ...
    polynomial_lines: dict[str, tuple[int, ...]]  # 0-based line numbers of each coefficient
    #: BldFlDmp(1), BldFlDmp(2), BldEdDmp(1): structural damping of flap 1, flap 2 and edge 1,
    #: in percent of critical (0 where the file has none)
    damping_percent: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        freeze_arrays(self)


def _read_text(path: str | os.PathLike[str], what: str) -> tuple[str, list[str]]:
    p = Path(path)
    name = str(path)
    if not p.exists():
        raise InvalidInputError(what, name, "an existing ElastoDyn file")
    if not p.is_file():
        raise InvalidInputError(what, name, "a regular file")
    if p.stat().st_size > _MAX_BYTES:
        raise InvalidInputError(what, name, f"a file of at most {_MAX_BYTES // (1024 * 1024)} MiB")
    try:  # bytes, so each line keeps its ending (CRLF decks stay CRLF when rewritten)
        text = p.read_bytes().decode("utf-8", errors="replace")
    except OSError as exc:
        raise InvalidInputError(what, name, f"a readable file ({exc.strerror})") from None
    return name, text.splitlines(keepends=True)


def _number(token: str, where: str, what: str) -> float:
    if not _NUMBER.match(token):
        raise InvalidInputError(where, token, f"a number for {what}")
    value = float(token.replace("d", "e").replace("D", "E"))
    if not math.isfinite(value):  # 1e400 reads as inf: a float overflow, not a number
        raise InvalidInputError(where, token, f"a finite number for {what} (magnitude below 1.8e308)")
    return value


def _spellings(label: str) -> tuple[str, ...]:
    """``BldFile(1)`` and ``BldFile1``: OpenFAST 3 and later drop the parentheses of indexed labels."""
    match = re.fullmatch(r"(\w+)\((\d+)\)", label)
    return (label, f"{match.group(1)}{match.group(2)}") if match else (label,)


def _find(lines: list[str], label: str) -> tuple[str, int] | None:
    """The first token and 0-based line of the line whose second token is ``label`` (either spelling)."""
    names = _spellings(label)
    for k, line in enumerate(lines):
        tokens = line.split()
        if len(tokens) >= 2 and tokens[1] in names:
            return tokens[0], k
    return None


def _scalar(lines: list[str], name: str, label: str, path: str) -> tuple[float, int]:
    """The value of the line whose second token is ``label`` (ElastoDyn's 'value  Label - text')."""
    found = _find(lines, label)
    if found is None:
        raise InvalidInputError(f"{name}", path, f"an ElastoDyn file with a {label} line (not found)")
    return _number(found[0], f"{path}:{found[1] + 1}", label), found[1]


def _optional_scalar(lines: list[str], label: str, path: str, default: float = 0.0) -> float:
    found = _find(lines, label)
    return default if found is None else _number(found[0], f"{path}:{found[1] + 1}", label)


def _kind(lines: list[str]) -> str:
    """``main``, ``blade``, ``tower`` or ``unknown``: by the labels an ElastoDyn file of each kind must have."""
    if _find(lines, "NBlInpSt") is not None:
        return "blade"
    if _find(lines, "NTwInpSt") is not None:
        return "tower"
    if _find(lines, "TipRad") is not None or _find(lines, "BldFile(1)") is not None:
        return "main"
    return "unknown"


def _refuse_kind(lines: list[str], name: str, field: str, wanted: str) -> None:
    """One error naming the option to use when a file of another kind is given to ``field``."""
    kind = _kind(lines)
    if kind in ("unknown", wanted):
        return
    use = {"main": "--elastodyn", "blade": "--blade", "tower": "the tower file's own command"}[kind]
    raise InvalidInputError(
        field, name, f"an ElastoDyn {wanted} file: this looks like an ElastoDyn {kind} file, use {use}"
    )


def read_blade_file(path: str | os.PathLike[str], *, field: str = "--blade") -> BladeFile:
    """Read an ElastoDyn blade file (columns by header name, PitchAxis optional); ``field`` names
    the option or key that gave the path, in the message if it cannot be read.

    Every number is checked; a mistake raises InvalidInputError naming ``path:line``.

    Parameters
    ----------
    path
        The blade file.
    field
        The option or key named in a read error.

    Returns
    -------
    BladeFile
        Its columns and adjustment factors, as given.

    Examples
    --------
    >>> from pretwist.datasets import nrel_5mw
    >>> blade = read_blade_file(nrel_5mw().blade)  # the NREL 5-MW blade shipped with pretwist
    >>> float(blade.flap[0]), float(blade.twist_deg[0])
    (18110000000.0, 13.308)
    """
    name, lines = _read_text(path, field)
    _refuse_kind(lines, name, field, "blade")
    stations, at = _scalar(lines, "--blade", "NBlInpSt", name)
    if stations != int(stations) or not 2 <= stations <= 10_000:
        raise InvalidInputError(f"{name}:{at + 1}", stations, "NBlInpSt: a whole number of stations from 2 to 10000")
    count = int(stations)
    adjust = {label: _scalar(lines, "--blade", label, name) for label in ("AdjBlMs", "AdjFlSt", "AdjEdSt")}
    for label, (value, k) in adjust.items():
        if not (0 < value < math.inf):
            raise InvalidInputError(f"{name}:{k + 1}", value, f"{label}: a positive factor")
    header, columns = _header(lines, name)
    first = header + 2  # the line after the units line
    data = _station_table(lines, name, columns, first, count, at)
    _check_stations(lines, name, data, first, count, at)
    damping = _damping(lines, name)
    polynomials, polynomial_lines = _polynomials(lines, name)
    return BladeFile(
        path=name, fraction=data["BlFract"], twist_deg=data["StrcTwst"], mass=data["BMassDen"],
        flap=data["FlpStff"], edge=data["EdgStff"], adjust_mass=adjust["AdjBlMs"][0],
        adjust_flap=adjust["AdjFlSt"][0], adjust_edge=adjust["AdjEdSt"][0],
        polynomials=polynomials, polynomial_lines=polynomial_lines, damping_percent=damping,
    )  # fmt: skip


def _header(lines: list[str], name: str) -> tuple[int, list[str]]:
    """The 0-based line of the station table's header (the one naming BlFract) and its column names."""
    header = next((k for k, line in enumerate(lines) if "BlFract" in line.split()), None)
    if header is None:
        raise InvalidInputError("--blade", name, "an ElastoDyn blade file with a BlFract header (not found)")
    columns = lines[header].split()
    for required in _REQUIRED:
        if required not in columns:
            raise InvalidInputError(
                f"{name}:{header + 1}",
                " ".join(columns),
                f"a {required} column (the header names {', '.join(_REQUIRED)})",
            )
    return header, columns


def _station_table(
    lines: list[str], name: str, columns: list[str], first: int, count: int, at: int
) -> dict[str, FloatArray]:
    """The ``count`` station rows from line ``first``, by column name; ``at`` is the NBlInpSt line."""
    rows = []
    for k in range(first, first + count):
        # a line of dashes, a label or the end of the file: the table is shorter than NBlInpSt says
        ended = k >= len(lines) or not any(_NUMBER.match(t) for t in lines[k].split())
        if ended:
            end = "the file ends" if k >= len(lines) else f"line {k + 1} is {lines[k].strip()[:40]!r}"
            raise InvalidInputError(
                f"{name}:{at + 1}",
                count,
                f"NBlInpSt: the number of station rows below the header; the table has {k - first} station rows "
                f"({end})",
            )
        tokens = lines[k].split()
        if len(tokens) < len(columns):
            raise InvalidInputError(
                f"{name}:{k + 1}", lines[k].strip(), f"{len(columns)} numbers ({' '.join(columns)})"
            )
        rows.append([_number(t, f"{name}:{k + 1}", columns[j]) for j, t in enumerate(tokens[: len(columns)])])
    table = np.array(rows)
    return {c: table[:, j] for j, c in enumerate(columns)}


def _check_stations(lines: list[str], name: str, data: dict[str, FloatArray], first: int, count: int, at: int) -> None:
    """BlFract rises strictly from 0 to 1 over exactly NBlInpSt rows, and the mass and stiffnesses are positive."""
    fraction = data["BlFract"]
    bad = np.nonzero(np.diff(fraction) <= 0)[0]
    if bad.size:
        k = first + int(bad[0]) + 1
        raise InvalidInputError(f"{name}:{k + 1}", float(fraction[bad[0] + 1]), "BlFract must increase strictly")
    after = first + count
    more = lines[after].split() if after < len(lines) else []
    if abs(fraction[-1] - 1) > 1e-9 and more and _NUMBER.match(more[0]):
        raise InvalidInputError(  # the table goes on below the last row read
            f"{name}:{at + 1}", count, f"NBlInpSt: the number of station rows; line {after + 1} is a station row too"
        )
    if abs(fraction[0]) > 1e-9 or abs(fraction[-1] - 1) > 1e-9:
        k = first if abs(fraction[0]) > 1e-9 else first + count - 1
        raise InvalidInputError(f"{name}:{k + 1}", float(fraction[k - first]), "BlFract must run from 0 to 1")
    for column, what in (("BMassDen", "mass"), ("FlpStff", "flap stiffness"), ("EdgStff", "edge stiffness")):
        values = data[column]
        if np.any(~np.isfinite(values) | (values <= 0)):
            i = int(np.argmax(~np.isfinite(values) | (values <= 0)))
            raise InvalidInputError(f"{name}:{first + i + 1}", float(values[i]), f"{column}: a positive {what}")


def _damping(lines: list[str], name: str) -> tuple[float, float, float]:
    """BldFlDmp(1), BldFlDmp(2) and BldEdDmp(1) in percent of critical (0 where absent), each in [0, 100)."""
    flap1, flap2, edge1 = (_optional_scalar(lines, label, name) for label in _DAMPING)
    damping = (flap1, flap2, edge1)
    for label, value in zip(_DAMPING, damping, strict=True):
        if not 0 <= value < 100:
            located = _find(lines, label)
            where = f"{name}:{located[1] + 1}" if located else name
            raise InvalidInputError(where, value, f"{label}: a damping ratio in percent of critical, 0 to 100")
    return damping


def _polynomials(lines: list[str], name: str) -> tuple[dict[str, tuple[float, ...]], dict[str, tuple[int, ...]]]:
    """The coefficients c2 … c6 of each mode-shape block, and the 0-based line of each."""
    polynomials: dict[str, tuple[float, ...]] = {}
    polynomial_lines: dict[str, tuple[int, ...]] = {}
    for block in POLYNOMIAL_BLOCKS:
        found = [_scalar(lines, "--blade", f"{block}({power})", name) for power in range(2, 7)]
        polynomials[block] = tuple(v for v, _ in found)
        polynomial_lines[block] = tuple(k for _, k in found)
    return polynomials, polynomial_lines


@dataclass(frozen=True, kw_only=True)
class MainFile:
    """What pretwist reads of an ElastoDyn main file (:func:`read_main_file`).

    Examples
    --------
    >>> from pretwist.datasets import nrel_5mw
    >>> read_main_file(nrel_5mw().main).length  # TipRad - HubRad
    61.5
    """

    path: str
    tip_radius: float  # TipRad [m]
    hub_radius: float  # HubRad [m]
    precone_deg: float  # PreCone(1) [deg]
    rotor_speed_rpm: float  # RotSpeed [rpm]
    blade_file: str  # BldFile(1), resolved against the main file's directory
    tower_file: str | None = None  # TwrFile, resolved likewise (None where the file names none)

    @property
    def length(self) -> float:
        """The blade length TipRad − HubRad [m]."""
        return self.tip_radius - self.hub_radius


def _named_file(lines: list[str], name: str, label: str) -> tuple[Path, str, str] | None:
    """The path that the line ``label`` names, resolved beside the main file (``../`` included):
    (resolved path, the path as written, ``file:line``)."""
    found = _find(lines, label)
    if found is None:
        return None
    written = found[0].strip("\"'")
    return (Path(name).parent / written).resolve(), written, f"{name}:{found[1] + 1}"


def read_main_file(path: str | os.PathLike[str], *, field: str = "--elastodyn") -> MainFile:
    """Read TipRad, HubRad, PreCone(1), RotSpeed, BldFile(1) and TwrFile of an ElastoDyn main file.

    Both spellings of indexed labels are read: ``BldFile(1)`` and ``PreCone(1)`` (FAST 8,
    OpenFAST 2) and ``BldFile1`` and ``PreCone1`` (OpenFAST 3 and later).  File names are
    resolved beside the main file, ``../`` included.

    Parameters
    ----------
    path
        The ElastoDyn main (``*_ElastoDyn.dat``) file.
    field
        The option or key named in a read error.

    Returns
    -------
    MainFile
        TipRad, HubRad, PreCone(1), RotSpeed and the resolved BldFile(1) and TwrFile.

    Examples
    --------
    >>> from pretwist.datasets import nrel_5mw
    >>> main = read_main_file(nrel_5mw().main)
    >>> main.length, main.hub_radius, main.precone_deg, main.rotor_speed_rpm
    (61.5, 1.5, -2.5, 12.1)
    >>> Path(main.blade_file).name, Path(main.tower_file).name
    ('NRELOffshrBsline5MW_Blade.dat', 'NRELOffshrBsline5MW_Onshore_ElastoDyn_Tower.dat')
    """
    name, lines = _read_text(path, field)
    _refuse_kind(lines, name, field, "main")
    tip, k_tip = _scalar(lines, field, "TipRad", name)
    hub, _ = _scalar(lines, field, "HubRad", name)
    if not (0 <= hub < tip < math.inf):
        raise InvalidInputError(f"{name}:{k_tip + 1}", tip, f"TipRad: larger than HubRad = {hub:g}")
    precone = _optional_scalar(lines, "PreCone(1)", name)
    if not abs(precone) < 90:
        raise InvalidInputError(name, precone, "PreCone(1): a cone angle in degrees, between -90 and 90")
    speed = _optional_scalar(lines, "RotSpeed", name)
    if not 0 <= speed < 1e6:
        raise InvalidInputError(name, speed, "RotSpeed: a rotor speed in rpm, 0 or more")
    blade = _named_file(lines, name, "BldFile(1)")
    if blade is None:
        raise InvalidInputError(field, name, "an ElastoDyn main file with a BldFile(1) or BldFile1 line (not found)")
    if not blade[0].is_file():
        raise InvalidInputError(blade[2], blade[1], f"BldFile(1): an existing blade file ({blade[0]} is missing)")
    tower = _named_file(lines, name, "TwrFile")
    return MainFile(
        path=name, tip_radius=tip, hub_radius=hub, precone_deg=precone, rotor_speed_rpm=speed,
        blade_file=str(blade[0]), tower_file=None if tower is None else str(tower[0]),
    )  # fmt: skip


def blade_beam(blade: BladeFile, length: float, *, twist: bool = True, field: str = "--length") -> tuple[Beam, Scaling]:
    """The principal beam of a blade file of ``length`` m, with the adjustment factors applied.

    B1 = AdjFlSt·FlpStff / EI_ref, B2 = AdjEdSt·EdgStff / EI_ref, M = AdjBlMs·BMassDen / m_ref,
    θ = StrcTwst in radians (zero with ``twist=False``), all piecewise linear in ξ = BlFract,
    with EI_ref and m_ref the adjusted root values.

    Parameters
    ----------
    blade
        A blade file, as read by :func:`read_blade_file`.
    length
        The blade length in metres (TipRad − HubRad).
    twist
        Keep the structural twist StrcTwst (False drops it, as ElastoDyn's own modes do).
    field
        The option or key that gave the length, named if it is refused.

    Returns
    -------
    (Beam, Scaling)
        The dimensionless beam, carrying its scaling (``beam.scaling``, so its modes have
        ``frequencies_hz``), and the SI scaling of its reference quantities.

    Examples
    --------
    >>> from pretwist.datasets import nrel_5mw
    >>> beam, scaling = blade_beam(read_blade_file(nrel_5mw().blade), 61.5)
    >>> round(float(scaling.rigidity) / 1e9, 5), float(beam.section(np.array([0.0])).M[0])
    (18.11, 1.0)
    """
    if isinstance(length, bool) or not isinstance(length, int | float) or not (0 < length < math.inf):
        raise InvalidInputError(field, length, "the blade length in metres, positive")
    flap = blade.adjust_flap * blade.flap
    edge = blade.adjust_edge * blade.edge
    mass = blade.adjust_mass * blade.mass
    try:
        scaling = Scaling(length=float(length), rigidity=float(flap[0]), mass=float(mass[0]))
    except InvalidInputError as exc:  # a length whose powers overflow: name what gave it
        raise InvalidInputError(field if exc.field == "beam.length" else exc.field, exc.value, exc.allowed) from None
    xi = blade.fraction.copy()
    xi[0], xi[-1] = 0.0, 1.0
    theta = np.deg2rad(blade.twist_deg) if twist else np.zeros_like(xi)
    beam = Beam.principal(
        B1={"xi": xi, "value": scaling.rigidity_ratio(flap)},
        B2={"xi": xi, "value": scaling.rigidity_ratio(edge)},
        twist={"xi": xi, "value": theta},
        M={"xi": xi, "value": scaling.mass_ratio(mass)},
    )
    return beam.with_scaling(scaling), scaling


def mode_polynomial(x: FloatArray, shape: FloatArray) -> tuple[FloatArray, float]:
    """ElastoDyn's mode-shape polynomial: c2 … c6 with Σ c = 1, fitted to ``shape`` at ``x``.

    The shape is normalised to 1 at the tip (x = 1) and fitted in least squares by
    Σₖ cₖ xᵏ, k = 2 … 6, under the constraint Σ cₖ = 1 (so the polynomial is 1 at the
    tip, and its value and slope vanish at the root, as ElastoDyn's cantilever shapes
    do).  Returns the coefficients and the residual, max |shape/shape(1) − polynomial|
    over ``x``.

    Parameters
    ----------
    x
        Span fractions of the samples.
    shape
        The mode's displacement at ``x``, normalised or not.

    Returns
    -------
    (coefficients, residual)
        The five coefficients of x²..x⁶ (summing to 1) and the largest deviation from the shape.

    Examples
    --------
    >>> x = np.linspace(0.0, 1.0, 11)
    >>> c, r = mode_polynomial(x, 2 * x**2 + 2 * x**6)
    >>> (np.round(c, 12) + 0.0).tolist(), r < 1e-14
    ([0.5, 0.0, 0.0, 0.0, 0.5], True)
    """
    tip = float(shape[-1])
    largest = float(np.max(np.abs(shape)))
    if x[-1] != 1.0 or not math.isfinite(tip) or abs(tip) <= 1e-12 * largest or largest == 0.0:
        raise InvalidInputError("mode", tip, "a mode shape with a non-zero tip displacement")
    y = shape / tip
    powers = np.arange(2, 7)
    A = x[:, None] ** powers[None, :]
    # eliminate c6 = 1 − (c2 + … + c5): (A[:, :4] − A[:, 4:]) c = y − x⁶
    reduced = A[:, :4] - A[:, 4:5]
    c, *_ = np.linalg.lstsq(reduced, y - A[:, 4], rcond=None)
    coefficients = np.append(c, 1.0 - np.sum(c))
    residual = float(np.max(np.abs(A @ coefficients - y)))
    return coefficients, residual


def polynomial_text(blade: BladeFile, polynomials: dict[str, FloatArray]) -> list[str]:
    """The lines of the blade file with the mode-shape blocks in ``polynomials`` replaced, every
    other character (line endings included) as in the file.

    Parameters
    ----------
    blade
        The blade file, as read by :func:`read_blade_file`.
    polynomials
        New coefficients (c2..c6) by block name; blocks not given keep the file's.

    Returns
    -------
    list of str
        The file's lines, each with its line ending.

    Examples
    --------
    >>> from pretwist.datasets import nrel_5mw
    >>> blade = read_blade_file(nrel_5mw().blade)
    >>> lines = polynomial_text(blade, {"BldEdgSh": np.array([1.0, 0.0, 0.0, 0.0, 0.0])})
    >>> lines[blade.polynomial_lines["BldEdgSh"][0]].split()[:2]
    ['1.0000000E+00', 'BldEdgSh(2)']
    """
    _, lines = _read_text(blade.path, "--blade")
    lines = list(lines)
    for block, numbers in polynomials.items():
        for k, value in zip(blade.polynomial_lines[block], numbers, strict=True):
            line = lines[k]
            match = re.match(r"^(\s*)(\S+)(.*)$", line, flags=re.S)
            assert match is not None
            # the number keeps its right edge, so the labels stay where they were
            lines[k] = f"{value:.7E}".rjust(len(match.group(1)) + len(match.group(2))) + match.group(3)
    return lines


def write_polynomials(blade: BladeFile, polynomials: dict[str, FloatArray], out: str | Path) -> None:
    """A copy of the blade file with the three mode-shape blocks replaced, nothing else changed
    (:func:`polynomial_text`); written to a temporary file beside ``out`` and renamed.

    Parameters
    ----------
    blade
        The blade file, as read by :func:`read_blade_file`.
    polynomials
        New coefficients (c2..c6) by block name.
    out
        The file to write (never half-written: a temporary file is renamed onto it).

    Examples
    --------
    >>> import tempfile
    >>> from pretwist.datasets import nrel_5mw
    >>> blade = read_blade_file(nrel_5mw().blade)
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     write_polynomials(blade, {"BldFl1Sh": np.array([0.5, 0.5, 0.0, 0.0, 0.0])}, Path(folder) / "new.dat")
    ...     read_blade_file(Path(folder) / "new.dat").polynomials["BldFl1Sh"]
    (0.5, 0.5, 0.0, 0.0, 0.0)
    """
    from .output import write_atomically

    data = "".join(polynomial_text(blade, polynomials)).encode("utf-8")

    def write(tmp: Path) -> None:
        tmp.write_bytes(data)

    write_atomically(out, write)
