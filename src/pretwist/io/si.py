"""SI problem files: ``[beam] units = "SI"`` with laws in the span coordinate x [m].

The laws are converted to the paper's dimensionless form by :class:`~pretwist.units.Scaling`
(reference: the flapwise rigidity and the mass per length at the root):

* ``EI1``, ``EI2`` [N m²] (flapwise and edgewise), or ``E`` [Pa] with ``I1``, ``I2`` [m⁴];
* ``mass`` [kg/m], or ``rho`` [kg/m³] with ``area`` [m²];
* ``twist`` [rad] or ``twist_deg`` [deg];
* for a blade that twists and stretches (:mod:`pretwist.model.coupling`): ``GJ`` [N m²],
  ``flap_inertia``, ``edge_inertia`` [kg m], and optionally ``EA`` [N], ``inertial_twist`` [rad]
  or ``inertial_twist_deg``, ``cg_offset`` and ``tension_offset`` [m, from the elastic axis];
* ``table = "blade.csv"``: a CSV with a header naming span position and properties, with
  units in brackets (``x [m]``, ``EI1 [N m^2]``, ``twist [deg]``) or in ``[beam.units_of]``;
  the coupled laws are columns of the same names (``GJ [N m^2]``, ``EA [N]``,
  ``flap_inertia [kg m]``, ``edge_inertia [kg m]``, ``inertial_twist [deg]``, ``cg_offset [m]``,
  ``tension_offset [m]``), and a key of ``[beam]`` replaces the column of its name;
* or ``elastodyn = "blade.dat"``: an OpenFAST ElastoDyn blade file, with ``length`` (TipRad −
  HubRad) and ``structural_twist = false`` to drop StrcTwst.

Each law is a number, an expression in ``x`` (whitelisted, never evaluated as code), or a
table ``{ x = [...], value = [...] }``.  An expression in x becomes the expression in ξ
``(text with x → (xi*L)) / reference``, so it keeps comparing and pickling by its text.
End springs are in N/m and N m/rad: ``beta = [...]`` or by name, ``root.flap_rotation``,
``tip.edge_translation``, ... (flap is W, the z plane; edge is V, the y plane); a coupled blade's
springs on its twist, ``torsion = [root, tip]`` [N m/rad], and on its axial motion,
``axial = [root, tip]`` [N/m], or by name, ``root.torsion``, ``tip.axial``.
"""

from __future__ import annotations

import csv
import io
import math
import tokenize
from collections.abc import Mapping
from dataclasses import replace
from pathlib import Path
from typing import Any, cast

import numpy as np

from .._numbers import MAX_SQUARABLE, as_float, number_array
from ..errors import InvalidInputError
from ..model.beam import Beam
from ..model.coupling import CoupledSection
from ..model.ends import BOUNDARY_QUANTITIES, Ends, QuantityKind
from ..model.expressions import parse_expression
from ..responses.damping import FamilyDamping
from ..units import Scaling

FloatArray = np.ndarray

SI_BEAM_KEYS = {
    "units", "length", "EI1", "EI2", "E", "I1", "I2", "mass", "rho", "area", "twist", "twist_deg",
    "table", "interpolation", "elastodyn", "structural_twist",
    *("GJ", "EA", "flap_inertia", "edge_inertia", "inertial_twist", "inertial_twist_deg", "cg_offset",
      "tension_offset"),
}  # fmt: skip
#: The SI laws of torsion, extension and the offsets (a coupled blade, :mod:`pretwist.model.coupling`):
#: each key, the CoupledSection law it becomes, and what it is divided by (of EI_ref, m_ref, L).
_COUPLED = {
    "GJ": ("torsion", "N m^2"), "EA": ("axial", "N"), "flap_inertia": ("flap_inertia", "kg m"),
    "edge_inertia": ("edge_inertia", "kg m"), "inertial_twist": ("inertial_twist", "rad"),
    "inertial_twist_deg": ("inertial_twist", "deg"), "cg_offset": ("cg_offset", "m"),
    "tension_offset": ("tension_offset", "m"),
}  # fmt: skip
#: The keys of a beam read from an OpenFAST ElastoDyn blade file.
_ELASTODYN_KEYS = {"units", "length", "elastodyn", "structural_twist"}

#: Span-position column names of a CSV table, with what they measure.
_SPAN_COLUMNS = {"x": "length", "span": "length", "r": "length", "xi": "fraction", "BlFract": "fraction"}
#: The columns of a coupled blade's laws: the SI keys of :data:`_COUPLED`, in the units of their
#: headers (``inertial_twist [deg]`` for degrees, as ``twist [deg]``).
_COUPLED_COLUMNS = ("GJ", "EA", "flap_inertia", "edge_inertia", "inertial_twist", "cg_offset", "tension_offset")
#: Property column names and the quantity each is.
_PROPERTY_COLUMNS = {
    "EI1": "EI1", "flap_stiffness": "EI1", "FlpStff": "EI1",
    "EI2": "EI2", "edge_stiffness": "EI2", "EdgStff": "EI2",
    "mass": "mass", "BMassDen": "mass",
    "twist": "twist", "StrcTwst": "twist",
    **{name: name for name in _COUPLED_COLUMNS},
}  # fmt: skip
#: Units each quantity may be given in, and the factor to SI.
_UNITS: dict[str, dict[str, float]] = {
    "length": {"m": 1.0, "mm": 1e-3, "cm": 1e-2},
    "fraction": {"-": 1.0, "": 1.0},
    "EI1": {"N m^2": 1.0, "Nm^2": 1.0, "N*m^2": 1.0, "N m2": 1.0, "kN m^2": 1e3, "MN m^2": 1e6, "GN m^2": 1e9},
    "mass": {"kg/m": 1.0, "g/m": 1e-3, "t/m": 1e3},
    "twist": {"rad": 1.0, "deg": math.pi / 180},
}
_UNITS["EI2"] = _UNITS["GJ"] = _UNITS["EI1"]
_UNITS["EA"] = {"N": 1.0, "kN": 1e3, "MN": 1e6, "GN": 1e9}
_UNITS["flap_inertia"] = _UNITS["edge_inertia"] = {"kg m": 1.0, "kg*m": 1.0, "kgm": 1.0, "kg m^2/m": 1.0}
_UNITS["cg_offset"] = _UNITS["tension_offset"] = _UNITS["length"]
_UNITS["inertial_twist"] = _UNITS["twist"]
_DEFAULT_UNITS = {
    "length": "m", "fraction": "-", "EI1": "N m^2", "EI2": "N m^2", "mass": "kg/m", "twist": "rad",
    "GJ": "N m^2", "EA": "N", "flap_inertia": "kg m", "edge_inertia": "kg m", "inertial_twist": "rad",
    "cg_offset": "m", "tension_offset": "m",
}  # fmt: skip
#: What each column's values must be (the rest, twist and inertial_twist, may take any sign).
_POSITIVE_COLUMNS = {"EI1", "EI2", "mass", "GJ", "EA"}
_NONNEGATIVE_COLUMNS = {"flap_inertia", "edge_inertia"}
_OFFSET_COLUMNS = {"cg_offset", "tension_offset"}
_DEGREES = "twist in radians, |twist| <= 2 pi (these look like degrees: give twist_deg, or [deg] in the header)"
_SPRINGS = {
    "root.flap_rotation": 1, "root.flap_translation": 2, "root.edge_rotation": 3, "root.edge_translation": 4,
    "tip.flap_rotation": 5, "tip.flap_translation": 6, "tip.edge_rotation": 7, "tip.edge_translation": 8,
}  # fmt: skip
#: A coupled blade's springs by name: (which pair of :class:`Ends`, the end's index in it).
_FIELD_SPRINGS = {"root.torsion": ("torsion", 0), "tip.torsion": ("torsion", 1),
                  "root.axial": ("axial", 0), "tip.axial": ("axial", 1)}  # fmt: skip
#: The keys of an SI [ends] table (besides [[ends.mass]]).
_SI_ENDS_KEYS = {"beta", "left", "right", "root", "tip", "torsion", "axial"}


def _positive(value: Any, field: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not (0 < as_float(value, field) < math.inf):
        raise InvalidInputError(field, value, "a positive, finite number (SI units)")
    return float(value)


def _substituted(text: str, names: Mapping[str, str], field: str) -> str:
    """``text`` with each variable token replaced by its dimensionless spelling (x → (xi*L),
    t → (tau*t_ref)), after the whitelist check in the SI variables; never evaluated."""
    parse_expression(text, variables=tuple(names), field=field)
    try:
        tokens = list(tokenize.generate_tokens(io.StringIO(text).readline))
    except (tokenize.TokenError, SyntaxError):
        raise InvalidInputError(field, text, f"an expression in {', '.join(names)}") from None
    parts = [names.get(t.string, t.string) if t.type == tokenize.NAME else t.string for t in tokens]
    return " ".join(p for p in parts if p.strip())


def _in_xi(text: str, length: float, divide: float, field: str) -> str:
    """The expression ``text`` in x [m] as an expression in ξ, divided by ``divide``."""
    return f"({_substituted(text, {'x': f'(xi*{length!r})'}, field)})/{divide!r}"


class _Law:
    """One SI law before scaling: a number, an expression in x, or stations and values."""

    def __init__(self, value: Any, field: str, length: float, unit: float = 1.0) -> None:
        self.field, self.length, self.unit = field, length, unit
        if isinstance(value, bool):
            raise InvalidInputError(field, value, "a number, an expression in x, or a table {x = [...], value = [...]}")
        if isinstance(value, int | float):
            if not math.isfinite(as_float(value, field)):
                raise InvalidInputError(field, value, "a finite number (SI units)")
            self.kind, self.constant = "constant", float(value) * unit
        elif isinstance(value, str):
            self.kind, self.text, self.unit = "expression", value, unit
            self.expression = parse_expression(value, variables=("x",), field=field)
        elif isinstance(value, Mapping):
            keys = set(value)
            if keys - {"x", "value", "interpolation"} or not {"x", "value"} <= keys:
                raise InvalidInputError(field, dict(value), "a table {x = [...], value = [...]} in metres")
            x = number_array(value["x"], f"{field}.x", what="stations in metres: a list of numbers")
            if x.ndim != 1 or x.size < 2 or np.any(np.diff(x) <= 0) or abs(x[0]) > 1e-12 * length:
                raise InvalidInputError(f"{field}.x", value["x"], "stations in metres, from 0, increasing")
            if abs(x[-1] - length) > 1e-9 * length:
                raise InvalidInputError(f"{field}.x", value["x"], f"stations that end at the length, {length:g} m")
            self.kind, self.x = "table", x
            self.values = number_array(value["value"], f"{field}.value") * unit
            self.interpolation = value.get("interpolation")
            if self.values.shape != x.shape:
                raise InvalidInputError(f"{field}.value", value["value"], f"{x.size} values, one per station")
        else:
            raise InvalidInputError(field, value, "a number, an expression in x, or a table {x = [...], value = [...]}")

    def at_root(self) -> float:
        if self.kind == "constant":
            return self.constant
        if self.kind == "expression":
            return float(self.expression(x=np.array([0.0]))[0]) * self.unit
        return float(self.values[0])

    def sample(self, count: int = 201) -> tuple[FloatArray, FloatArray]:
        """Stations x [m] and the law's SI values there: a table's own stations, else ``count``
        points over the length (for refusals that quote the value as written)."""
        if self.kind == "table":
            return self.x, self.values
        x = np.linspace(0.0, self.length, count)
        if self.kind == "constant":
            return x, np.full_like(x, self.constant)
        return x, np.asarray(self.expression(x=x), dtype=float) * self.unit

    def scaled(self, divide: float) -> object:
        """The law in ξ, divided by ``divide``: what :meth:`Beam.principal` takes."""
        if self.kind == "constant":
            return self.constant / divide
        if self.kind == "expression":
            return _in_xi(self.text, self.length, divide / self.unit, self.field)
        table: dict[str, Any] = {"xi": self.x / self.length, "value": self.values / divide}
        table["xi"][-1] = 1.0
        if self.interpolation is not None:
            table["interpolation"] = self.interpolation
        return table


def _product(a: _Law, b: _Law, field: str) -> _Law:
    """E·I or ρ·A as one law (numbers or tables at the same stations; expressions multiply)."""
    if a.kind == "constant" and b.kind == "constant":
        return _Law(a.constant * b.constant, field, a.length)
    if a.kind == "table" and b.kind == "table" and np.array_equal(a.x, b.x):
        return _Law({"x": a.x, "value": a.values * b.values}, field, a.length)
    texts = [str(f.constant) if f.kind == "constant" else f"({f.text})*{f.unit!r}" for f in (a, b) if f.kind != "table"]
    if len(texts) == 2:
        return _Law(f"{texts[0]}*{texts[1]}", field, a.length)
    raise InvalidInputError(
        field, "a table times another law", "give the product as one law, or both as tables at the same x"
    )


def _elastodyn_beam(
    table: Mapping[str, Any], length: float, base: Path | None
) -> tuple[Beam, Scaling, FamilyDamping | None]:
    """``elastodyn = "blade.dat"`` (beside the problem file), ``length`` = TipRad − HubRad in m, and
    ``structural_twist`` (default true; false drops StrcTwst, as ElastoDyn's own modes do); with
    the file's BldFlDmp(1), BldFlDmp(2) and BldEdDmp(1) (None where all three are 0)."""
    from .elastodyn import blade_beam, read_blade_file

    extra = set(table) - _ELASTODYN_KEYS
    if extra:
        key = sorted(extra)[0]
        allowed = f"a beam read from an ElastoDyn file takes only {', '.join(sorted(_ELASTODYN_KEYS))}"
        raise InvalidInputError(f"beam.{key}", table[key], allowed)
    name, twist = table["elastodyn"], table.get("structural_twist", True)
    if not isinstance(name, str) or not name.strip():
        raise InvalidInputError("beam.elastodyn", name, "the path of an ElastoDyn blade file")
    if not isinstance(twist, bool):
        raise InvalidInputError("beam.structural_twist", twist, "true or false")
    path = Path(name) if base is None or Path(name).is_absolute() else base / name
    blade = read_blade_file(path, field="beam.elastodyn")
    beam, scaling = blade_beam(blade, length, twist=twist, field="beam.length")
    damping = None
    if any(blade.damping_percent):
        damping = FamilyDamping.from_elastodyn(blade.damping_percent, source=f"{Path(name).name} (BldFlDmp, BldEdDmp)")
    return beam, scaling, damping


def parse_si_beam(table: Mapping[str, Any], base: Path | None) -> tuple[Beam, Scaling, FamilyDamping | None]:
    """The beam and scaling of an SI ``[beam]`` table (see the module docstring), and the modal
    damping of an ElastoDyn deck's blade file (None for other beams)."""
    length = _si_length(table)
    if "elastodyn" in table:
        return _elastodyn_beam(table, length, base)
    if "structural_twist" in table:
        raise InvalidInputError("beam.structural_twist", table["structural_twist"], "only with elastodyn = ...")
    laws = _si_laws(table, length, base)
    twist = laws.get("twist")
    in_radians = twist is not None and twist.unit == 1.0  # twist_deg may hold several turns
    if twist is not None and in_radians and twist.kind == "table" and np.max(np.abs(twist.values)) > 2 * math.pi:
        raise InvalidInputError(
            twist.field,
            float(np.max(np.abs(twist.values))),
            "twist in radians, |twist| <= 2 pi (these look like degrees: give twist_deg)",
        )
    rigidity, mass = laws["EI1"].at_root(), laws["mass"].at_root()
    if not (rigidity > 0 and mass > 0):
        raise InvalidInputError(
            "beam.EI1" if rigidity <= 0 else "beam.mass", min(rigidity, mass), "positive at the root (the reference)"
        )
    scaling = Scaling(length=length, rigidity=rigidity, mass=mass)
    beam = _si_principal(table, laws, rigidity, mass)
    if twist is not None and in_radians and twist.kind != "table":
        theta = np.abs(beam.twist(np.linspace(0, 1, 201))) if beam.twist is not None else np.zeros(1)
        if np.max(theta) > 2 * math.pi:
            raise InvalidInputError(
                twist.field,
                float(np.max(theta)),
                "twist in radians, |twist| <= 2 pi (these look like degrees: give twist_deg)",
            )
    return _with_coupling(table, laws, beam, scaling).with_scaling(scaling), scaling, None


def _coupled_laws(table: Mapping[str, Any], length: float) -> dict[str, _Law]:
    """The SI laws of a coupled blade given as keys of ``[beam]``, by their column names
    (``inertial_twist_deg`` becomes ``inertial_twist``, in radians)."""
    if "inertial_twist" in table and "inertial_twist_deg" in table:
        raise InvalidInputError("beam.inertial_twist", table["inertial_twist"], "give it in rad or in deg, not both")
    laws = {}
    for key, (_, unit) in _COUPLED.items():
        if key in table:
            name = "inertial_twist" if key == "inertial_twist_deg" else key
            laws[name] = _Law(table[key], f"beam.{key}", length, unit=math.pi / 180 if unit == "deg" else 1.0)
    return laws


def _with_coupling(table: Mapping[str, Any], si_laws: Mapping[str, _Law], beam: Beam, scaling: Scaling) -> Beam:
    """The beam with the torsion, extension and offsets of ``GJ`` [N m²], ``EA`` [N],
    ``flap_inertia``, ``edge_inertia`` [kg m], ``inertial_twist`` [rad] (or ``_deg``),
    ``cg_offset`` and ``tension_offset`` [m, along the chord from the elastic axis], when given
    (as keys of ``table`` or CSV columns, in ``si_laws``): G = GJ/EI_ref, A = EA L²/EI_ref, the
    inertias over m_ref L², the offsets over L."""
    given = {key: si_laws[key] for key in _COUPLED_COLUMNS if key in si_laws}
    if not given:
        return beam
    missing = [key for key in ("GJ", "flap_inertia", "edge_inertia") if key not in given]
    if missing:
        first = next(iter(given.values()))
        if not first.field.startswith("beam."):  # a CSV column: name it
            raise InvalidInputError(
                first.field, f"without {', '.join(missing)}",
                "a blade that twists needs GJ [N m^2], flap_inertia and edge_inertia [kg m] too, as columns of the "
                "table or keys of [beam]",
            )  # fmt: skip
        raise InvalidInputError(
            f"beam.{missing[0]}", None, f"a blade that twists needs GJ (N m^2), flap_inertia and edge_inertia (kg m) "
            f"(it gave {', '.join(law.field.removeprefix('beam.') for law in given.values())})",
        )  # fmt: skip
    _check_coupled_si(given, scaling.length)
    length, ei, m = scaling.length, scaling.rigidity, scaling.mass
    divide = {"N m^2": ei, "N": ei / length**2, "kg m": m * length**2, "rad": 1.0, "deg": 1.0, "m": length}
    laws: dict[str, object] = {}
    names: dict[str, str] = {}
    for key, si in given.items():
        law, unit = _COUPLED[key]
        laws[law], names[f"beam.{law}"] = si.scaled(divide[unit]), si.field
    try:
        section = CoupledSection.of(interpolation=table.get("interpolation", "linear"), **laws)  # type: ignore[arg-type]
    except InvalidInputError as exc:  # CoupledSection names its laws; the file wrote GJ, EA, ...
        raise _as_written(exc, names) from None
    if section.inertial_twist is not None:
        theta = np.abs(section.inertial_twist(np.linspace(0.0, 1.0, 201)))
        if np.max(theta) > 2 * math.pi:
            raise InvalidInputError(
                given["inertial_twist"].field, float(np.max(theta)),
                "an inertial twist in radians, |twist| <= 2 pi (these look like degrees: give inertial_twist_deg, "
                "or [deg] in the header)",
            )  # fmt: skip
    return beam.with_coupling(section)


def _check_coupled_si(given: Mapping[str, _Law], length: float) -> None:
    """Refuse, with the value as written and where [m], a GJ or EA that is not positive, a
    negative mass inertia and an offset beyond the length: before the scaling, so that the
    message quotes N m², kg m or m, not the dimensionless law (:class:`CoupledSection` checks the
    same bounds again, on the scaled laws)."""
    positive, nonnegative, within = "positive", "nonnegative", "within"
    rules = {
        "GJ": (positive, "positive (N m^2)"), "EA": (positive, "positive (N)"),
        "flap_inertia": (nonnegative, "0 or more (kg m)"), "edge_inertia": (nonnegative, "0 or more (kg m)"),
        "cg_offset": (within, f"within the length, +-{length:g} m"),
        "tension_offset": (within, f"within the length, +-{length:g} m"),
    }  # fmt: skip
    for key, (rule, allowed) in rules.items():
        if key in given:
            x, values = given[key].sample()
            if rule == positive:
                bad = ~(values > 0)
            elif rule == nonnegative:
                bad = ~(values >= 0)
            else:
                bad = ~(np.abs(values) <= length)
            if np.any(bad):
                i = int(np.argmax(bad))
                raise InvalidInputError(given[key].field, f"{values[i]:.6g} at x = {x[i]:.6g} m", allowed)


def _si_length(table: Mapping[str, Any]) -> float:
    """The length [m] of an SI ``[beam]`` table, once its keys are known ones."""
    unknown = set(table) - SI_BEAM_KEYS - {"units_of"}
    if unknown:
        key = sorted(unknown)[0]
        raise InvalidInputError(
            f"beam.{key}", table[key], f"unknown key; an SI beam law is one of {', '.join(sorted(SI_BEAM_KEYS))}"
        )
    if "length" not in table:
        raise InvalidInputError("beam.length", None, 'an SI beam needs its length in metres (units = "SI")')
    return _positive(table["length"], "beam.length")


def _si_laws(table: Mapping[str, Any], length: float, base: Path | None) -> dict[str, _Law]:
    """The SI laws EI1, EI2, mass (required) and twist of a ``[beam]`` table: from its CSV table,
    its own keys, E·I and ρ·A, and twist or twist_deg."""
    laws: dict[str, _Law] = {}
    if "table" in table:
        laws.update(_csv_laws(table["table"], length, base, table.get("units_of", {})))
    laws.update(_coupled_laws(table, length))
    for name in ("EI1", "EI2", "mass"):
        if name in table:
            laws[name] = _Law(table[name], f"beam.{name}", length)
    laws.update(_product_laws(table, length))
    if "twist" in table and "twist_deg" in table:
        raise InvalidInputError("beam.twist", table["twist"], "give twist (rad) or twist_deg (deg), not both")
    if "twist" in table:
        laws["twist"] = _Law(table["twist"], "beam.twist", length)
    if "twist_deg" in table:
        laws["twist"] = _Law(table["twist_deg"], "beam.twist_deg", length, unit=math.pi / 180)
    for name, what in (
        ("EI1", "EI1 (N m^2), or E and I1"),
        ("EI2", "EI2 (N m^2), or E and I2"),
        ("mass", "mass (kg/m), or rho and area"),
    ):
        if name not in laws:
            raise InvalidInputError(f"beam.{name}", None, f"an SI beam needs {what}")
    return laws


def _product_laws(table: Mapping[str, Any], length: float) -> dict[str, _Law]:
    """EI1 = E·I1 and EI2 = E·I2 when ``E`` is given, and mass = ρ·A when ``rho`` is."""
    laws: dict[str, _Law] = {}
    if "E" in table:
        for name in ("I1", "I2"):
            if name not in table:
                raise InvalidInputError(f"beam.{name}", None, "E needs both I1 and I2 (m^4)")
        e = _Law(table["E"], "beam.E", length)
        laws["EI1"] = _product(e, _Law(table["I1"], "beam.I1", length), "beam.EI1")
        laws["EI2"] = _product(e, _Law(table["I2"], "beam.I2", length), "beam.EI2")
    if "rho" in table:
        if "area" not in table:
            raise InvalidInputError("beam.area", None, "rho needs the section area (m^2)")
        laws["mass"] = _product(
            _Law(table["rho"], "beam.rho", length), _Law(table["area"], "beam.area", length), "beam.mass"
        )
    return laws


def _si_principal(table: Mapping[str, Any], laws: Mapping[str, _Law], rigidity: float, mass: float) -> Beam:
    """The dimensionless principal beam of the SI ``laws``, over the root's ``rigidity`` and ``mass``;
    an error names the field as the file wrote it."""
    twist = laws.get("twist")
    try:
        return Beam.principal(
            B1=laws["EI1"].scaled(rigidity), B2=laws["EI2"].scaled(rigidity),
            twist=twist.scaled(1.0) if twist is not None else 0.0, M=laws["mass"].scaled(mass),
            interpolation=table.get("interpolation", "linear"),
        )  # fmt: skip
    except InvalidInputError as exc:  # the dimensionless beam's names, B1 and M, are not what the file says
        named = {"B1": laws["EI1"], "B2": laws["EI2"], "M": laws["mass"], **({"twist": twist} if twist else {})}
        raise _as_written(exc, {f"beam.{k}": law.field for k, law in named.items()}) from None


def _as_written(exc: InvalidInputError, names: Mapping[str, str]) -> InvalidInputError:
    """``exc`` with its field in the SI file's spelling: ``beam.B1.value`` becomes ``beam.EI1.value``
    (``xi`` becomes ``x``), or the CSV column ``blade.csv:EI1``."""
    for inner, written in names.items():
        if exc.field == inner or exc.field.startswith((inner + ".", inner + " ")):
            rest = exc.field[len(inner) :].replace(".xi", ".x", 1)
            return InvalidInputError(written + rest, exc.value, exc.allowed)
    return exc


#: A CSV column: (quantity, name, factor to SI).
_Column = tuple[str, str, float]


def _csv_laws(name: Any, length: float, base: Path | None, units_of: Any) -> dict[str, _Law]:
    """The laws of a CSV table: a header row of names (units in brackets), then numbers."""
    path, rows = _csv_rows(name, base, units_of)
    columns, span = _csv_columns(path, rows[0], units_of)
    data = _csv_numbers(path, rows[1:], columns)
    quantity, _, factor = columns[span]
    x = data[:, span] * (length if quantity == "fraction" else factor)
    bad = np.nonzero(np.diff(x) <= 0)[0]
    if bad.size:
        raise InvalidInputError(
            f"{path}:{int(bad[0]) + 3}", float(data[bad[0] + 1, span]), "span positions must increase strictly"
        )
    laws = {}
    for j, (quantity, label, factor) in enumerate(columns):
        if j == span:
            continue
        values = data[:, j] * factor
        bad, allowed = _column_rule(quantity, values, length)
        if np.any(bad):
            i = int(np.argmax(bad))
            raise InvalidInputError(f"{path}:{i + 2}", float(data[i, j]), f"{label}: {allowed}")
        laws[quantity] = _Law({"x": x, "value": values}, f"{path}:{label}", length)
    return laws


def _column_rule(quantity: str, values: np.ndarray, length: float) -> tuple[np.ndarray, str]:
    """Where a CSV column's SI ``values`` are inadmissible, and what they must be."""
    if quantity in _POSITIVE_COLUMNS:
        return values <= 0, "a positive value"
    if quantity in _NONNEGATIVE_COLUMNS:
        return values < 0, "a value >= 0"
    if quantity in _OFFSET_COLUMNS:
        return np.abs(values) > length, f"an offset from the elastic axis within +-{length:g} m (the span)"
    return np.zeros(values.shape, dtype=bool), "any value"


def _csv_rows(name: Any, base: Path | None, units_of: Any) -> tuple[Path, list[list[str]]]:
    """The CSV file named ``name`` (beside the problem file) and its non-blank rows, at least three."""
    if not isinstance(name, str):
        raise InvalidInputError("beam.table", name, "the name of a CSV file")
    if not isinstance(units_of, Mapping):
        raise InvalidInputError("beam.units_of", units_of, 'a table of column units: { twist = "deg" }')
    path = (base / name) if base is not None and not Path(name).is_absolute() else Path(name)
    if not path.is_file():
        raise InvalidInputError("beam.table", name, f"an existing CSV file ({path} is missing)")
    if path.stat().st_size > 16 * 1024 * 1024:
        raise InvalidInputError("beam.table", name, "a CSV of at most 16 MiB")
    text = path.read_text(encoding="utf-8", errors="replace")
    rows = [r for r in csv.reader(io.StringIO(text)) if r and any(c.strip() for c in r)]
    if len(rows) < 3:
        raise InvalidInputError(f"{path}:1", len(rows), "a header row and at least two stations")
    return path, rows


def _csv_columns(path: Path, header: list[str], units_of: Mapping[str, Any]) -> tuple[list[_Column], int]:
    """The (quantity, name, factor to SI) of each header cell, and the index of the one span column."""
    columns: list[_Column] = []
    span = None
    for j, cell in enumerate(header):
        label, _, unit = cell.strip().partition("[")
        label, unit = label.strip(), unit.rstrip("]").strip()
        quantity = _SPAN_COLUMNS.get(label) or _PROPERTY_COLUMNS.get(label)
        if quantity is None:
            raise InvalidInputError(
                f"{path}:1", cell, f"a known column name ({', '.join([*_SPAN_COLUMNS, *_PROPERTY_COLUMNS])})"
            )
        unit = unit or str(units_of.get(label, _DEFAULT_UNITS[quantity]))
        factors = _UNITS[quantity]
        if unit not in factors:
            raise InvalidInputError(f"{path}:1", cell, f"a unit of {quantity}: {', '.join(u for u in factors if u)}")
        if label in _SPAN_COLUMNS:
            if span is not None:
                raise InvalidInputError(
                    f"{path}:1", cell, f"one span column (column {span + 1}, {header[span].strip()}, is one already)"
                )
            span = j
        else:
            earlier = next((k for k, c in enumerate(columns) if c[0] == quantity and k != span), None)
            if earlier is not None:  # a second EI1 column silently replaced the first
                raise InvalidInputError(
                    f"{path}:1",
                    cell,
                    f"one column per property (column {earlier + 1}, {header[earlier].strip()!r}, is {quantity} "
                    f"already; a second would replace it)",
                )
        columns.append((quantity, label, factors[unit]))
    if span is None:
        raise InvalidInputError(f"{path}:1", ",".join(header), "a span column: x [m] or xi / BlFract (fraction)")
    return columns, span


def _csv_numbers(path: Path, rows: list[list[str]], columns: list[_Column]) -> np.ndarray:
    """The station rows below the header as numbers, one per column, each finite (``path:line`` in errors)."""
    data = np.empty((len(rows), len(columns)))
    for i, row in enumerate(rows, start=2):
        if len(row) != len(columns):
            raise InvalidInputError(f"{path}:{i}", ",".join(row), f"{len(columns)} values, one per column")
        for j, cell in enumerate(row):
            try:
                data[i - 2, j] = float(cell)
            except ValueError:
                raise InvalidInputError(f"{path}:{i}", cell, f"a number in column {columns[j][1]}") from None
            if not math.isfinite(data[i - 2, j]):  # nan, inf, or 1e400
                raise InvalidInputError(f"{path}:{i}", cell.strip(), f"a finite number in column {columns[j][1]}")
    return data


def parse_si_ends(table: Mapping[str, Any], scaling: Scaling, spring: Any, restraints: Any, field_springs: Any) -> Ends:
    """The ends of an SI problem: restraints as usual, and springs in N/m (translation) and
    N m/rad (rotation), as ``beta = [...]`` or by name (``root.flap_rotation = 1e9``); a coupled
    blade's ``torsion = [root, tip]`` [N m/rad] and ``axial = [root, tip]`` [N/m], or
    ``root.torsion``, ``tip.axial``, ... by name.  ``spring``, ``restraints`` and
    ``field_springs`` are the dimensionless reader's parsers of one spring value, of left/right
    restraints and of the torsion and axial pairs."""
    for key in table:
        if key not in _SI_ENDS_KEYS:
            known = ", ".join(sorted(_SI_ENDS_KEYS))
            raise InvalidInputError(f"ends.{key}", table[key], f"unknown key; in SI an end restraint is one of {known}")
    named = {k: v for k, v in table.items() if k in ("root", "tip")}
    pairs = {k: v for k, v in table.items() if k in ("torsion", "axial")}
    rest = {k: v for k, v in table.items() if k not in ("root", "tip", "torsion", "axial")}
    if "beta" in rest:
        values = rest["beta"]
        if not isinstance(values, list) or len(values) != 8:
            raise InvalidInputError(
                "ends.beta", values, "eight springs: N m/rad for i = 1, 3, 5, 7 and N/m for 2, 4, 6, 8"
            )
        beta = [_si_spring(v, i, f"ends.beta[{i}]", scaling, spring) for i, v in enumerate(values, start=1)]
        ends = Ends(beta=tuple(beta))
    elif "left" in rest or "right" in rest:
        ends = restraints(rest)  # the dimensionless reader's left/right (restraints have no units)
    else:
        ends = Ends.from_restraints(left="clamped", right="free") if named else None  # type: ignore[assignment]
        if ends is None:
            raise InvalidInputError("ends", dict(table), "beta = [...], left/right, or springs by name")
    fields: list[tuple[str, int, float]] = []
    for end, springs in named.items():
        if not isinstance(springs, Mapping):
            raise InvalidInputError(f"ends.{end}", springs, "a table of springs: { flap_rotation = 1e9 }")
        for key, value in springs.items():
            name = f"{end}.{key}"
            if name in _FIELD_SPRINGS:  # after the betas, which the other end's default follows
                pair, k = _FIELD_SPRINGS[name]
                v = float(spring(value, f"ends.{name}"))
                convert = scaling.rotational_spring if pair == "torsion" else scaling.translational_spring
                fields.append((pair, k, v if math.isinf(v) else convert(v)))
                continue
            if name not in _SPRINGS:
                known = ", ".join([*_SPRINGS, *_FIELD_SPRINGS])
                raise InvalidInputError(f"ends.{name}", value, f"a spring name: {known}")
            i = _SPRINGS[name]
            ends = ends.with_spring(i, _si_spring(value, i, f"ends.{name}", scaling, spring))
    scale = {"torsion": scaling.rotational_spring, "axial": scaling.translational_spring}
    ends = cast(Ends, field_springs(ends, pairs, spring, scale))
    for pair, k, value in fields:  # a named spring replaces its end of the pair; the other keeps its default
        current = list(ends.torsion_springs if pair == "torsion" else ends.axial_springs)
        current[k] = value
        ends = replace(ends, **{pair: (current[0], current[1])})
    return ends


def _si_spring(value: Any, i: int, field: str, scaling: Scaling, spring: Any) -> float:
    k = float(spring(value, field))
    if math.isinf(k):
        return k
    rotational = BOUNDARY_QUANTITIES[i - 1].kind is QuantityKind.ROTATION
    return scaling.rotational_spring(k) if rotational else scaling.translational_spring(k)


# --- loads, inputs, initial conditions and the harmonic frequency in SI --------------------------

_SI_EXCITATION_KEYS = {"F", "Fstar", "P", "Q", "point"}
_SI_HARMONIC_KEYS = {"omega", "frequency_hz", "F", "Fstar", "P", "Q", "point"}
_SI_INITIAL_KEYS = {"W0", "V0", "W0_rate", "V0_rate"}


def _rewrite(value: Any, field: str, scaling: Scaling, factor: float, variables: tuple[str, ...]) -> Any:
    """An SI value (number, expression in x and t, or series {t = [...], value = [...]}) as the
    dimensionless one times ``factor``: x → ξL, t → τ t_ref."""
    if isinstance(value, bool):
        raise InvalidInputError(field, value, "a number, an expression, or a series")
    if isinstance(value, int | float):
        return float(value) * factor
    if isinstance(value, str):
        spelled = {"x": f"(xi*{scaling.length!r})", "t": f"(tau*{scaling.time!r})"}
        names = {v: spelled[v] for v in variables}
        return f"({_substituted(value, names, field)})*{factor!r}"
    if isinstance(value, Mapping) and set(value) == {"t", "value"} and "t" in variables:
        t = number_array(value["t"], f"{field}.t", what="instants in seconds: a list of numbers")
        samples = number_array(value["value"], f"{field}.value")
        if samples.size != t.size:
            raise InvalidInputError(
                f"{field}.value", f"{samples.size} values for {t.size} instants", "one value for each instant t"
            )
        return {"tau": scaling.tau(t).tolist(), "value": (samples * factor).tolist()}
    raise InvalidInputError(
        field, value, "in SI: a number, an expression in x and t (s), or {t = [...], value = [...]}"
    )


def _input_factor(kind: str, i: int, scaling: Scaling) -> float:
    """F_i: a slope (rad) or a displacement (m); F*_i: a moment (N m) or a shear (N) (the table's kinds)."""
    rotation = BOUNDARY_QUANTITIES[i - 1].kind is QuantityKind.ROTATION
    if kind == "F":
        return 1.0 if rotation else float(scaling.displacement(1.0))
    return float(scaling.moment(1.0)) if rotation else float(scaling.force(1.0))


def _loads(table: Mapping[str, Any], section: str, scaling: Scaling, variables: tuple[str, ...]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for kind in ("F", "Fstar"):
        if kind in table:
            inputs = table[kind]
            if not isinstance(inputs, Mapping):
                raise InvalidInputError(f"{section}.{kind}", inputs, "a table of inputs: { 6 = 0.01 }")
            converted = {}
            for key, value in inputs.items():
                try:
                    i = int(key)
                except ValueError:
                    raise InvalidInputError(f"{section}.{kind}.{key}", value, "an input index 1..8") from None
                field = f"{section}.{kind}.{key}"
                converted[key] = _rewrite(value, field, scaling, _input_factor(kind, i, scaling), variables)
            out[kind] = converted
    distributed = float(scaling.distributed_load(1.0))
    for name in ("P", "Q"):
        if name in table:
            out[name] = _rewrite(table[name], f"{section}.{name}", scaling, distributed, ("x", *variables[1:]))
    if "point" in table:
        points = table["point"]
        if not isinstance(points, list):
            raise InvalidInputError(f"{section}.point", points, f"an array of tables [[{section}.point]]")
        converted_points = []
        for k, point in enumerate(points, start=1):
            where = f"{section}.point[{k}]"
            if not isinstance(point, Mapping):
                raise InvalidInputError(where, point, "a point load table")
            p = dict(point)
            if "at" in p:
                at = _positive(p["at"], f"{where}.at") if p["at"] != 0 else 0.0
                if at > scaling.length * (1 + 1e-12):
                    raise InvalidInputError(f"{where}.at", p["at"], f"a station in metres, 0 to {scaling.length:g}")
                p["at"] = min(float(scaling.station(at)), 1.0)
            for name in ("P", "Q"):
                if name in p:
                    p[name] = _rewrite(p[name], f"{where}.{name}", scaling, float(scaling.force(1.0)), variables[1:])
            converted_points.append(p)
        out["point"] = converted_points
    return out


def si_sections(data: Mapping[str, Any], scaling: Scaling) -> dict[str, Any]:
    """[excitation], [harmonic] and [initial] of an SI problem, translated to the dimensionless
    tables that the problem reader validates: inputs in m, rad, N and N m, loads in N/m and N,
    stations in m, time in s (expressions in t), ``omega`` in rad/s or ``frequency_hz``."""
    out: dict[str, Any] = {}
    if "excitation" in data:
        table = data["excitation"]
        if not isinstance(table, Mapping):
            raise InvalidInputError("excitation", table, "a TOML table")
        _known(table, _SI_EXCITATION_KEYS, "excitation")
        out["excitation"] = _loads(table, "excitation", scaling, ("x", "t"))
    if "harmonic" in data:
        table = data["harmonic"]
        if not isinstance(table, Mapping):
            raise InvalidInputError("harmonic", table, "a TOML table")
        _known(table, _SI_HARMONIC_KEYS, "harmonic")
        converted = _loads(table, "harmonic", scaling, ("x",))
        if "omega" in table and "frequency_hz" in table:
            raise InvalidInputError("harmonic.omega", table["omega"], "give omega (rad/s) or frequency_hz, not both")
        if "omega" in table or "frequency_hz" in table:
            key = "omega" if "omega" in table else "frequency_hz"
            value = table[key]
            if isinstance(value, bool) or not isinstance(value, int | float) or not 0 <= value < math.inf:
                raise InvalidInputError(f"harmonic.{key}", value, "a finite excitation frequency >= 0")
            omega = float(value) * (2 * math.pi if key == "frequency_hz" else 1.0)
            if not float(scaling.omega(omega)) <= MAX_SQUARABLE:  # the solvers square it
                allowed = f"an excitation frequency up to {MAX_SQUARABLE:g} in the problem's time unit (its square)"
                raise InvalidInputError(f"harmonic.{key}", value, allowed)
            converted["omega"] = float(scaling.omega(omega))
        out["harmonic"] = converted
    if "initial" in data:
        table = data["initial"]
        if not isinstance(table, Mapping):
            raise InvalidInputError("initial", table, "a TOML table")
        _known(table, _SI_INITIAL_KEYS, "initial")
        initial = {}
        for name, value in table.items():
            rate = name.endswith("_rate")
            factor = float(scaling.velocity(1.0) if rate else scaling.displacement(1.0))
            initial[name] = _rewrite(value, f"initial.{name}", scaling, factor, ("x",))
        out["initial"] = initial
    return out


def _known(table: Mapping[str, Any], allowed: set[str], where: str) -> None:
    for key in table:
        if key not in allowed:
            raise InvalidInputError(
                f"{where}.{key}", table[key], f"unknown key; in SI one of {', '.join(sorted(allowed))}"
            )
