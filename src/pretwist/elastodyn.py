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

from ._values import freeze_arrays
from .beam import Beam
from .errors import InvalidInputError
from .units import Scaling

__all__ = ["BladeFile", "read_blade_file", "read_main_file", "blade_beam", "mode_polynomial", "POLYNOMIAL_BLOCKS"]

FloatArray = NDArray[np.float64]

#: The three mode-shape blocks of a blade file, each BlockName(2) … BlockName(6).
POLYNOMIAL_BLOCKS: tuple[str, ...] = ("BldFl1Sh", "BldFl2Sh", "BldEdgSh")
_REQUIRED = ("BlFract", "StrcTwst", "BMassDen", "FlpStff", "EdgStff")
_MAX_BYTES = 16 * 1024 * 1024
_NUMBER = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)([eEdD][+-]?\d+)?$")


@dataclass(frozen=True, kw_only=True)
class BladeFile:
    """The contents of an ElastoDyn blade file, as given (before the adjustment factors).

    Examples
    --------
    >>> NREL_BLADE = Path(__file__).parents[3] / "shared" / "data" / "NRELOffshrBsline5MW_Blade.dat"
    >>> blade = read_blade_file(NREL_BLADE)
    >>> blade.fraction.size, blade.adjust_mass
    (49, 1.04536)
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
    try:
        text = p.read_text(encoding="utf-8", errors="replace")
    except OSError as exc:
        raise InvalidInputError(what, name, f"a readable file ({exc.strerror})") from None
    return name, text.splitlines(keepends=True)


def _number(token: str, where: str, what: str) -> float:
    if not _NUMBER.match(token):
        raise InvalidInputError(where, token, f"a number for {what}")
    return float(token.replace("d", "e").replace("D", "E"))


def _scalar(lines: list[str], name: str, label: str, path: str) -> tuple[float, int]:
    """The value of the line whose second token is ``label`` (ElastoDyn's 'value  Label - text')."""
    for k, line in enumerate(lines):
        tokens = line.split()
        if len(tokens) >= 2 and tokens[1] == label:
            return _number(tokens[0], f"{path}:{k + 1}", label), k
    raise InvalidInputError(f"{name}", path, f"an ElastoDyn file with a {label} line (not found)")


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
    >>> NREL_BLADE = Path(__file__).parents[3] / "shared" / "data" / "NRELOffshrBsline5MW_Blade.dat"
    >>> blade = read_blade_file(NREL_BLADE)  # the NREL 5-MW blade of ../shared/data
    >>> float(blade.flap[0]), float(blade.twist_deg[0])
    (18110000000.0, 13.308)
    """
    name, lines = _read_text(path, field)
    stations, at = _scalar(lines, "--blade", "NBlInpSt", name)
    if stations != int(stations) or not 2 <= stations <= 10_000:
        raise InvalidInputError(f"{name}:{at + 1}", stations, "NBlInpSt: a whole number of stations from 2 to 10000")
    count = int(stations)
    adjust = {label: _scalar(lines, "--blade", label, name) for label in ("AdjBlMs", "AdjFlSt", "AdjEdSt")}
    for label, (value, k) in adjust.items():
        if not (0 < value < math.inf):
            raise InvalidInputError(f"{name}:{k + 1}", value, f"{label}: a positive factor")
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
    first = header + 2  # the line after the units line
    rows = []
    for k in range(first, first + count):
        if k >= len(lines):
            raise InvalidInputError(
                f"{name}:{k + 1}", "end of file", f"{count} station rows (NBlInpSt); the file ends after {k - first}"
            )
        tokens = lines[k].split()
        if len(tokens) < len(columns):
            raise InvalidInputError(
                f"{name}:{k + 1}", lines[k].strip(), f"{len(columns)} numbers ({' '.join(columns)})"
            )
        rows.append([_number(t, f"{name}:{k + 1}", columns[j]) for j, t in enumerate(tokens[: len(columns)])])
    table = np.array(rows)
    data = {c: table[:, j] for j, c in enumerate(columns)}
    fraction = data["BlFract"]
    bad = np.nonzero(np.diff(fraction) <= 0)[0]
    if bad.size:
        k = first + int(bad[0]) + 1
        raise InvalidInputError(f"{name}:{k + 1}", float(fraction[bad[0] + 1]), "BlFract must increase strictly")
    if abs(fraction[0]) > 1e-9 or abs(fraction[-1] - 1) > 1e-9:
        k = first if abs(fraction[0]) > 1e-9 else first + count - 1
        raise InvalidInputError(f"{name}:{k + 1}", float(fraction[k - first]), "BlFract must run from 0 to 1")
    for column, what in (("BMassDen", "mass"), ("FlpStff", "flap stiffness"), ("EdgStff", "edge stiffness")):
        values = data[column]
        if np.any(~np.isfinite(values) | (values <= 0)):
            i = int(np.argmax(~np.isfinite(values) | (values <= 0)))
            raise InvalidInputError(f"{name}:{first + i + 1}", float(values[i]), f"{column}: a positive {what}")
    polynomials: dict[str, tuple[float, ...]] = {}
    polynomial_lines: dict[str, tuple[int, ...]] = {}
    for block in POLYNOMIAL_BLOCKS:
        found = [_scalar(lines, "--blade", f"{block}({power})", name) for power in range(2, 7)]
        polynomials[block] = tuple(v for v, _ in found)
        polynomial_lines[block] = tuple(k for _, k in found)
    return BladeFile(
        path=name, fraction=fraction, twist_deg=data["StrcTwst"], mass=data["BMassDen"],
        flap=data["FlpStff"], edge=data["EdgStff"], adjust_mass=adjust["AdjBlMs"][0],
        adjust_flap=adjust["AdjFlSt"][0], adjust_edge=adjust["AdjEdSt"][0],
        polynomials=polynomials, polynomial_lines=polynomial_lines,
    )  # fmt: skip


@dataclass(frozen=True, kw_only=True)
class MainFile:
    """What pretwist reads of an ElastoDyn main file."""

    path: str
    tip_radius: float
    hub_radius: float
    precone_deg: float
    rotor_speed_rpm: float
    blade_file: str  # resolved against the main file's directory

    @property
    def length(self) -> float:
        return self.tip_radius - self.hub_radius


def read_main_file(path: str | os.PathLike[str]) -> MainFile:
    """Read TipRad, HubRad, PreCone(1), RotSpeed and BldFile(1) of an ElastoDyn main file.

    Parameters
    ----------
    path
        The ElastoDyn main (``*_ElastoDyn.dat``) file.

    Returns
    -------
    MainFile
        TipRad, HubRad, PreCone(1), RotSpeed and the resolved BldFile(1).

    Examples
    --------
    >>> NREL_BLADE = Path(__file__).parents[3] / "shared" / "data" / "NRELOffshrBsline5MW_Blade.dat"
    >>> main = read_main_file(NREL_BLADE.with_name("NRELOffshrBsline5MW_Onshore_ElastoDyn.dat"))
    >>> main.length, main.hub_radius, main.precone_deg, main.rotor_speed_rpm
    (61.5, 1.5, -2.5, 12.1)
    """
    name, lines = _read_text(path, "--elastodyn")
    tip, k_tip = _scalar(lines, "--elastodyn", "TipRad", name)
    hub, _ = _scalar(lines, "--elastodyn", "HubRad", name)
    if not (0 <= hub < tip < math.inf):
        raise InvalidInputError(f"{name}:{k_tip + 1}", tip, f"TipRad: larger than HubRad = {hub:g}")
    precone = _optional_scalar(lines, "PreCone(1)", name)
    speed = _optional_scalar(lines, "RotSpeed", name)
    blade = None
    for k, line in enumerate(lines):
        tokens = line.split()
        if len(tokens) >= 2 and tokens[1] == "BldFile(1)":
            blade = tokens[0].strip("\"'")
            where = f"{name}:{k + 1}"
            break
    if blade is None:
        raise InvalidInputError("--elastodyn", name, "an ElastoDyn main file with a BldFile(1) line (not found)")
    resolved = Path(name).parent / blade
    if not resolved.is_file():
        raise InvalidInputError(where, blade, f"BldFile(1): an existing blade file ({resolved} is missing)")
    return MainFile(
        path=name, tip_radius=tip, hub_radius=hub, precone_deg=precone, rotor_speed_rpm=speed,
        blade_file=str(resolved),
    )  # fmt: skip


def _optional_scalar(lines: list[str], label: str, path: str) -> float:
    for k, line in enumerate(lines):
        tokens = line.split()
        if len(tokens) >= 2 and tokens[1] == label:
            return _number(tokens[0], f"{path}:{k + 1}", label)
    return 0.0


def blade_beam(blade: BladeFile, length: float, *, twist: bool = True) -> tuple[Beam, Scaling]:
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

    Returns
    -------
    (Beam, Scaling)
        The dimensionless beam and the SI scaling of its reference quantities.

    Examples
    --------
    >>> NREL_BLADE = Path(__file__).parents[3] / "shared" / "data" / "NRELOffshrBsline5MW_Blade.dat"
    >>> beam, scaling = blade_beam(read_blade_file(NREL_BLADE), 61.5)
    >>> round(float(scaling.rigidity) / 1e9, 5), float(beam.section(np.array([0.0])).M[0])
    (18.11, 1.0)
    """
    if isinstance(length, bool) or not isinstance(length, int | float) or not (0 < length < math.inf):
        raise InvalidInputError("--length", length, "the blade length in metres, positive")
    flap = blade.adjust_flap * blade.flap
    edge = blade.adjust_edge * blade.edge
    mass = blade.adjust_mass * blade.mass
    scaling = Scaling(length=float(length), rigidity=float(flap[0]), mass=float(mass[0]))
    xi = blade.fraction.copy()
    xi[0], xi[-1] = 0.0, 1.0
    theta = np.deg2rad(blade.twist_deg) if twist else np.zeros_like(xi)
    beam = Beam.principal(
        B1={"xi": xi, "value": flap / scaling.rigidity},
        B2={"xi": xi, "value": edge / scaling.rigidity},
        twist={"xi": xi, "value": theta},
        M={"xi": xi, "value": mass / scaling.mass},
    )
    return beam, scaling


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
    if x[-1] != 1.0 or abs(tip) < 1e-12 * float(np.max(np.abs(shape))):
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


def write_polynomials(blade: BladeFile, polynomials: dict[str, FloatArray], out: str | Path) -> None:
    """A copy of the blade file with the three mode-shape blocks replaced, nothing else changed;
    written to a temporary file beside ``out`` and renamed."""
    from ._cli_support import write_atomically

    _, lines = _read_text(blade.path, "--blade")
    lines = list(lines)
    for block, numbers in polynomials.items():
        for k, value in zip(blade.polynomial_lines[block], numbers, strict=True):
            line = lines[k]
            match = re.match(r"^(\s*)(\S+)(.*)$", line, flags=re.S)
            assert match is not None
            # the number keeps its right edge, so the labels stay where they were
            lines[k] = f"{value:.7E}".rjust(len(match.group(1)) + len(match.group(2))) + match.group(3)
    text = "".join(lines)

    def write(tmp: Path) -> None:
        tmp.write_text(text, encoding="utf-8")

    write_atomically(out, write)
