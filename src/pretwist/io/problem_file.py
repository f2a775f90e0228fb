"""Problem files: TOML in, validated immutable values out.

A problem file is data.  Every table and key is checked against the known
schema; an unknown or misspelt key, a value of the wrong kind, or an
inadmissible law raises :class:`~pretwist.errors.InvalidInputError` naming the
field (``beam.B1``, ``ends.beta[3]``, ...).  Expressions are parsed by the
whitelist of :mod:`pretwist.model.expressions`, never evaluated as code.

::

    [beam]
    B1 = "1 - 0.1*xi"          # or Byy, Bzz, Byz
    B2 = "100*(1 - 0.1*xi)**3"
    twist = "pi*xi"            # radians
    M = "1 - 0.1*xi"           # optional, default 1
    [ends]
    beta = [inf, inf, inf, inf, 0, 0, 0, 0]   # or: left = "clamped", right = "free"

A blade that twists and stretches (:class:`~pretwist.model.coupling.CoupledSection`) adds its
laws in the same units: ``torsion`` G = GJ/EI_ref, ``flap_inertia`` and ``edge_inertia`` (over
m_ref L²), and optionally ``axial`` A = EA L²/EI_ref, ``inertial_twist`` (radians),
``cg_offset`` and ``tension_offset`` (over L); [ends] then takes ``torsion = [root, tip]`` and
``axial = [root, tip]``, the springs on the twist Φ and the axial U, and [[ends.mass]]
``inertia_torsion``, an end body's rotary inertia about the beam's axis.

Each law is a number, an expression string in ``xi``, or a table
``{ xi = [...], value = [...] }``, read piecewise linear (as the blade codes
read stations) unless it says ``interpolation = "pchip"``, or the [beam]
table sets ``interpolation`` for all its tables.  ``left`` and
``right`` are a restraint name (clamped, free, hinged, sliding) for both
planes, or a table ``{ z = "...", y = "..." }`` for each plane.
"""

from __future__ import annotations

import math
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .._numbers import MAX_SQUARABLE, number_array, refuse_huge_integers
from ..defaults import HARMONIC_TOLERANCE, MODE_TOLERANCE, TRANSIENT_TOLERANCE
from ..errors import InvalidInputError
from ..model.beam import Beam
from ..model.coupling import CoupledSection
from ..model.ends import Ends, Restraint
from ..model.excitation import Excitation, HarmonicLoads, HarmonicPoint, InitialConditions, PointLoad
from ..model.rotation import EndMass, Rotation
from ..model.timefunctions import as_time_function
from ..responses.damping import FamilyDamping, is_damped
from ..units import Scaling

if TYPE_CHECKING:
    from ..responses.problems import HarmonicProblem, ModalProblem, TransientProblem

__all__ = ["Problem", "load_problem", "parse_problem"]

_SECTIONS = {"beam", "ends", "title", "excitation", "initial", "damping", "harmonic", "rotation"}
_ROTATION_KEYS = {"speed", "rpm", "hub_radius", "precone", "precone_deg"}
#: The laws of a blade that twists and stretches, as :meth:`CoupledSection.of` takes them
#: (dimensionless: G = GJ/EI_ref, A = EA L²/EI_ref, inertias over m_ref L², offsets over L).
COUPLED_BEAM_KEYS = (
    "torsion", "flap_inertia", "edge_inertia", "axial", "inertial_twist", "cg_offset", "tension_offset",
)  # fmt: skip
#: The laws a coupled beam cannot do without.
COUPLED_REQUIRED = ("torsion", "flap_inertia", "edge_inertia")
_BEAM_KEYS = {
    "B1", "B2", "twist", "M", "Byy", "Bzz", "Byz", "interpolation", "foundation", "tension", *COUPLED_BEAM_KEYS,
}  # fmt: skip
#: The springs on the twist Φ and on the axial U of a coupled beam, [root, tip], in both unit systems.
FIELD_SPRINGS = ("torsion", "axial")
_ENDS_KEYS = {"beta", "left", "right", *FIELD_SPRINGS}
_EXCITATION_KEYS = {"F", "Fstar", "P", "Q", "point"}
_POINT_KEYS = {"at", "P", "Q"}
_INITIAL_KEYS = {"W0", "V0", "W0_rate", "V0_rate"}
_DAMPING_KEYS = {"zeta"}
_HARMONIC_KEYS = {"omega", "F", "Fstar", "P", "Q", "point"}


@dataclass(frozen=True, kw_only=True)
class Problem:
    """A validated problem: the beam, and whatever else the file gives.

    ``excitation``, ``initial`` and ``damping`` come from the [excitation],
    [initial] and [damping] tables (absent tables give no load, rest, and ζ = 0, except for a
    beam read from an ElastoDyn blade file, whose BldFlDmp and BldEdDmp give the damping of its
    flap and edge modes: :class:`~pretwist.responses.damping.FamilyDamping`).

    Examples
    --------
    >>> p = parse_problem({"beam": {"Byy": 1, "Bzz": 1}, "ends": {"left": "clamped", "right": "free"}})
    >>> p.ends == Ends.from_restraints(left="clamped", right="free"), p.scaling is None
    (True, True)
    """

    beam: Beam
    ends: Ends | None
    title: str = ""
    excitation: Excitation = field(default_factory=Excitation)
    initial: InitialConditions = field(default_factory=InitialConditions)
    damping: float | tuple[float, ...] | FamilyDamping = 0.0
    omega: float | None = None
    harmonic: HarmonicLoads = field(default_factory=HarmonicLoads)
    #: The SI scaling of a problem given in SI units (None for a dimensionless one).
    scaling: Scaling | None = None

    def require_omega(self) -> float:
        if self.omega is None:
            raise InvalidInputError("harmonic.omega", None, "this command needs [harmonic] omega = ... (>= 0)")
        return self.omega

    def require_ends(self) -> Ends:
        if self.ends is None:
            raise InvalidInputError("ends", None, "this command needs an [ends] table (beta = [...] or left/right)")
        return self.ends

    def modal_problem(self, count: int, *, method: str = "galerkin", tolerance: float = MODE_TOLERANCE) -> ModalProblem:
        """The modes of this beam with its ends, as a typed problem."""
        from ..responses.problems import ModalProblem

        return ModalProblem(beam=self.beam, ends=self.require_ends(), count=count, method=method, tolerance=tolerance)

    def harmonic_problem(
        self, *, method: str = "direct", tolerance: float = HARMONIC_TOLERANCE, modes: int | None = None,
        eigensolver: str = "galerkin", mode_tolerance: float = MODE_TOLERANCE,
    ) -> HarmonicProblem:  # fmt: skip
        """[harmonic] as a typed problem.  Modal damping exists only in the modal series
        (Eqs. 61–63), so a damped problem uses it whatever ``method`` says."""
        from ..responses.problems import HarmonicProblem

        return HarmonicProblem(
            beam=self.beam, ends=self.require_ends(), omega=self.require_omega(), loads=self.harmonic,
            method="modal" if is_damped(self.damping) else method, damping=self.damping, tolerance=tolerance,
            modes=modes, eigensolver=eigensolver, mode_tolerance=mode_tolerance,
        )  # fmt: skip

    def transient_problem(
        self, tau: tuple[float, ...], *, tolerance: float = TRANSIENT_TOLERANCE, modes: int | None = None,
        eigensolver: str = "galerkin", mode_tolerance: float = MODE_TOLERANCE,
    ) -> TransientProblem:  # fmt: skip
        """[excitation], [initial] and [damping] at the instants ``tau`` (dimensionless), as a typed problem."""
        from ..responses.problems import TransientProblem

        return TransientProblem(
            beam=self.beam, ends=self.require_ends(), excitation=self.excitation, tau=tau, initial=self.initial,
            damping=self.damping, modes=modes, tolerance=tolerance, eigensolver=eigensolver,
            mode_tolerance=mode_tolerance,
        )  # fmt: skip


def load_problem(path: str | Path, *, with_ends: bool = True) -> Problem:
    """Read and validate a problem file; ``with_ends=False`` ignores any [ends] table.

    Parameters
    ----------
    path
        The TOML problem file.
    with_ends
        Read the [ends] table (False ignores it).

    Returns
    -------
    Problem

    Examples
    --------
    >>> import tempfile
    >>> path = Path(tempfile.mkdtemp()) / "p.toml"
    >>> _ = path.write_text('[beam]\\nByy = 1\\nBzz = 4\\n[ends]\\nleft = "clamped"\\nright = "free"\\n')
    >>> import numpy as np
    >>> load_problem(path).beam.Bzz(np.array([0.5]))
    array([4.])
    """
    return parse_problem(read_problem_data(path), with_ends=with_ends, base=Path(path).parent)


def read_problem_data(path: str | Path) -> dict[str, Any]:
    """The parsed TOML of a problem file, not yet validated; every way the file cannot be read
    is an InvalidInputError naming it (``pretwist sweep`` reads its files here too)."""
    p = Path(path)
    try:
        text = _read_bounded(p).decode("utf-8")
    except FileNotFoundError:
        raise InvalidInputError("problem", str(path), "no such file") from None
    except IsADirectoryError:
        raise InvalidInputError("problem", str(path), "a problem file, not a directory") from None
    except UnicodeDecodeError:
        raise InvalidInputError("problem", str(path), "a UTF-8 TOML text file") from None
    except OSError as exc:
        raise InvalidInputError("problem", str(path), f"a readable file ({exc.strerror})") from None
    try:
        data = tomllib.loads(text)
    except ValueError as exc:  # TOMLDecodeError, or an integer of more than 4300 digits
        raise InvalidInputError("problem", str(path), f"valid TOML ({exc})") from None
    refuse_huge_integers(data)  # a 400-digit integer, before any reader calls float() on it
    return data


#: The largest problem file read (a table of 1e5 stations is a few MiB).
MAX_PROBLEM_BYTES = 64 * 2**20


def _read_bounded(path: Path) -> bytes:
    """The bytes of a regular file of at most :data:`MAX_PROBLEM_BYTES`; a FIFO, a device
    (``/dev/zero``) or a directory is refused before it is opened, so nothing blocks."""
    import stat

    mode = path.stat().st_mode
    if stat.S_ISDIR(mode):
        raise IsADirectoryError(str(path))
    if not stat.S_ISREG(mode):
        raise InvalidInputError("problem", str(path), "a regular file (not a FIFO, socket or device)")
    with path.open("rb") as handle:
        data = handle.read(MAX_PROBLEM_BYTES + 1)
    if len(data) > MAX_PROBLEM_BYTES:
        raise InvalidInputError("problem", str(path), f"a file of at most {MAX_PROBLEM_BYTES // 2**20} MiB")
    return data


def parse_problem(data: Mapping[str, Any], *, with_ends: bool = True, base: Path | None = None) -> Problem:
    """Validate a problem given as a mapping (the parsed TOML).

    A ``[beam]`` with ``units = "SI"`` is read by :mod:`pretwist.io.si`, and its loads, inputs
    and initial conditions are translated to the dimensionless tables, then validated by the
    same readers as a dimensionless file's.

    Parameters
    ----------
    data
        The parsed TOML.
    with_ends
        Read the [ends] table (False ignores it).
    base
        The folder that relative file names (tables, series) are read from.

    Returns
    -------
    Problem

    Examples
    --------
    >>> p = parse_problem({"beam": {"units": "SI", "length": 2.0, "EI1": 4.2e4, "EI2": 1.68e5, "mass": 15.7}})
    >>> p.scaling.length, round(float(p.scaling.hertz(1.0)), 6)  # Λ = 1 is 1/(2π √(m L⁴/EI)) Hz
    (2.0, 2.057951)
    """
    if "sweep" in data:
        raise InvalidInputError("sweep", "[sweep]", "a problem file with a [sweep] table is run by 'pretwist sweep'")
    refuse_huge_integers(data)
    _check_keys(data, _SECTIONS, "problem", "a top-level table")
    if "beam" not in data:
        raise InvalidInputError("beam", None, "a problem needs a [beam] table")
    beam_table = _table(data["beam"], "beam")
    title = data.get("title", "")
    if not isinstance(title, str):
        raise InvalidInputError("title", title, "a string")
    beam, ends, scaling, deck_damping, sections = _beam_and_ends(data, beam_table, with_ends, base)
    beam = _with_operation(beam, data, scaling)
    excitation = _parse_excitation(_table(sections.get("excitation", {}), "excitation"), base)
    initial = _parse_initial(_table(sections.get("initial", {}), "initial"))
    damping: float | tuple[float, ...] | FamilyDamping = _parse_damping(_table(data.get("damping", {}), "damping"))
    if "damping" not in data and deck_damping is not None:  # a deck's own ratios, unless [damping] says otherwise
        damping = deck_damping
    omega, harmonic = _parse_harmonic(_table(sections.get("harmonic", {}), "harmonic"))
    return Problem(
        beam=beam, ends=ends, title=title, excitation=excitation, initial=initial,
        damping=damping, omega=omega, harmonic=harmonic, scaling=scaling,
    )  # fmt: skip


def _beam_and_ends(
    data: Mapping[str, Any], beam_table: Mapping[str, Any], with_ends: bool, base: Path | None
) -> tuple[Beam, Ends | None, Scaling | None, FamilyDamping | None, Mapping[str, Any]]:
    """The beam and ends (None without an [ends] table or ``with_ends``), with the SI scaling, a deck's
    damping and the sections read in the dimensionless form (translated from SI, or ``data``)."""
    if "units" in beam_table:
        return _si_beam_and_ends(data, beam_table, with_ends, base)
    beam = _parse_beam(beam_table)
    given = with_ends and "ends" in data
    ends = _parse_ends({k: v for k, v in _table(data["ends"], "ends").items() if k != "mass"}) if given else None
    if ends is not None:
        check_field_springs(beam, ends, "torsion, flap_inertia and edge_inertia", "axial")
    return beam, ends, None, None, data


def _si_beam_and_ends(
    data: Mapping[str, Any], beam_table: Mapping[str, Any], with_ends: bool, base: Path | None
) -> tuple[Beam, Ends | None, Scaling | None, FamilyDamping | None, Mapping[str, Any]]:
    """:func:`_beam_and_ends` of a ``units = "SI"`` beam, read by :mod:`pretwist.io.si`."""
    from .si import parse_si_beam, parse_si_ends, si_sections

    if beam_table["units"] != "SI":
        raise InvalidInputError("beam.units", beam_table["units"], '"SI" (or no units: the dimensionless form)')
    beam, scaling, deck_damping = parse_si_beam(beam_table, base)
    given = with_ends and "ends" in data
    ends_table = {k: v for k, v in _table(data["ends"], "ends").items() if k != "mass"} if given else {}
    ends = parse_si_ends(ends_table, scaling, _spring, _parse_ends, with_field_springs) if given else None
    if ends is not None:
        check_field_springs(beam, ends, "GJ, flap_inertia and edge_inertia", "EA")
    return beam, ends, scaling, deck_damping, si_sections(data, scaling)


def check_field_springs(beam: Beam, ends: Ends, twist_laws: str, axial_law: str) -> None:
    """Refuse springs on the twist (``ends.torsion``) of a beam in bending only, and on the axial
    motion (``ends.axial``) of one without an axial rigidity: a spring on a field the beam does
    not have would be dropped unread.  ``twist_laws`` and ``axial_law`` name the laws as the
    file's unit system spells them."""
    if ends.torsion is not None and beam.coupled is None:
        raise InvalidInputError(
            "ends.torsion", list(ends.torsion), f"springs on the twist need a beam that twists (give {twist_laws})"
        )
    if ends.axial is not None and (beam.coupled is None or not beam.coupled.has_axial):
        raise InvalidInputError(
            "ends.axial", list(ends.axial), f"springs on the axial motion need a beam that stretches (give {axial_law})"
        )


def _with_operation(beam: Beam, data: Mapping[str, Any], scaling: Scaling | None) -> Beam:
    """``beam`` with the end masses of [[ends.mass]] and the rotation of [rotation], if any."""
    if "ends" in data:
        for mass in _parse_end_masses(_table(data["ends"], "ends"), scaling, beam.is_coupled):
            beam = replace(beam, end_masses=(*beam.end_masses, mass))
    rotation = _parse_rotation(_table(data.get("rotation", {}), "rotation"), scaling)
    if rotation is not None:
        beam = beam.rotating(rotation.speed, hub_radius=rotation.hub_radius, precone=rotation.precone)
    return beam


_MASS_KEYS = {"at", "mass", "inertia", "inertia_W", "inertia_V", "inertia_torsion", "offset", "products"}
#: ``at = "root"`` and ``at = "tip"`` name the ends in both unit systems (ξ = 0 and ξ = 1)
_END_NAMES = {"root": 0.0, "tip": 1.0}


def _parse_end_masses(table: Mapping[str, Any], scaling: Scaling | None, coupled: bool) -> list[EndMass]:
    """[[ends.mass]]: ``at`` ("root" or "tip", or 0 or 1; in SI, 0 or the length in metres), ``mass`` μ = m/(ρA(0)L)
    and ``inertia`` j = J/(ρA(0)L³) for both planes, or ``inertia_W`` and ``inertia_V``, and, on
    a beam that twists (``coupled``), ``inertia_torsion`` about its axis, over ρA(0)L³ too; in
    SI, kg and kg m².  A rigid body's ``offset = [x, y, z]`` places its centre of mass off the
    end of the axis (along the span, V and W; over L, in SI metres) and ``products = [xy, yz, zx]``
    are its products of inertia ∫ x y dm, ... about that centre (over ρA(0)L³, in SI kg m²); the
    inertias are then about the centre too (:class:`~pretwist.model.rotation.EndMass`)."""
    raw = table.get("mass", [])
    if not isinstance(raw, list):
        raise InvalidInputError("ends.mass", raw, "an array of tables [[ends.mass]]")
    out = []
    for k, entry in enumerate(raw, start=1):
        where = f"ends.mass[{k}]"
        entry = _table(entry, where)
        _check_keys(entry, _MASS_KEYS, where, "an end mass")
        if "inertia" in entry and ("inertia_W" in entry or "inertia_V" in entry):
            raise InvalidInputError(f"{where}.inertia", entry["inertia"], "give inertia, or inertia_W and inertia_V")
        at = entry.get("at")
        if at is None:
            raise InvalidInputError(f"{where}.at", None, 'an end mass needs its end: at = "root" or "tip" (or 0 or 1)')
        if isinstance(at, str):
            if at not in _END_NAMES:
                raise InvalidInputError(f"{where}.at", at, 'an end: "root" or "tip" (or a number)')
            at = _END_NAMES[at]
        elif scaling is not None and isinstance(at, int | float) and not isinstance(at, bool):
            at = float(scaling.station(at)) if at != 0 else 0.0
            at = 1.0 if abs(at - 1.0) < 1e-12 else at
        values = {}
        for key in ("mass", "inertia", "inertia_W", "inertia_V", "inertia_torsion"):
            v = entry.get(key, 0.0)
            if isinstance(v, bool) or not isinstance(v, int | float) or not 0 <= v < math.inf:
                raise InvalidInputError(f"{where}.{key}", v, "a finite number >= 0" + (" (SI)" if scaling else ""))
            values[key] = float(v)
        if values["inertia_torsion"] != 0 and not coupled:
            raise InvalidInputError(
                f"{where}.inertia_torsion", entry["inertia_torsion"],
                "a rotary inertia about the beam's axis needs a beam that twists (give its torsion laws)",
            )  # fmt: skip
        mass, inertia_W, inertia_V, inertia_torsion = (
            values["mass"], values["inertia"] or values["inertia_W"], values["inertia"] or values["inertia_V"],
            values["inertia_torsion"],
        )  # fmt: skip
        offset, products = (_triple(entry.get(key, [0, 0, 0]), f"{where}.{key}") for key in ("offset", "products"))
        if scaling is not None and any(abs(r) > scaling.length for r in offset):
            raise InvalidInputError(
                f"{where}.offset", entry["offset"],
                f"three numbers [x, y, z] in metres, each within the length {scaling.length:g} m",
            )  # fmt: skip
        if scaling is not None:  # SI: kg, kg m^2 and m
            mass, inertia_W, inertia_V, inertia_torsion = (
                scaling.end_mass(mass), scaling.end_inertia(inertia_W), scaling.end_inertia(inertia_V),
                scaling.end_inertia(inertia_torsion),
            )  # fmt: skip
            offset = (offset[0] / scaling.length, offset[1] / scaling.length, offset[2] / scaling.length)
            products = (
                scaling.end_inertia(products[0]), scaling.end_inertia(products[1]), scaling.end_inertia(products[2])
            )
        try:
            out.append(
                EndMass(
                    at=at, mass=mass, inertia_W=inertia_W, inertia_V=inertia_V, inertia_torsion=inertia_torsion,
                    offset=offset, products=products,
                )  # fmt: skip
            )
        except InvalidInputError as exc:
            key = exc.field.split(".")[-1]
            raise InvalidInputError(f"{where}.{key}", entry.get(key, exc.value), exc.allowed) from None  # as written
    return out


def _triple(value: object, where: str) -> tuple[float, float, float]:
    """Three finite numbers [x, y, z], as a tuple, or the refusal naming ``where``."""
    if not (
        isinstance(value, list) and len(value) == 3
        and all(isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v) for v in value)
    ):  # fmt: skip
        raise InvalidInputError(where, value, "three finite numbers [x, y, z]")
    return float(value[0]), float(value[1]), float(value[2])


def _parse_rotation(table: Mapping[str, Any], scaling: Scaling | None) -> Rotation | None:
    """[rotation]: ``speed`` η (dimensionless; in SI ``speed`` in rad/s or ``rpm``), ``hub_radius``
    δ (over L; in SI in metres), ``precone`` (radians) or ``precone_deg``."""
    if not table:
        return None
    _check_keys(table, _ROTATION_KEYS, "rotation", "a rotation setting")
    if "rpm" in table and scaling is None:
        raise InvalidInputError("rotation.rpm", table["rpm"], "rpm needs an SI problem; give the dimensionless speed")
    if "rpm" in table and "speed" in table:
        raise InvalidInputError("rotation.rpm", table["rpm"], "give speed or rpm, not both")
    if "precone" in table and "precone_deg" in table:
        raise InvalidInputError("rotation.precone", table["precone"], "give precone (rad) or precone_deg, not both")
    values = {}
    for key in ("speed", "rpm", "hub_radius", "precone", "precone_deg"):
        if key in table:
            v = table[key]
            if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(float(v)):
                raise InvalidInputError(f"rotation.{key}", v, "a finite number")
            values[key] = float(v)
    speed = values.get("speed", 0.0)
    hub = values.get("hub_radius", 0.0)
    if scaling is not None:  # SI: rad/s or rpm, and metres
        speed = scaling.eta(values["rpm"]) if "rpm" in values else float(scaling.omega(speed))
        hub = scaling.hub_radius(hub)
    for key, value in (("rpm" if "rpm" in values else "speed", values.get("rpm", values.get("speed", 0.0))),
                       ("hub_radius", values.get("hub_radius", 0.0))):  # fmt: skip
        if value < 0:
            raise InvalidInputError(f"rotation.{key}", value, "a rotor speed and a hub radius are >= 0")
    precone = math.radians(values["precone_deg"]) if "precone_deg" in values else values.get("precone", 0.0)
    return Rotation(speed=speed, hub_radius=hub, precone=precone)


def _parse_harmonic(table: Mapping[str, Any]) -> tuple[float | None, HarmonicLoads]:
    _check_keys(table, _HARMONIC_KEYS, "harmonic", "a harmonic setting")
    _numeric_tables(table, "harmonic")
    omega = table.get("omega")
    if omega is not None and (
        isinstance(omega, bool) or not isinstance(omega, int | float) or not 0 <= omega < math.inf
    ):
        raise InvalidInputError("harmonic.omega", omega, "the excitation frequency must be a finite number >= 0")
    if omega is not None and omega > MAX_SQUARABLE:  # the solvers square it
        raise InvalidInputError("harmonic.omega", omega, f"an excitation frequency from 0 to {MAX_SQUARABLE:g}")
    for name in ("F", "Fstar"):
        if not isinstance(table.get(name, {}), Mapping):
            raise InvalidInputError(f"harmonic.{name}", table[name], "a table of amplitudes: { 2 = 0.01 }")
    points = [
        HarmonicPoint(at=point["at"], P=point.get("P", 0.0), Q=point.get("Q", 0.0))
        for _, point in _point_tables(table, "harmonic")
    ]
    loads = HarmonicLoads.of(
        F=table.get("F", {}), Fstar=table.get("Fstar", {}), P=table.get("P", 0.0), Q=table.get("Q", 0.0),
        points=tuple(points),
    )  # fmt: skip
    return (None if omega is None else float(omega)), loads


def _parse_excitation(table: Mapping[str, Any], base: Path | None) -> Excitation:
    _check_keys(table, _EXCITATION_KEYS, "excitation", "an excitation")
    boundary = {}
    for name in ("F", "Fstar"):
        values = table.get(name, {})
        if not isinstance(values, Mapping):
            raise InvalidInputError(f"excitation.{name}", values, 'a table of inputs: { 6 = "0.01*tau**2" }')
        # series files resolve against the problem file's folder
        boundary[name] = {
            k: as_time_function(v, field_name=f"excitation.{name}.{k}", base=base) for k, v in values.items()
        }
    points = []
    for where, point in _point_tables(table, "excitation"):
        at = point["at"]
        if isinstance(at, bool) or not isinstance(at, int | float) or not 0.0 <= float(at) <= 1.0:
            raise InvalidInputError(f"{where}.at", at, "a station in [0, 1]")
        points.append(
            PointLoad(
                at=float(at),
                P=as_time_function(point.get("P", 0.0), field_name=f"{where}.P", base=base),
                Q=as_time_function(point.get("Q", 0.0), field_name=f"{where}.Q", base=base),
            )
        )
    return Excitation.of(
        F=boundary["F"],
        Fstar=boundary["Fstar"],
        P=table.get("P", 0.0),
        Q=table.get("Q", 0.0),
        points=tuple(points),
    )


def _point_tables(table: Mapping[str, Any], section: str) -> list[tuple[str, Mapping[str, Any]]]:
    """The [[section.point]] tables, each checked for known keys and a station 'at'."""
    raw = table.get("point", [])
    if not isinstance(raw, list):
        raise InvalidInputError(f"{section}.point", raw, f"an array of tables [[{section}.point]]")
    out = []
    for k, point in enumerate(raw, start=1):
        where = f"{section}.point[{k}]"
        point = _table(point, where)
        _check_keys(point, _POINT_KEYS, where, "a point load")
        if "at" not in point:
            raise InvalidInputError(f"{where}.at", None, "a point load needs its station 'at' in [0, 1]")
        out.append((where, point))
    return out


def _parse_initial(table: Mapping[str, Any]) -> InitialConditions:
    _check_keys(table, _INITIAL_KEYS, "initial", "an initial condition")
    _numeric_tables(table, "initial")
    return InitialConditions.of(**{k: table[k] for k in _INITIAL_KEYS if k in table})


def _parse_damping(table: Mapping[str, Any]) -> float | tuple[float, ...]:
    _check_keys(table, _DAMPING_KEYS, "damping", "a damping setting")
    zeta = table.get("zeta", 0.0)
    values = zeta if isinstance(zeta, list) else [zeta]
    for v in values:
        if isinstance(v, bool) or not isinstance(v, int | float) or not (0.0 <= float(v) < 1.0):
            raise InvalidInputError("damping.zeta", zeta, "modal damping ratios in [0, 1), one value or one per mode")
    return tuple(float(v) for v in values) if isinstance(zeta, list) else float(zeta)


def _parse_beam(table: Mapping[str, Any]) -> Beam:
    _check_keys(table, _BEAM_KEYS, "beam", "a beam law")
    _numeric_tables(table, "beam")
    fixed = {"Byy", "Bzz", "Byz"} & set(table)
    principal = {"B1", "B2", "twist"} & set(table)
    if fixed and principal:
        raise InvalidInputError(
            "beam", sorted(fixed | principal), "give either Byy, Bzz, Byz or B1, B2, twist, not both"
        )
    mass = table.get("M", 1.0)
    rule = table.get("interpolation", "linear")
    coupled = [key for key in COUPLED_BEAM_KEYS if key in table]
    if coupled and fixed:
        raise InvalidInputError(
            f"beam.{coupled[0]}", table[coupled[0]],
            "a beam that twists is given by its principal rigidities B1, B2 and twist, not Byy, Bzz, Byz "
            "(its offsets lie along the chord, their axis)",
        )  # fmt: skip
    if principal or coupled:
        for key in ("B1", "B2"):
            if key not in table:
                raise InvalidInputError(f"beam.{key}", None, "B1 and B2 are both required")
        beam = Beam.principal(
            B1=table["B1"], B2=table["B2"], twist=table.get("twist", 0.0), M=mass, interpolation=rule,
            foundation=table.get("foundation"),
            tension=table.get("tension"),
        )  # fmt: skip
        return beam.with_coupling(_coupled_section(table, coupled, rule)) if coupled else beam
    for key in ("Byy", "Bzz"):
        if key not in table:
            raise InvalidInputError(f"beam.{key}", None, "give Byy and Bzz (Byz defaults to 0), or B1 and B2")
    return Beam.fixed_frame(
        Byy=table["Byy"], Bzz=table["Bzz"], Byz=table.get("Byz", 0.0), M=mass, interpolation=rule,
        foundation=table.get("foundation"),
        tension=table.get("tension"),
    )  # fmt: skip


def _coupled_section(table: Mapping[str, Any], given: list[str], rule: Any) -> CoupledSection:
    """The :class:`CoupledSection` of the dimensionless laws ``given`` (keys of [beam])."""
    for key in COUPLED_REQUIRED:
        if key not in table:
            raise InvalidInputError(
                f"beam.{key}", None,
                "a beam that twists needs torsion (GJ/EI_ref), flap_inertia and edge_inertia (over m_ref L^2) "
                f"(it gave {', '.join(given)})",
            )  # fmt: skip
    return CoupledSection.of(interpolation=rule, **{key: table[key] for key in given})


def _parse_ends(table: Mapping[str, Any]) -> Ends:
    _check_keys(table, _ENDS_KEYS, "ends", "an end restraint")
    restraints = {k: v for k, v in table.items() if k not in FIELD_SPRINGS}
    return with_field_springs(_parse_restraints(restraints), table, _spring)


def with_field_springs(
    ends: Ends, table: Mapping[str, Any], spring: Any, scale: Mapping[str, Any] | None = None
) -> Ends:
    """``ends`` with [ends] ``torsion = [root, tip]`` and ``axial = [root, tip]``, the springs on
    the twist Φ and the axial U of a coupled beam (0 to inf; ``scale`` maps each name to the
    conversion of a finite SI spring, N m/rad and N/m)."""
    for name in FIELD_SPRINGS:
        if name not in table:
            continue
        pair = table[name]
        if not isinstance(pair, list) or len(pair) != 2:
            unit = {"torsion": " (N m/rad in SI)", "axial": " (N/m in SI)"}[name] if scale else ""
            raise InvalidInputError(f"ends.{name}", pair, f"two spring constants [root, tip] in [0, inf]{unit}")
        values = [float(spring(v, f"ends.{name}[{k}]")) for k, v in enumerate(pair, start=1)]
        if scale is not None:
            values = [v if math.isinf(v) else float(scale[name](v)) for v in values]
        ends = replace(ends, **{name: (values[0], values[1])})
    return ends


def _parse_restraints(table: Mapping[str, Any]) -> Ends:
    """The β1..β8 of [ends]: ``beta = [...]``, or ``left`` and ``right`` restraints."""
    if "beta" in table:
        if "left" in table or "right" in table:
            raise InvalidInputError("ends", sorted(table), "give either beta = [...] or left/right, not both")
        beta = table["beta"]
        if not isinstance(beta, list) or len(beta) != 8:
            raise InvalidInputError("ends.beta", beta, "a list of eight spring constants in [0, inf]")
        values = [_spring(b, f"ends.beta[{i}]") for i, b in enumerate(beta, start=1)]
        return Ends(beta=tuple(values))
    if "left" not in table or "right" not in table:
        raise InvalidInputError("ends", sorted(table), "give beta = [...] or both left and right")
    lz, ly = _restraint_pair(table["left"], "ends.left")
    rz, ry = _restraint_pair(table["right"], "ends.right")
    return Ends.from_restraints(left=lz, right=rz, left_y=ly, right_y=ry)


def _restraint_pair(value: Any, field_name: str) -> tuple[Restraint, Restraint]:
    if isinstance(value, Mapping):
        _check_keys(value, {"z", "y"}, field_name, "a bending plane")
        missing = {"z", "y"} - set(value)
        if missing:
            raise InvalidInputError(field_name, dict(value), "give the restraint of both planes, z and y")
        return (
            Restraint.parse(value["z"], field_name=f"{field_name}.z"),
            Restraint.parse(value["y"], field_name=f"{field_name}.y"),
        )
    r = Restraint.parse(value, field_name=field_name)
    return r, r


def _spring(value: Any, field_name: str) -> float:
    if isinstance(value, str) and value.strip().lower() in ("inf", "infinity"):
        return math.inf
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise InvalidInputError(field_name, value, "a spring constant is a number in [0, inf]")
    v = float(value)
    if math.isnan(v) or v < 0:
        raise InvalidInputError(field_name, value, "a spring constant must lie in [0, inf]")
    return v


def _numeric_tables(section: Mapping[str, Any], where: str) -> None:
    """The stations and values of every table law in ``section`` are lists of numbers: a string,
    a quoted number, a nested list or NaN is refused naming its key and position, as the SI
    reader refuses them (:func:`pretwist._numbers.number_array`)."""
    for key, law in section.items():
        if isinstance(law, Mapping):
            for name in ("xi", "value"):
                if name in law:
                    number_array(law[name], f"{where}.{key}.{name}")
        elif isinstance(law, list) and law and all(isinstance(pair, list) for pair in law):  # [[xi, value], ...]
            for k, pair in enumerate(law, start=1):
                number_array(pair, f"{where}.{key}[{k}]")


def _table(value: Any, field_name: str) -> Mapping[str, Any]:
    if not isinstance(value, Mapping):
        raise InvalidInputError(field_name, value, "a TOML table")
    return value


def _check_keys(table: Mapping[str, Any], allowed: set[str], where: str, what: str) -> None:
    for key in table:
        if key not in allowed:
            name = key if where == "problem" else f"{where}.{key}"
            raise InvalidInputError(name, table[key], f"unknown key; {what} is one of {', '.join(sorted(allowed))}")
