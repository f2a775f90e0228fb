"""BModes v3 decks: the main input file (``.bmi``) and its section-property file.

NREL's BModes (v3.00) reads its main file line by line in a fixed order, with the NWTC
Library's routines: ``ReadCom`` takes one line verbatim (a header, a comment or a blank line:
whatever is there), ``ReadStr`` takes one line as the title, and ``ReadVar`` / ``ReadAry``
make a Fortran list-directed read, which skips blank lines, takes the first value(s) of the
next line (an array may run on over the lines below while they hold only numbers) and drops the
rest of the line: the labels after the values.  This reader does the same, line for line:

* header line, title line, blank line, "General parameters" line; then Echo, beam_type,
  rot_rpm, rpm_mult, radius, hub_rad, precone, bl_thp, hub_conn, modepr, TabDelim, mid_node_tw;
* blank line, comment line; tip_mass, cm_loc, cm_axial, ixx_tip, iyy_tip, izz_tip, ixy_tip,
  izx_tip, iyz_tip;
* blank line, comment line; id_mat, sec_props_file;
* blank line, comment line; the ten multipliers sec_mass_mult … tc_offst_mult;
* blank line, comment line; nselt; comment line; el_loc (nselt + 1 numbers);
* for a tower (beam_type 2) only: blank line, comment line, tow_support, then its block
  (:class:`TowerSupport`); a blade deck ends at el_loc.

The section-property file: a title line, n_secs, three lines (blank, column titles, units),
then n_secs rows of 13 numbers: sec_loc, str_tw, tw_iner, mass_den, flp_iner, edge_iner,
flp_stff, edge_stff, tor_stff, axial_stff, cg_offst, sc_offst, tc_offst.

Values are read as Fortran reads them: numbers with ``e`` or ``d`` exponents, ``r*c`` repeats and
commas as separators; logicals as ``t``, ``f``, ``true``, ``.false.`` … (a T or an F, after an
optional period, in any case); the section-file name with or without quotes.  Everything is
kept as given (no multiplier applied, no tower override): :meth:`PropertyMultipliers.apply`
applies the multipliers as BModes does.

Every mistake, in either file, raises :class:`~pretwist.errors.InvalidInputError` naming the
file and the 1-based line.
"""

from __future__ import annotations

import codecs
import math
import os
import re
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import NamedTuple, NoReturn, TypedDict

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._values import freeze_arrays
from ..errors import InvalidInputError
from ..model.beam import Beam
from ..model.coupling import MAX_OFFSET, CoupledSection
from ..model.ends import Ends
from ..model.rotation import EndMass
from ..units import Scaling

__all__ = [
    "SectionTable", "TipMass", "PropertyMultipliers", "TensionWires", "Platform", "TowerSupport", "BModesDeck",
    "read_bmodes", "bmodes_beam", "bmodes_ends",
]  # fmt: skip

FloatArray = NDArray[np.float64]

_MAX_BYTES = 16 * 1024 * 1024
_REAL = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)([eEdD][+-]?\d+)?$")
_INTEGER = re.compile(r"^[+-]?\d+$")
_LOGICAL = re.compile(r"^\.?[tTfF]")
_REPEAT = re.compile(r"^(\d+)\*(.*)$")
_BLANKS = " \t\r\f\v"
_MAX_REPEAT = 100_000
#: Span stations and element boundaries must start at 0 and end at 1 within this.
_END_TOLERANCE = 1e-9

# (field of SectionTable, BModes's column name, what it is, unit)
_COLUMNS: tuple[tuple[str, str, str, str], ...] = (
    ("span", "sec_loc", "span station, a fraction of the flexible length", "-"),
    ("structural_twist_deg", "str_tw", "structural twist", "deg"),
    ("inertial_twist_deg", "tw_iner", "twist of the inertia principal axes", "deg"),
    ("mass", "mass_den", "mass per length", "kg/m"),
    ("flap_inertia", "flp_iner", "flap (tower fore-aft) mass moment of inertia per length", "kg m"),
    ("edge_inertia", "edge_iner", "edge (tower side-side) mass moment of inertia per length", "kg m"),
    ("flap_stiffness", "flp_stff", "flap (tower fore-aft) bending stiffness", "N m^2"),
    ("edge_stiffness", "edge_stff", "edge (tower side-side) bending stiffness", "N m^2"),
    ("torsion_stiffness", "tor_stff", "torsion stiffness GJ", "N m^2"),
    ("axial_stiffness", "axial_stff", "axial stiffness EA", "N"),
    ("cg_offset", "cg_offst", "offset of the mass centre from the reference axis", "m"),
    ("sc_offset", "sc_offst", "offset of the shear centre from the reference axis", "m"),
    ("tc_offset", "tc_offst", "offset of the tension centre from the reference axis", "m"),
)
_NAMES = " ".join(column[1] for column in _COLUMNS)


@dataclass(frozen=True, kw_only=True)
class SectionTable:
    """The 13 columns of a BModes section-property file, one entry per span station, as given.

    ``span`` (sec_loc) is the station's fraction of the flexible length, from the flexible root
    (0) to the tip (1); the others are in SI units: twists in degrees, ``mass`` in kg/m, the
    mass moments of inertia per length in kg·m, the bending and torsion stiffnesses in N·m²,
    the axial stiffness in N and the offsets from the reference axis in m.  BModes reads a
    blade's offsets with the opposite sign and, for a tower, overrides str_tw, tw_iner and the
    offsets with 0 and the edge columns with the flap ones; the table keeps the file's numbers.

    Examples
    --------
    >>> row = [0.0, 10.0, 10.0, 100.0, 1.0, 2.0, 1e7, 4e7, 2e6, 1e9, 0.1, 0.0, 0.0]
    >>> table = SectionTable.from_rows([row, [1.0, *row[1:]]])
    >>> table.n_secs, float(table.torsion_stiffness[1]), table.mass.flags.writeable
    (2, 2000000.0, False)
    >>> table.rows().shape
    (2, 13)
    """

    span: FloatArray  # sec_loc [-]
    structural_twist_deg: FloatArray  # str_tw [deg]
    inertial_twist_deg: FloatArray  # tw_iner [deg]
    mass: FloatArray  # mass_den [kg/m]
    flap_inertia: FloatArray  # flp_iner [kg m]
    edge_inertia: FloatArray  # edge_iner [kg m]
    flap_stiffness: FloatArray  # flp_stff [N m^2]
    edge_stiffness: FloatArray  # edge_stff [N m^2]
    torsion_stiffness: FloatArray  # tor_stff, GJ [N m^2]
    axial_stiffness: FloatArray  # axial_stff, EA [N]
    cg_offset: FloatArray  # cg_offst [m]
    sc_offset: FloatArray  # sc_offst [m]
    tc_offset: FloatArray  # tc_offst [m]

    def __post_init__(self) -> None:
        sizes = set()
        for name, label, _, _ in _COLUMNS:
            values = np.array(getattr(self, name), dtype=float)  # a copy: the caller's array stays its own
            if values.ndim != 1:
                raise InvalidInputError(f"sections.{name}", values.shape, f"a 1-D array ({label})")
            sizes.add(values.size)
            object.__setattr__(self, name, values)
        if len(sizes) != 1:
            raise InvalidInputError("sections", sorted(sizes), "13 columns of the same length")
        freeze_arrays(self)

    @classmethod
    def from_rows(cls, rows: ArrayLike) -> SectionTable:
        """The table of an (n, 13) array whose columns are in the file's order.

        Parameters
        ----------
        rows
            One row per station: sec_loc, str_tw, tw_iner, mass_den, flp_iner, edge_iner,
            flp_stff, edge_stff, tor_stff, axial_stff, cg_offst, sc_offst, tc_offst.

        Returns
        -------
        SectionTable
            The columns, as given.

        Examples
        --------
        >>> table = SectionTable.from_rows(np.arange(26.0).reshape(2, 13))
        >>> table.span.tolist(), table.tc_offset.tolist()
        ([0.0, 13.0], [12.0, 25.0])
        """
        data = np.array(rows, dtype=float)
        if data.ndim != 2 or data.shape[1] != len(_COLUMNS) or data.shape[0] < 1:
            raise InvalidInputError("sections", data.shape, f"an (n, 13) array of rows: {_NAMES}")
        return cls(**{name: data[:, j] for j, (name, _, _, _) in enumerate(_COLUMNS)})

    @property
    def n_secs(self) -> int:
        """The number of stations (rows)."""
        return int(self.span.size)

    def rows(self) -> FloatArray:
        """The table as an (n_secs, 13) array, columns in the file's order.

        Returns
        -------
        numpy.ndarray
            A new array: row i is station i, as the file writes it.

        Examples
        --------
        >>> table = SectionTable.from_rows(np.ones((3, 13)))
        >>> table.rows().sum()
        np.float64(39.0)
        """
        return np.column_stack([getattr(self, name) for name, _, _, _ in _COLUMNS])


@dataclass(frozen=True, kw_only=True)
class TipMass:
    """The blade-tip or tower-top mass block of a ``.bmi`` file, as the labels say.

    ``tip_mass`` [kg]; ``cm_loc`` [m], the c.m. offset from the beam axis (a blade: along the
    tip section's y axis; a tower: along the tower-top x axis); ``cm_axial`` [m], the c.m.
    offset along the axis beyond the tip; ``ixx``, ``iyy``, ``izz`` [kg·m²], the moments of
    inertia about the tip section's x (blade lag, tower side-side), y (blade flap, tower
    fore-aft) and z (torsion) reference axes; ``ixy``, ``izx``, ``iyz`` [kg·m²], the products.

    BModes v3.00 reads the cm_axial line into ``cm_loc`` (``CALL ReadVar ( UnIn, InFile,
    cm_loc, 'cm_axial', ...)``), so what it uses differs from the labels:
    :meth:`bmodes_offsets` gives what it uses.

    Examples
    --------
    >>> tip = TipMass(tip_mass=40.0, cm_loc=0.05, cm_axial=0.0, ixx=10.0, iyy=1.75, izz=2.5)
    >>> tip.tip_mass, tip.ixy
    (40.0, 0.0)
    """

    tip_mass: float  # kg
    cm_loc: float  # m, transverse c.m. offset
    cm_axial: float  # m, axial c.m. offset beyond the tip
    ixx: float  # kg m^2 (ixx_tip)
    iyy: float  # kg m^2 (iyy_tip)
    izz: float  # kg m^2 (izz_tip)
    ixy: float = 0.0  # kg m^2 (ixy_tip)
    izx: float = 0.0  # kg m^2 (izx_tip)
    iyz: float = 0.0  # kg m^2 (iyz_tip)

    def bmodes_offsets(self, beam_type: int, n_secs: int) -> tuple[float, float]:
        """The c.m. offsets (cm_loc, cm_axial) [m] that BModes v3.00's code goes on to use.

        It reads the cm_axial line into cm_loc, so cm_loc takes the cm_axial value and cm_axial
        is never set (0, the static storage it starts in); a blade's cm_loc is then negated (the
        blade sign convention) inside the loop over the section rows, ``cm_loc = -cm_loc``, so
        once per row: n_secs times.

        Parameters
        ----------
        beam_type
            1 for a blade, 2 for a tower.
        n_secs
            The number of rows of the section-property file.

        Returns
        -------
        (float, float)
            cm_loc and cm_axial as BModes uses them, in the file's sign convention.

        Examples
        --------
        >>> tip = TipMass(tip_mass=40.0, cm_loc=0.05, cm_axial=0.3, ixx=0.0, iyy=0.0, izz=0.0)
        >>> tip.bmodes_offsets(1, 21), tip.bmodes_offsets(1, 20), tip.bmodes_offsets(2, 21)
        ((-0.3, 0.0), (0.3, 0.0), (0.3, 0.0))
        """
        flips = n_secs if beam_type == 1 else 0
        return (-self.cm_axial if flips % 2 else self.cm_axial), 0.0


@dataclass(frozen=True, kw_only=True)
class PropertyMultipliers:
    """The ten property scaling factors of a ``.bmi`` file (all 1 by default).

    ``sec_mass_mult`` (mass_den), ``flp_iner_mult`` and ``lag_iner_mult`` (flp_iner and
    edge_iner), ``flp_stff_mult``, ``edge_stff_mult``, ``tor_stff_mult``, ``axial_stff_mult``
    (the stiffnesses), ``cg_offst_mult``, ``sc_offst_mult``, ``tc_offst_mult`` (the offsets);
    :meth:`apply` applies them as BModes does.

    Examples
    --------
    >>> PropertyMultipliers(sec_mass_mult=1.04).sec_mass_mult, PropertyMultipliers().tc_offst_mult
    (1.04, 1.0)
    """

    sec_mass_mult: float = 1.0
    flp_iner_mult: float = 1.0
    lag_iner_mult: float = 1.0
    flp_stff_mult: float = 1.0
    edge_stff_mult: float = 1.0
    tor_stff_mult: float = 1.0
    axial_stff_mult: float = 1.0
    cg_offst_mult: float = 1.0
    sc_offst_mult: float = 1.0
    tc_offst_mult: float = 1.0

    def apply(self, table: SectionTable, *, beam_type: int = 1) -> SectionTable:
        """The table with the multipliers applied as BModes v3.00 applies them.

        * mass_den × sec_mass_mult; flp_stff, edge_stff, tor_stff, axial_stff × their
          multipliers; cg_offst × cg_offst_mult;
        * the tension centre: BModes forms tc_offst − sc_offst and multiplies that by
          tc_offst_mult·sc_offst_mult; sc_offst itself is never scaled (nor used elsewhere), so
          the new tc_offset is sc + tc_offst_mult·sc_offst_mult·(tc − sc) and sc_offset stays;
        * the inertias: BModes turns flp_iner and edge_iner by θ = str_tw − tw_iner (a blade;
          0 for a tower) to the reference axes, keeping the diagonal terms only, and multiplies
          those by flp_iner_mult and lag_iner_mult (not by sec_mass_mult: it divides the mass
          multiplier out again).  With equal inertia multipliers, or θ = 0, that is flp_iner and
          edge_iner times their multipliers; otherwise the row's inertias become the turned,
          scaled ones and its tw_iner becomes str_tw (θ = 0), which BModes reads the same;
        * span and str_tw are unchanged.

        Parameters
        ----------
        table
            The table as given in the section-property file.
        beam_type
            1 for a blade, 2 for a tower (whose twists BModes sets to 0).

        Returns
        -------
        SectionTable
            A new table.

        Examples
        --------
        >>> row = [0.0, 0.0, 0.0, 100.0, 1.0, 2.0, 1e7, 4e7, 2e6, 1e9, 0.2, 0.1, 0.3]
        >>> table = SectionTable.from_rows([row, [1.0, *row[1:]]])
        >>> scaled = PropertyMultipliers(sec_mass_mult=2.0, tc_offst_mult=3.0).apply(table)
        >>> float(scaled.mass[0]), float(scaled.flap_inertia[0]), float(scaled.sc_offset[0])
        (200.0, 1.0, 0.1)
        >>> round(float(scaled.tc_offset[0]), 12)  # 0.1 + 3 (0.3 - 0.1)
        0.7
        """
        flap, edge, inertial_twist = self._scaled_inertias(table, beam_type)
        cg, sc, tc = self._scaled_offsets(table)
        return SectionTable(
            span=table.span, structural_twist_deg=table.structural_twist_deg, inertial_twist_deg=inertial_twist,
            mass=self.sec_mass_mult * table.mass, flap_inertia=flap, edge_inertia=edge,
            flap_stiffness=self.flp_stff_mult * table.flap_stiffness,
            edge_stiffness=self.edge_stff_mult * table.edge_stiffness,
            torsion_stiffness=self.tor_stff_mult * table.torsion_stiffness,
            axial_stiffness=self.axial_stff_mult * table.axial_stiffness,
            cg_offset=cg, sc_offset=sc, tc_offset=tc,
        )  # fmt: skip

    def _scaled_inertias(self, table: SectionTable, beam_type: int) -> tuple[FloatArray, FloatArray, FloatArray]:
        """The scaled (flap_inertia, edge_inertia, inertial_twist_deg), as BModes v3.00 forms them:
        flp_iner and edge_iner times their multipliers, except that with unequal inertia
        multipliers a blade row whose θ = str_tw − tw_iner is not 0 has its inertias first turned
        by θ to the reference axes (the diagonal terms only) and its tw_iner set to str_tw."""
        flap = self.flp_iner_mult * table.flap_inertia
        edge = self.lag_iner_mult * table.edge_inertia
        inertial_twist = table.inertial_twist_deg
        if self.flp_iner_mult != self.lag_iner_mult and beam_type == 1:
            thetg = table.structural_twist_deg - table.inertial_twist_deg  # BModes's thetg [deg]
            turned = thetg != 0.0
            rad_iner = 0.5 * (table.edge_inertia - table.flap_inertia)
            avg_iner = 0.5 * (table.edge_inertia + table.flap_inertia)
            c2tg = np.cos(thetg * np.pi / 90.0)
            flap = np.where(turned, self.flp_iner_mult * (avg_iner - rad_iner * c2tg), flap)
            edge = np.where(turned, self.lag_iner_mult * (avg_iner + rad_iner * c2tg), edge)
            inertial_twist = np.where(turned, table.structural_twist_deg, inertial_twist)
        return flap, edge, inertial_twist

    def _scaled_offsets(self, table: SectionTable) -> tuple[FloatArray, FloatArray, FloatArray]:
        """The scaled (cg_offset, sc_offset, tc_offset), as BModes v3.00 forms them: cg_offst times
        cg_offst_mult, sc_offst as given, and tc_offst as sc + tc_offst_mult·sc_offst_mult·(tc − sc)
        (as given when that product is 1)."""
        tension = self.tc_offst_mult * self.sc_offst_mult
        tc = table.tc_offset if tension == 1.0 else table.sc_offset + tension * (table.tc_offset - table.sc_offset)
        return self.cg_offst_mult * table.cg_offset, table.sc_offset, tc


@dataclass(frozen=True, kw_only=True)
class TensionWires:
    """The tension-wire (guy-wire) block of a tower deck, as given.

    ``n_attachments`` wire-attachment locations; at each, ``n_wires`` wires (3 or more),
    attached at FE node ``node_attach`` (2 … nselt + 1, node 1 being the tower base), of spring
    constant ``wire_stiffness`` [N/m] (the deck's wire_stfness) at the angle ``th_wire`` [deg].
    BModes adds n_wires·wire_stiffness·cos²(th_wire) to the node's lateral stiffness, so
    th_wire is the angle from the horizontal plane (as the docs/examples decks say), though
    the CertTest decks and BModes's own description call it the angle from the tower axis.

    Examples
    --------
    >>> wires = TensionWires(n_wires=(3, 3), node_attach=(6, 10), wire_stiffness=[9e9, 1.6e9], th_wire=[45.0, 30.0])
    >>> wires.n_attachments, float(wires.wire_stiffness[1])
    (2, 1600000000.0)
    """

    n_wires: tuple[int, ...]  # wires at each attachment [-]
    node_attach: tuple[int, ...]  # FE node of each attachment [-]
    wire_stiffness: FloatArray  # wire_stfness: spring constant of each wire [N/m]
    th_wire: FloatArray  # angle of the wires at each attachment [deg]

    def __post_init__(self) -> None:
        object.__setattr__(self, "n_wires", tuple(int(n) for n in self.n_wires))
        object.__setattr__(self, "node_attach", tuple(int(n) for n in self.node_attach))
        object.__setattr__(self, "wire_stiffness", np.array(self.wire_stiffness, dtype=float).reshape(-1))
        object.__setattr__(self, "th_wire", np.array(self.th_wire, dtype=float).reshape(-1))
        if not len(self.n_wires) == len(self.node_attach) == self.wire_stiffness.size == self.th_wire.size:
            raise InvalidInputError("wires", len(self.n_wires), "one n_wires, node_attach, wire_stfness, th_wire each")
        freeze_arrays(self)

    @property
    def n_attachments(self) -> int:
        """The number of wire-attachment locations."""
        return len(self.n_wires)


@dataclass(frozen=True, kw_only=True)
class Platform:
    """The floating-platform or monopile block of a tower deck, as given (BModes's names).

    ``draft`` [m]: depth of the tower base below the ground or MSL (negative above it; BModes
    adds it to ``radius``); ``cm_pform`` [m]: depth of the platform c.m. below MSL;
    ``mass_pform`` [kg]; ``i_matrix_pform`` (3, 3) [kg·m²]: the platform's mass moments of
    inertia (BModes puts mass_pform on the diagonal of the translations and this block on the
    rotations of its 6×6 platform mass matrix); ``ref_msl`` [m]: depth below MSL of the point
    the three 6×6 matrices refer to; ``hydro_M`` (6, 6): hydrodynamic added mass [kg, kg·m,
    kg·m²]; ``hydro_K`` (6, 6): hydrodynamic stiffness and ``mooring_K`` (6, 6): mooring
    stiffness [N/m, N/rad, N·m/rad], rows and columns in the order of the deck (translations,
    then rotations); ``z_distr_m`` [m] and ``distr_m`` [kg/m]: distributed added mass per length
    at heights above the flexible tower base; ``z_distr_k`` [m] and ``distr_k`` [N/m²]:
    distributed lateral stiffness per length.  An empty distribution (count 0) is empty here;
    BModes still reads its two placeholder lines.

    Examples
    --------
    >>> zero = np.zeros((6, 6))
    >>> p = Platform(draft=20.0, cm_pform=0.0, mass_pform=0.0, i_matrix_pform=np.zeros((3, 3)), ref_msl=20.0,
    ...              hydro_M=zero, hydro_K=zero, mooring_K=zero)
    >>> p.draft, p.z_distr_k.size, p.mooring_K.shape
    (20.0, 0, (6, 6))
    """

    draft: float  # m
    cm_pform: float  # m below MSL
    mass_pform: float  # kg
    i_matrix_pform: FloatArray  # (3, 3) kg m^2
    ref_msl: float  # m below MSL
    hydro_M: FloatArray  # (6, 6)
    hydro_K: FloatArray  # (6, 6)
    mooring_K: FloatArray  # (6, 6)
    z_distr_m: FloatArray = field(default_factory=lambda: np.zeros(0))  # m above the flexible base
    distr_m: FloatArray = field(default_factory=lambda: np.zeros(0))  # kg/m
    z_distr_k: FloatArray = field(default_factory=lambda: np.zeros(0))  # m above the flexible base
    distr_k: FloatArray = field(default_factory=lambda: np.zeros(0))  # N/m^2

    def __post_init__(self) -> None:
        shapes = {"i_matrix_pform": (3, 3), "hydro_M": (6, 6), "hydro_K": (6, 6), "mooring_K": (6, 6)}
        for name, shape in shapes.items():
            value = np.array(getattr(self, name), dtype=float)
            if value.shape != shape:
                raise InvalidInputError(f"platform.{name}", value.shape, f"a {shape[0]}x{shape[1]} matrix")
            object.__setattr__(self, name, value)
        for name in ("z_distr_m", "distr_m", "z_distr_k", "distr_k"):
            object.__setattr__(self, name, np.array(getattr(self, name), dtype=float).reshape(-1))
        for z, values in (("z_distr_m", "distr_m"), ("z_distr_k", "distr_k")):
            if getattr(self, z).size != getattr(self, values).size:
                raise InvalidInputError(f"platform.{values}", getattr(self, values).size, f"as many values as {z}")
        freeze_arrays(self)


@dataclass(frozen=True, kw_only=True)
class TowerSupport:
    """A tower deck's support block: ``tow_support`` and what it reads after it.

    BModes v3.00's source reads tow_support 1 as tension wires (:class:`TensionWires`, as the
    CertTest decks have it) and 2 as a platform (:class:`Platform`: platform data and the
    distributed added mass and stiffness, no wires).  The decks of BModes's ``docs/examples``
    (CS_Monopile, OC3Hywind) write tow_support 1 and then a platform block followed by a wire
    block; the line after tow_support tells the two apart (a comment line for the wires, a
    number, draft, for a platform), and ``layout`` says which was read: ``"wires"``,
    ``"platform"`` or ``"platform+wires"``.

    Examples
    --------
    >>> wires = TensionWires(n_wires=(3,), node_attach=(6,), wire_stiffness=[1e8], th_wire=[45.0])
    >>> support = TowerSupport(tow_support=1, layout="wires", wires=wires)
    >>> support.draft, support.platform is None
    (0.0, True)
    """

    tow_support: int  # 1 or 2, as in the file
    layout: str  # "wires", "platform" or "platform+wires"
    platform: Platform | None = None
    wires: TensionWires | None = None

    @property
    def draft(self) -> float:
        """The platform's draft [m] (0 without a platform): BModes's flexible length is radius + draft − hub_rad."""
        return 0.0 if self.platform is None else self.platform.draft


@dataclass(frozen=True, kw_only=True)
class BModesDeck:
    """A BModes v3 deck: the main file's values, as given, and its section table.

    ``beam_type`` is 1 for a blade, 2 for a tower; ``radius`` [m] is the rotor tip radius along
    the coned blade axis, or the tower height above ground (onshore) or MSL (offshore);
    ``hub_rad`` [m] the hub radius, or the height of the tower's rigid base; the flexible
    length (:attr:`length`) is radius + draft − hub_rad.  ``rot_rpm`` [rpm] and ``rpm_mult``,
    ``precone`` and ``bl_thp`` [deg] (BModes sets rot_rpm and precone to 0 for a tower, not
    bl_thp), ``hub_conn`` (1 cantilevered, 2 free-free, 3 axial and torsion constraints only),
    ``modepr``, ``echo``, ``tab_delim``, ``mid_node_tw`` and ``id_mat`` are the file's.
    ``sec_props_file`` is resolved beside the ``.bmi`` file (BModes opens it relative to its
    working directory).  ``el_loc`` holds the nselt + 1 element boundaries as fractions of the
    flexible length.  ``support`` is None for a blade and for tow_support 0.  ``lines`` maps
    each value's name to its 1-based line in the ``.bmi`` file, and ``section_lines`` gives
    the line of each row of the section file.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     deck = read_bmodes(_example_deck(Path(folder)))
    >>> deck.length, deck.rotor_speed_rpm, deck.lines["nselt"]
    (9.5, 30.0, 46)
    >>> round(float(deck.scaled_sections.mass[0]), 9)  # mass_den 100 kg/m, sec_mass_mult 1.1
    110.0
    """

    path: str
    title: str
    echo: bool
    beam_type: int
    rot_rpm: float  # rpm
    rpm_mult: float
    radius: float  # m
    hub_rad: float  # m
    precone: float  # deg
    bl_thp: float  # deg
    hub_conn: int
    modepr: int
    tab_delim: bool
    mid_node_tw: bool
    tip_mass: TipMass
    id_mat: int
    sec_props_file: str
    multipliers: PropertyMultipliers
    nselt: int
    el_loc: FloatArray
    tow_support: int  # 0 for a blade
    support: TowerSupport | None
    sections: SectionTable
    lines: dict[str, int]
    section_lines: tuple[int, ...]

    def __post_init__(self) -> None:
        object.__setattr__(self, "lines", dict(self.lines))  # a copy: the reader's stays its own
        freeze_arrays(self)

    @property
    def length(self) -> float:
        """The flexible length [m]: radius + draft − hub_rad (draft 0 without a platform)."""
        draft = 0.0 if self.support is None else self.support.draft
        return self.radius + draft - self.hub_rad

    @property
    def rotor_speed_rpm(self) -> float:
        """The rotor speed BModes uses [rpm]: rot_rpm·rpm_mult for a blade, 0 for a tower."""
        return self.rot_rpm * self.rpm_mult if self.beam_type == 1 else 0.0

    @property
    def scaled_sections(self) -> SectionTable:
        """The section table with the deck's multipliers applied (:meth:`PropertyMultipliers.apply`)."""
        return self.multipliers.apply(self.sections, beam_type=self.beam_type)


# --- the file as text -----------------------------------------------------------------------------


def _read_lines(path: Path, name: str, field: str, what: str) -> list[str]:
    """The file's lines (CRLF or LF), refusing a file above 16 MiB or with bytes that are not UTF-8,
    naming the line where that happens."""
    try:
        with path.open("rb") as handle:
            data = handle.read(_MAX_BYTES + 1)
    except OSError as exc:
        raise InvalidInputError(field, name, f"a readable {what} ({exc.strerror})") from None
    if len(data) > _MAX_BYTES:
        line = data[:_MAX_BYTES].count(b"\n") + 1
        raise InvalidInputError(
            f"{name}:{line}",
            f"{path.stat().st_size} bytes",
            f"a {what} of at most 16 MiB: it passes 16 MiB on line {line}",
        )
    if data.startswith(codecs.BOM_UTF8):
        data = data[len(codecs.BOM_UTF8) :]
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data[: exc.start].count(b"\n") + 1
        column = exc.start - (data.rfind(b"\n", 0, exc.start) + 1) + 1
        raise InvalidInputError(
            f"{name}:{line}",
            data[exc.start : exc.start + 1],
            f"UTF-8 text: the byte at column {column} of line {line} is not UTF-8 (save the {what} as UTF-8 or ASCII)",
        ) from None
    lines = text.split("\n")
    if lines and lines[-1] == "":
        lines.pop()
    return [line.rstrip("\r") for line in lines]


class _Item(NamedTuple):
    """One value of a record as Fortran's list-directed input sees it."""

    text: str
    quoted: bool = False
    null: bool = False


_NULL = _Item("", null=True)


def _items(line: str) -> tuple[list[_Item], bool]:
    """The values of one record, split as Fortran's list-directed read splits them: blanks or one
    comma separate values, a comma after a comma (or first on the line) is a null value, a quote
    opens a string (a doubled quote in it is a quote), ``r*c`` is c repeated r times, and a slash
    ends the values of the record.  Returns the values and whether a slash ended them."""
    items: list[_Item] = []
    i, n = 0, len(line)
    after_comma = True  # a comma first on the line is a null value
    while i < n:
        c = line[i]
        if c in _BLANKS:
            i += 1
            continue
        if c == ",":
            if after_comma:
                items.append(_NULL)
            after_comma = True
            i += 1
            continue
        if c == "/":
            return items, True
        if c in "'\"":
            j, text = i + 1, []
            while j < n:
                if line[j] == c:
                    if j + 1 < n and line[j + 1] == c:
                        text.append(c)
                        j += 2
                        continue
                    break
                text.append(line[j])
                j += 1
            items.append(_Item("".join(text), quoted=True))
            i = j + 1
        else:
            j = i
            while j < n and line[j] not in _BLANKS and line[j] not in ",/":
                j += 1
            token = line[i:j]
            i = j
            repeat = _REPEAT.match(token)
            if repeat and 0 < int(repeat.group(1)) <= _MAX_REPEAT:
                value = _Item(repeat.group(2)) if repeat.group(2) else _NULL
                items.extend([value] * int(repeat.group(1)))
            else:
                items.append(_Item(token))
        after_comma = False
    return items, False


def _is_blank(line: str) -> bool:
    return not line.strip(_BLANKS)


def _is_number(item: _Item) -> bool:
    return not item.quoted and not item.null and _REAL.match(item.text) is not None


def _shown(item: _Item) -> str:
    if item.null:
        return "(an empty value between commas)"
    return repr(item.text) if item.quoted else item.text


def _real(text: str, where: str, what: str) -> float:
    if not _REAL.match(text):
        raise InvalidInputError(where, text, f"{what}: a number")
    value = float(text.replace("d", "e").replace("D", "E"))
    if not math.isfinite(value):
        raise InvalidInputError(where, text, f"{what}: a finite number (magnitude below 1.8e308)")
    return value


def _integer(text: str, where: str, what: str) -> int:
    if not _INTEGER.match(text):
        hint = " (BModes reads it with an integer read: no decimal point)" if _REAL.match(text) else ""
        raise InvalidInputError(where, text, f"{what}: a whole number{hint}")
    value = int(text)
    if abs(value) > 2**31 - 1:
        raise InvalidInputError(where, text, f"{what}: a whole number that a Fortran integer holds")
    return value


class _Reader:
    """BModes's input routines over the lines of one file: ``comment`` is ReadCom, ``title`` is
    ReadStr, ``real``/``integer``/``logical``/``string`` are ReadVar and ``reals``/``integers``
    are ReadAry; each records the 1-based line it read."""

    def __init__(self, name: str, lines: list[str]) -> None:
        self.name = name
        self.lines = lines
        self.pos = 0
        self.at: dict[str, int] = {}

    def where(self, k: int) -> str:
        """``file:line`` of the 0-based line ``k``."""
        return f"{self.name}:{k + 1}"

    def _ends(self, what: str) -> NoReturn:
        last = max(len(self.lines), 1)
        ends = "is empty" if not self.lines else f"ends at line {last}"
        raise InvalidInputError(f"{self.name}:{last}", "end of file", f"{what}: expected next, but the file {ends}")

    def comment(self, what: str) -> int:
        """Take one line, whatever it is (ReadCom); its 0-based index."""
        if self.pos >= len(self.lines):
            self._ends(what)
        self.pos += 1
        return self.pos - 1

    def title(self, what: str) -> str:
        """Take one line as text (ReadStr)."""
        return self.lines[self.comment(what)].strip(_BLANKS)

    def _value(self, key: str, what: str) -> tuple[_Item, int]:
        """The first value of the next line that is not blank, and that line (0-based)."""
        while self.pos < len(self.lines) and _is_blank(self.lines[self.pos]):
            self.pos += 1
        if self.pos >= len(self.lines):
            self._ends(what)
        k = self.pos
        self.pos += 1
        self.at[key] = k + 1
        items, _ = _items(self.lines[k])
        if not items or items[0].null:
            raise InvalidInputError(self.where(k), self.lines[k].strip(_BLANKS), f"{what}: a value first on the line")
        return items[0], k

    def _refuse_text(self, item: _Item, k: int, what: str) -> None:
        """A word where a number belongs: most often a comment line read as a value, the lines
        above being one short or one too many (BModes takes comment and blank lines by position)."""
        if item.text and not re.match(r"[+-]?\.?\d", item.text):
            raise InvalidInputError(
                self.where(k),
                item.text,
                f"{what}: a number (BModes takes the comment and blank lines by position: is a line missing, "
                "or one too many, above this one?)",
            )

    def real(self, key: str, what: str) -> float:
        item, k = self._value(key, what)
        self._refuse_text(item, k, what)
        return _real(item.text, self.where(k), what)  # a quoted number reads too: BModes reads a word first

    def integer(self, key: str, what: str) -> int:
        item, k = self._value(key, what)
        self._refuse_text(item, k, what)
        return _integer(item.text, self.where(k), what)

    def logical(self, key: str, what: str) -> bool:
        item, k = self._value(key, what)
        if item.quoted or not _LOGICAL.match(item.text):
            raise InvalidInputError(self.where(k), _shown(item), f"{what}: a logical, t or f (true, .false., ...)")
        return item.text.lstrip(".")[0] in "tT"

    def string(self, key: str, what: str) -> tuple[str, int]:
        item, k = self._value(key, what)
        return item.text, k

    def _array(self, key: str, count: int, what: str, pattern: re.Pattern[str]) -> tuple[list[str], int]:
        """``count`` values from the next lines that are not blank (a list-directed read of
        ``count`` items: it runs on over the lines below while they hold only values); with
        ``count`` 0, one line whatever it holds, as BModes's empty read takes.  More values on the
        line after the last one are refused: the count and the line disagree."""
        if count == 0:
            k = self.comment(what)
            self.at[key] = k + 1
            return [], k
        values: list[str] = []
        first = -1
        while len(values) < count:
            while self.pos < len(self.lines) and _is_blank(self.lines[self.pos]):
                self.pos += 1
            if self.pos >= len(self.lines):
                if first < 0:
                    self._ends(what)
                raise InvalidInputError(
                    self.where(first), len(values), f"{what}: {count} values; the file ends after {len(values)}"
                )
            k = self.pos
            self.pos += 1
            if first < 0:
                first = k
                self.at[key] = k + 1
            items, slashed = _items(self.lines[k])
            for j, item in enumerate(items):
                if len(values) == count:
                    if _is_number(item):
                        raise InvalidInputError(
                            self.where(first),
                            len(values) + len(items) - j,
                            f"{what}: {count} values, but line {k + 1} has more ({item.text} after the {count}th)",
                        )
                    break
                if item.quoted or item.null or not pattern.match(item.text):
                    if k == first:
                        raise InvalidInputError(
                            self.where(k), _shown(item), f"{what}: value {len(values) + 1} of {count}"
                        )
                    raise InvalidInputError(
                        self.where(first),
                        len(values),
                        f"{what}: {count} values from line {first + 1} on; {len(values)} found before "
                        f"{_shown(item)} on line {k + 1}",
                    )
                values.append(item.text)
            if slashed and len(values) < count:
                raise InvalidInputError(
                    self.where(first), len(values), f"{what}: {count} values; a '/' on line {k + 1} ends them early"
                )
        return values, first

    def reals(self, key: str, count: int, what: str) -> tuple[FloatArray, int]:
        texts, k = self._array(key, count, what, _REAL)
        return np.array([_real(t, self.where(k), what) for t in texts], dtype=float), k

    def integers(self, key: str, count: int, what: str) -> tuple[tuple[int, ...], int]:
        texts, k = self._array(key, count, what, _INTEGER)
        return tuple(_integer(t, self.where(k), what) for t in texts), k


# --- the main file ---------------------------------------------------------------------------------

_TIP = (
    ("tip_mass", "tip_mass (the blade-tip or tower-top mass, kg)"),
    ("cm_loc", "cm_loc (the tip mass's c.m. offset from the beam axis, m)"),
    ("cm_axial", "cm_axial (the tip mass's axial c.m. offset, m)"),
    ("ixx", "ixx_tip (the tip mass's moment of inertia about x, kg m^2)"),
    ("iyy", "iyy_tip (the tip mass's moment of inertia about y, kg m^2)"),
    ("izz", "izz_tip (the tip mass's moment of inertia about z, kg m^2)"),
    ("ixy", "ixy_tip (the tip mass's product of inertia xy, kg m^2)"),
    ("izx", "izx_tip (the tip mass's product of inertia zx, kg m^2)"),
    ("iyz", "iyz_tip (the tip mass's product of inertia yz, kg m^2)"),
)
_MULTIPLIERS = (
    ("sec_mass_mult", "the mass density"),
    ("flp_iner_mult", "the flap (fore-aft) inertia"),
    ("lag_iner_mult", "the lag (side-side) inertia"),
    ("flp_stff_mult", "the flap (fore-aft) bending stiffness"),
    ("edge_stff_mult", "the edge (side-side) bending stiffness"),
    ("tor_stff_mult", "the torsion stiffness"),
    ("axial_stff_mult", "the axial stiffness"),
    ("cg_offst_mult", "the cg offset"),
    ("sc_offst_mult", "the shear-centre offset"),
    ("tc_offst_mult", "the tension-centre offset"),
)


class _GeneralParameters(TypedDict):
    """The title and the general parameters of a ``.bmi`` file, as :class:`BModesDeck` names them."""

    title: str
    echo: bool
    beam_type: int
    rot_rpm: float
    rpm_mult: float
    radius: float
    hub_rad: float
    precone: float
    bl_thp: float
    hub_conn: int
    modepr: int
    tab_delim: bool
    mid_node_tw: bool


def read_bmodes(path: str | os.PathLike[str], *, field: str = "--bmi") -> BModesDeck:
    """Read a BModes v3 main file (``.bmi``) and the section-property file it names.

    The lines are read in BModes's order (see the module's description), each value checked as
    it is read; the section file is resolved beside the ``.bmi`` file.  A mistake raises
    InvalidInputError naming ``file:line``, the file being the one at fault.

    Parameters
    ----------
    path
        The ``.bmi`` file.
    field
        The option or key that gave the path, named if the file cannot be opened.

    Returns
    -------
    BModesDeck
        The values as given, with the section table.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     bmi = _example_deck(Path(folder))
    ...     print(*bmi.read_text().splitlines()[:9], sep="\\n")
    ...     deck = read_bmodes(bmi)
    ======================   BModes v3.00 Main Input File  ==================
    A uniform 9.5-m blade
    <BLANKLINE>
    --------- General parameters ----------------------------------------------
    f         Echo        Echo input file contents to *.echo file if true.
    1         beam_type   1: blade, 2: tower (-)
    30.0      rot_rpm:    rotor speed (rpm)
    1.0       rpm_mult:   rotor speed multiplicative factor (-)
    10.0      radius:     rotor tip radius measured along coned blade axis (m)
    >>> deck.beam_type, deck.radius, deck.hub_rad, deck.nselt, deck.el_loc.tolist()
    (1, 10.0, 0.5, 2, [0.0, 0.5, 1.0])
    >>> deck.sections.n_secs, float(deck.sections.flap_stiffness[1]), deck.support is None
    (2, 10000000.0, True)
    >>> Path(deck.sec_props_file).name, deck.lines["sec_props_file"]
    ('uniform_secs.dat', 31)
    """
    r = _open_main_file(path, field)
    general = _read_general_parameters(r)
    tip_mass = _read_tip_mass(r)
    id_mat, written, k_file = _read_property_identifiers(r)
    multipliers = _read_multipliers(r)
    nselt, el_loc = _read_discretization(r)
    tow_support, support = _tower_support(r, nselt) if general["beam_type"] == 2 else (0, None)
    length = _flexible_length(r, general["radius"], general["hub_rad"], support)
    sec_path = _section_file(r, Path(path), written, k_file)
    sections, section_lines = _read_sections(sec_path, length, general["beam_type"])
    _check_scaled_offsets(r, multipliers, sections, general["beam_type"], length)
    return BModesDeck(
        path=r.name, **general, tip_mass=tip_mass, id_mat=id_mat, sec_props_file=str(sec_path),
        multipliers=multipliers, nselt=nselt, el_loc=el_loc, tow_support=tow_support, support=support,
        sections=sections, lines=r.at, section_lines=section_lines,
    )  # fmt: skip


def _open_main_file(path: str | os.PathLike[str], field: str) -> _Reader:
    """A reader over the lines of the ``.bmi`` file ``path``, refusing, under ``field``, a path that
    is missing or is a folder."""
    p = Path(path)
    name = str(path)
    if not p.exists():
        raise InvalidInputError(field, name, "an existing BModes main (.bmi) file")
    if not p.is_file():
        raise InvalidInputError(field, name, "a BModes main (.bmi) file, not a folder")
    return _Reader(name, _read_lines(p, name, field, "BModes main file"))


def _read_general_parameters(r: _Reader) -> _GeneralParameters:
    """The header and title lines and the general parameters, Echo to mid_node_tw, each checked as
    it is read (beam_type 1 or 2, the lengths 0 or more, a blade's radius above hub_rad, hub_conn 1
    to 3, modepr 1 or more)."""
    r.comment("the header line")
    title = r.title("the title line")
    r.comment("the blank line after the title")
    r.comment("the 'General parameters' comment line")
    echo = r.logical("echo", "Echo (echo the input to a .echo file)")
    beam_type = r.integer("beam_type", "beam_type (1 for a blade, 2 for a tower)")
    if beam_type not in (1, 2):
        raise InvalidInputError(r.where(r.pos - 1), beam_type, "beam_type: 1 (a blade) or 2 (a tower)")
    rot_rpm = _at_least(r, "rot_rpm", "rot_rpm (the rotor speed, rpm)", 0.0)
    rpm_mult = _at_least(r, "rpm_mult", "rpm_mult (the rotor-speed multiplier)", 0.0)
    radius = _at_least(r, "radius", "radius (the rotor tip radius, or the tower height, m)", 0.0)
    hub_rad = _at_least(r, "hub_rad", "hub_rad (the hub radius, or the tower's rigid-base height, m)", 0.0)
    if beam_type == 1 and not radius > hub_rad:
        raise InvalidInputError(
            r.where(r.at["radius"] - 1), radius, f"radius: a rotor tip radius larger than hub_rad = {hub_rad:g}"
        )
    precone = r.real("precone", "precone (the built-in precone angle, deg)")
    bl_thp = r.real("bl_thp", "bl_thp (the blade pitch setting, deg)")
    hub_conn = r.integer("hub_conn", "hub_conn (the root boundary condition)")
    if hub_conn not in (1, 2, 3):
        extension = " (4, pinned-free, is pyBModes's extension, which BModes does not read)" if hub_conn == 4 else ""
        raise InvalidInputError(
            r.where(r.pos - 1),
            hub_conn,
            f"hub_conn: 1 (cantilevered), 2 (free-free) or 3 (axial and torsion constraints only){extension}",
        )
    modepr = r.integer("modepr", "modepr (the number of modes to print)")
    if modepr < 1:
        raise InvalidInputError(r.where(r.pos - 1), modepr, "modepr: the number of modes to print, 1 or more")
    tab_delim = r.logical("tab_delim", "TabDelim (tab-delimited output tables)")
    mid_node_tw = r.logical("mid_node_tw", "mid_node_tw (output the twist at mid-nodes)")
    return _GeneralParameters(
        title=title, echo=echo, beam_type=beam_type, rot_rpm=rot_rpm, rpm_mult=rpm_mult, radius=radius,
        hub_rad=hub_rad, precone=precone, bl_thp=bl_thp, hub_conn=hub_conn, modepr=modepr, tab_delim=tab_delim,
        mid_node_tw=mid_node_tw,
    )  # fmt: skip


def _read_tip_mass(r: _Reader) -> TipMass:
    """The blade-tip or tower-top mass block, tip_mass to iyz_tip, refusing a negative mass or
    moment of inertia."""
    r.comment("the blank line before the tip-mass block")
    r.comment("the tip-mass comment line")
    tip = {key: r.real(key, what) for key, what in _TIP}
    for key in ("tip_mass", "ixx", "iyy", "izz"):
        if tip[key] < 0:
            what = dict(_TIP)[key]
            raise InvalidInputError(r.where(r.at[key] - 1), tip[key], f"{what}: 0 or more")
    return TipMass(**tip)


def _read_property_identifiers(r: _Reader) -> tuple[int, str, int]:
    """The distributed-property identifiers: id_mat (1 only), the section-file name as written
    and the 0-based line of that name."""
    r.comment("the blank line before the distributed-property identifiers")
    r.comment("the distributed-property comment line")
    id_mat = r.integer("id_mat", "id_mat (the material type)")
    if id_mat != 1:
        raise InvalidInputError(r.where(r.pos - 1), id_mat, "id_mat: 1 (isotropic, the only type BModes reads)")
    written, k_file = r.string("sec_props_file", "sec_props_file (the name of the section-property file)")
    return id_mat, written, k_file


def _read_multipliers(r: _Reader) -> PropertyMultipliers:
    """The ten property scaling factors, refusing an inertia multiplier below 0 and another one,
    but for the offsets', that is not positive."""
    r.comment("the blank line before the property scaling factors")
    r.comment("the property-scaling comment line")
    factors = {key: r.real(key, f"{key} (the multiplier of {what})") for key, what in _MULTIPLIERS}
    for key, what in _MULTIPLIERS:
        value = factors[key]
        floor_ok = value >= 0 if key in ("flp_iner_mult", "lag_iner_mult") else value > 0
        if "offst" not in key and not floor_ok:
            bound = "0 or more" if key in ("flp_iner_mult", "lag_iner_mult") else "positive"
            raise InvalidInputError(r.where(r.at[key] - 1), value, f"{key}: the multiplier of {what}, {bound}")
    return PropertyMultipliers(**factors)


def _read_discretization(r: _Reader) -> tuple[int, FloatArray]:
    """The finite-element discretization: nselt (1 to 100000) and the nselt + 1 element boundaries
    el_loc, which must rise strictly from 0 to 1."""
    r.comment("the blank line before the finite-element discretization")
    r.comment("the finite-element comment line")
    nselt = r.integer("nselt", "nselt (the number of elements)")
    if not 1 <= nselt <= 100_000:
        raise InvalidInputError(r.where(r.pos - 1), nselt, "nselt: the number of elements, 1 to 100000")
    r.comment("the el_loc comment line")
    el_loc, k_el = r.reals("el_loc", nselt + 1, f"el_loc (the nselt + 1 = {nselt + 1} element boundaries)")
    _check_fractions(el_loc, r.where(k_el), "el_loc", "the element boundaries")
    return nselt, el_loc


def _flexible_length(r: _Reader, radius: float, hub_rad: float, support: TowerSupport | None) -> float:
    """The flexible length radius + draft − hub_rad (draft 0 without a platform), refusing, at the
    hub_rad line, a length that is not positive."""
    draft = 0.0 if support is None else support.draft
    length = radius + draft - hub_rad
    if not length > 0:
        raise InvalidInputError(
            r.where(r.at["hub_rad"] - 1),
            hub_rad,
            f"hub_rad: a rigid-base height below radius + draft = {radius + draft:g}",
        )
    return length


def _section_file(r: _Reader, bmi: Path, written: str, k_file: int) -> Path:
    """The section-property file named ``written`` (on the 0-based line ``k_file``), resolved
    beside the ``.bmi`` file ``bmi``, refusing one that is missing or a folder (with a hint when an
    unquoted name holds a '/' or ',', where BModes's read stops)."""
    sec_path = (bmi.parent / written.replace("\\", "/")).resolve()
    if not sec_path.is_file():
        quoted = r.lines[k_file].lstrip(_BLANKS)[:1] in ("'", '"')
        hint = ""
        if not quoted and re.search(r"[/,]", r.lines[k_file]):
            hint = "; BModes reads an unquoted name only up to a '/' or ',': quote the name"
        state = "is a folder" if sec_path.is_dir() else "is missing"
        raise InvalidInputError(
            r.where(k_file), written, f"sec_props_file: an existing section-property file ({sec_path} {state}){hint}"
        )
    return sec_path


def _check_scaled_offsets(
    r: _Reader, multipliers: PropertyMultipliers, sections: SectionTable, beam_type: int, length: float
) -> None:
    """Refuse, at its multiplier's line, a cg_offst_mult or tc_offst_mult that makes an offset of the
    scaled section table larger than the flexible ``length``."""
    scaled = multipliers.apply(sections, beam_type=beam_type)
    for key, column in (("cg_offst_mult", "cg_offset"), ("tc_offst_mult", "tc_offset")):
        values = np.abs(getattr(scaled, column))
        if np.any(values > length):
            raise InvalidInputError(
                r.where(r.at[key] - 1),
                getattr(multipliers, key),
                f"{key}: it makes an offset of {float(values.max()):g} m, larger than the flexible length {length:g} m",
            )


def _at_least(r: _Reader, key: str, what: str, floor: float) -> float:
    value = r.real(key, what)
    if value < floor:
        raise InvalidInputError(r.where(r.pos - 1), value, f"{key}: {floor:g} or more")
    return value


def _check_fractions(values: FloatArray, where: str, name: str, what: str) -> None:
    """``values`` rise strictly from 0 to 1 (el_loc)."""
    if abs(values[0]) > _END_TOLERANCE or abs(values[-1] - 1) > _END_TOLERANCE:
        end = "first" if abs(values[0]) > _END_TOLERANCE else "last"
        shown = float(values[0] if end == "first" else values[-1])
        raise InvalidInputError(where, shown, f"{name}: {what} must run from 0 to 1 (the {end} is {shown:g})")
    bad = np.nonzero(np.diff(values) <= 0)[0]
    if bad.size:
        i = int(bad[0]) + 1
        raise InvalidInputError(
            where, float(values[i]), f"{name}: {what} must increase; value {i + 1} is not above value {i}"
        )


def _tower_support(r: _Reader, nselt: int) -> tuple[int, TowerSupport | None]:
    """tow_support and its block (BModes reads them for a tower only)."""
    r.comment("the blank line before the tower-support block")
    r.comment("the tower-support comment line")
    tow_support = r.integer("tow_support", "tow_support (the additional tower support)")
    if tow_support not in (0, 1, 2):
        raise InvalidInputError(
            r.where(r.pos - 1), tow_support, "tow_support: 0 (none), 1 (tension wires, or a platform) or 2 (a platform)"
        )
    if tow_support == 0:
        return 0, None
    if tow_support == 2:
        return 2, TowerSupport(tow_support=2, layout="platform", platform=_platform(r))
    # BModes's source reads a comment line and the wire block; the docs/examples decks have a
    # platform block first, whose first line (draft) is a number where the comment would be
    following = _items(r.lines[r.pos])[0] if r.pos < len(r.lines) else []
    if following and _is_number(following[0]):
        platform = _platform(r)
        r.comment("the blank line before the tension-wire block")
        return 1, TowerSupport(tow_support=1, layout="platform+wires", platform=platform, wires=_wires(r, nselt))
    return 1, TowerSupport(tow_support=1, layout="wires", wires=_wires(r, nselt))


def _matrix(r: _Reader, key: str, size: int, what: str) -> FloatArray:
    rows = [r.reals(f"{key}[{i + 1}]", size, f"{key} (row {i + 1} of {what})")[0] for i in range(size)]
    r.at[key] = r.at[f"{key}[1]"]
    return np.array(rows)


def _distribution(r: _Reader, count_key: str, z_key: str, value_key: str, what: str) -> tuple[FloatArray, FloatArray]:
    count = r.integer(count_key, f"{count_key} (the number of stations of the distributed {what})")
    if not 0 <= count <= 100_000:
        raise InvalidInputError(r.where(r.pos - 1), count, f"{count_key}: 0 or more stations")
    z, _ = r.reals(z_key, count, f"{z_key} (the {count} heights of the distributed {what}, m)")
    values, _ = r.reals(value_key, count, f"{value_key} (the {count} values of the distributed {what})")
    return z, values


def _platform(r: _Reader) -> Platform:
    draft = r.real("draft", "draft (the depth of the tower base below the ground or MSL, m)")
    cm_pform = r.real("cm_pform", "cm_pform (the depth of the platform c.m. below MSL, m)")
    mass_pform = r.real("mass_pform", "mass_pform (the platform mass, kg)")
    if mass_pform < 0:
        raise InvalidInputError(r.where(r.pos - 1), mass_pform, "mass_pform: the platform mass, 0 or more")
    r.comment("the platform-inertia comment line")
    inertia = _matrix(r, "i_matrix_pform", 3, "the platform's 3x3 inertia matrix, kg m^2")
    ref_msl = r.real("ref_msl", "ref_msl (the depth of the platform reference point below MSL, m)")
    r.comment("the hydro_M comment line")
    hydro_m = _matrix(r, "hydro_M", 6, "the 6x6 hydrodynamic added-mass matrix")
    r.comment("the hydro_K comment line")
    hydro_k = _matrix(r, "hydro_K", 6, "the 6x6 hydrodynamic stiffness matrix")
    r.comment("the mooring_K comment line")
    mooring_k = _matrix(r, "mooring_K", 6, "the 6x6 mooring stiffness matrix")
    r.comment("the blank line before the distributed added mass")
    r.comment("the distributed-added-mass comment line")
    z_m, m = _distribution(r, "n_secs_m_distr", "z_distr_m", "distr_m", "added mass, kg/m")
    r.comment("the blank line before the distributed stiffness")
    r.comment("the distributed-stiffness comment line")
    z_k, k = _distribution(r, "n_secs_k_distr", "z_distr_k", "distr_k", "stiffness, N/m^2")
    return Platform(
        draft=draft, cm_pform=cm_pform, mass_pform=mass_pform, i_matrix_pform=inertia, ref_msl=ref_msl,
        hydro_M=hydro_m, hydro_K=hydro_k, mooring_K=mooring_k, z_distr_m=z_m, distr_m=m, z_distr_k=z_k, distr_k=k,
    )  # fmt: skip


def _wires(r: _Reader, nselt: int) -> TensionWires:
    r.comment("the 'Tension wires data' comment line")
    count = r.integer("n_attachments", "n_attachments (the number of wire-attachment locations)")
    if not 0 <= count <= 100_000:
        raise InvalidInputError(r.where(r.pos - 1), count, "n_attachments: 0 or more attachment locations")
    n_wires, k = r.integers("n_wires", count, f"n_wires (the number of wires at each of the {count} locations)")
    for n in n_wires:
        if n < 3:
            raise InvalidInputError(r.where(k), n, "n_wires: 3 or more wires at each location")
    nodes, k = r.integers("node_attach", count, f"node_attach (the FE node of each of the {count} locations)")
    for node in nodes:
        if not 2 <= node <= nselt + 1:
            raise InvalidInputError(r.where(k), node, f"node_attach: a node from 2 to nselt + 1 = {nselt + 1}")
    stiffness, k = r.reals("wire_stfness", count, f"wire_stfness (the wire spring constant at each of {count}, N/m)")
    if np.any(stiffness < 0):
        raise InvalidInputError(r.where(k), float(stiffness.min()), "wire_stfness: a spring constant, 0 or more")
    angles, k = r.reals("th_wire", count, f"th_wire (the wire angle at each of the {count} locations, deg)")
    if np.any((angles < 0) | (angles > 90)):
        raise InvalidInputError(r.where(k), float(angles[(angles < 0) | (angles > 90)][0]), "th_wire: 0 to 90 deg")
    return TensionWires(n_wires=n_wires, node_attach=nodes, wire_stiffness=stiffness, th_wire=angles)


# --- the section-property file ----------------------------------------------------------------------


def _read_sections(path: Path, length: float, beam_type: int) -> tuple[SectionTable, tuple[int, ...]]:
    """The section table and the 1-based line of each row, checked against the flexible ``length``."""
    name = str(path)
    r = _Reader(name, _read_lines(path, name, name, "section-property file"))
    r.comment("the header line of the section-property file")
    n_secs = r.integer("n_secs", "n_secs (the number of sections)")
    k_count = r.pos - 1
    if not 2 <= n_secs <= 100_000:
        raise InvalidInputError(r.where(k_count), n_secs, "n_secs: the number of sections, 2 or more")
    r.comment("the blank line after n_secs")
    r.comment("the column-titles line")
    r.comment("the column-units line")
    rows: list[list[float]] = []
    lines: list[int] = []
    for _ in range(n_secs):
        while r.pos < len(r.lines) and _is_blank(r.lines[r.pos]):
            r.pos += 1
        items = _items(r.lines[r.pos])[0] if r.pos < len(r.lines) else []
        if not items or not _is_number(items[0]):
            end = "the file ends" if r.pos >= len(r.lines) else f"line {r.pos + 1} is {r.lines[r.pos].strip()[:40]!r}"
            raise InvalidInputError(
                r.where(k_count),
                n_secs,
                f"n_secs: the number of rows below the column units; the table has {len(rows)} ({end})",
            )
        k = r.pos
        r.pos += 1
        numbers = 0
        while numbers < len(items) and _is_number(items[numbers]):
            numbers += 1
        if numbers > len(_COLUMNS):
            raise InvalidInputError(r.where(k), numbers, f"13 numbers on a row ({_NAMES}); this row has {numbers}")
        if numbers < len(_COLUMNS):
            column = _COLUMNS[numbers][1]
            if numbers < len(items):
                raise InvalidInputError(
                    r.where(k), _shown(items[numbers]), f"{column} (column {numbers + 1}): a number"
                )
            raise InvalidInputError(
                r.where(k), numbers, f"13 numbers on a row ({_NAMES}); this row has {numbers}, with no {column}"
            )
        rows.append([_real(item.text, r.where(k), _COLUMNS[j][1]) for j, item in enumerate(items[: len(_COLUMNS)])])
        lines.append(k + 1)
    while r.pos < len(r.lines) and _is_blank(r.lines[r.pos]):
        r.pos += 1
    if r.pos < len(r.lines):
        items = _items(r.lines[r.pos])[0]
        if items and _is_number(items[0]):
            raise InvalidInputError(
                r.where(k_count), n_secs, f"n_secs: the number of rows; line {r.pos + 1} is a row too"
            )
    table = np.array(rows)
    _check_sections(table, name, lines, length, beam_type)
    return SectionTable.from_rows(table), tuple(lines)


def _check_sections(table: FloatArray, name: str, lines: list[int], length: float, beam_type: int) -> None:
    """sec_loc rises strictly from 0 to 1; the mass and stiffnesses are positive, the inertias not
    negative and the offsets no longer than the flexible length."""
    span = table[:, 0]
    outside = np.nonzero((span < -_END_TOLERANCE) | (span > 1 + _END_TOLERANCE))[0]
    if outside.size:
        i = int(outside[0])
        raise InvalidInputError(f"{name}:{lines[i]}", float(span[i]), "sec_loc: a span station from 0 to 1")
    bad = np.nonzero(np.diff(span) <= 0)[0]
    if bad.size:
        i = int(bad[0]) + 1
        raise InvalidInputError(
            f"{name}:{lines[i]}",
            float(span[i]),
            f"sec_loc: the stations must increase (the row above has {span[i - 1]:g})",
        )
    for i, end in ((0, 0.0), (len(span) - 1, 1.0)):
        if abs(span[i] - end) > _END_TOLERANCE:
            raise InvalidInputError(
                f"{name}:{lines[i]}",
                float(span[i]),
                f"sec_loc: the stations must run from 0 to 1 (this one must be {end:g})",
            )
    flexible = "radius - hub_rad" if beam_type == 1 else "radius + draft - hub_rad"
    for j in range(3, len(_COLUMNS)):
        values = table[:, j]
        if j in (3, 6, 7, 8, 9):
            failing, allowed = values <= 0, "a positive " + ("mass per length" if j == 3 else "stiffness")
        elif j in (4, 5):
            failing, allowed = values < 0, "a mass moment of inertia, 0 or more"
        else:
            failing = np.abs(values) > length
            allowed = f"an offset no larger than the flexible length {flexible} = {length:g} m"
        if np.any(failing):
            i = int(np.argmax(failing))
            column = _COLUMNS[j][1]
            raise InvalidInputError(f"{name}:{lines[i]}", float(values[i]), f"{column} (column {j + 1}): {allowed}")


# --- the doctests' deck ------------------------------------------------------------------------------


def _example_deck(folder: Path) -> Path:
    """Write a small blade deck (a uniform 9.5-m blade, two elements) and its section file into
    ``folder``; the ``.bmi`` file's path."""
    tip = ["tip_mass", "cm_loc", "cm_axial", "ixx_tip", "iyy_tip", "izz_tip", "ixy_tip", "izx_tip", "iyz_tip"]
    mults = [key for key, _ in _MULTIPLIERS]
    bmi = [
        "======================   BModes v3.00 Main Input File  ==================",
        "A uniform 9.5-m blade",
        "",
        "--------- General parameters ----------------------------------------------",
        "f         Echo        Echo input file contents to *.echo file if true.",
        "1         beam_type   1: blade, 2: tower (-)",
        "30.0      rot_rpm:    rotor speed (rpm)",
        "1.0       rpm_mult:   rotor speed multiplicative factor (-)",
        "10.0      radius:     rotor tip radius measured along coned blade axis (m)",
        "0.5       hub_rad:    hub radius measured along coned blade axis (m)",
        "0.        precone:    built-in precone angle (deg)",
        "0.        bl_thp:     blade pitch setting (deg)",
        "1         hub_conn:   1: cantilevered; 2: free-free; 3: only axial and torsion constraints (-)",
        "6         modepr:     number of modes to be printed (-)",
        "t         TabDelim    (true: tab-delimited output tables; false: space-delimited tables)",
        "f         mid_node_tw (true: output twist at mid-node of elements; false: no mid-node outputs)",
        "",
        "--------- Blade-tip or tower-top mass properties ---------------------------",
        *(f"0.        {label}" for label in tip),
        "",
        "--------- Distributed-property identifiers ---------------------------------",
        "1         id_mat:     material_type [1: isotropic]",
        "'uniform_secs.dat'    sec_props_file   name of beam section properties file (-)",
        "",
        "Property scaling factors..............................",
        "1.1       sec_mass_mult:   mass density multiplier (-)",
        *(f"1.0       {label}:" for label in mults[1:]),
        "",
        "--------- Finite element discretization ------------------------------------",
        "2         nselt:     no of blade or tower elements (-)",
        "Distance of element boundary nodes from blade root (normalized wrt blade length), el_loc()",
        "0.  0.5  1.0",
    ]
    row = "0.0  0.0  0.0  100.0  1.0  1.0  1.0d7  4.0d7  1.0d6  1.0d9  0.0  0.0  0.0"
    secs = ["Uniform blade", "2   n_secs:   number of blade sections (-)", "", _NAMES, "(-) ...", row, "1.0" + row[3:]]
    (folder / "uniform_secs.dat").write_text("\n".join(secs) + "\n", encoding="utf-8")
    path = folder / "uniform.bmi"
    path.write_text("\n".join(bmi) + "\n", encoding="utf-8")
    return path


# --- the deck as a pretwist beam ---------------------------------------------------------------------

def bmodes_beam(deck: BModesDeck, *, compat: bool = False) -> tuple[Beam, Ends, Scaling]:
    """A blade deck (beam_type 1) as a coupled pretwist beam, its ends and its SI scaling.

    The deck is read as its labels say (``compat=False``), with the multipliers applied
    (:attr:`BModesDeck.scaled_sections`); L = radius − hub_rad, ξ = sec_loc, EI_ref = flp_stff
    and m_ref = mass_den at the root, every law piecewise linear in ξ (BModes interpolates
    linearly):

    * B1 = flp_stff/EI_ref (flap), B2 = edge_stff/EI_ref, M = mass_den/m_ref;
      θ = str_tw + bl_thp and θᵢ = tw_iner + bl_thp, in radians, positive as given;
    * G = tor_stff/EI_ref, A = axial_stff·L²/EI_ref, I_f = flp_iner/(m_ref L²),
      I_e = edge_iner/(m_ref L²);
    * the offsets from the shear centre (pretwist's fields are motions of the elastic axis), over
      L: e_g = (cg − sc)/L and e_t = (tc − sc)/L, each offset times its own multiplier;
    * the rotation: η of rot_rpm·rpm_mult, δ = hub_rad/L, the precone in radians;
    * hub_conn (:func:`bmodes_ends`) at the root, the tip free; the tip mass at the tip, with
      iyy_tip (flap, about the axis of W'), ixx_tip (lag, about the axis of V') and izz_tip
      (torsion) as its rotary inertias over m_ref L³.

    With ``compat=True`` the deck is read as BModes v3.00 reads it: e_g = cg/L (BModes keeps the
    cg from the reference line), e_t = tc_offst_mult·sc_offst_mult·(tc − sc)/L, the precone 0
    (it has no effect on BModes's modes), and the tip mass's transverse offset taken from the
    cm_axial line (:meth:`TipMass.bmodes_offsets`).  What BModes leaves out of the physics (the
    tip mass's centrifugal tension, the axial spin softening, the tension-centre term A e_t² κ²)
    stays in: ``compat`` changes how the deck is read, not the model.

    The tip mass is a rigid end body with its offsets and inertia tensor (:func:`_with_tip_body`).
    Refused, each with the file and line: a tower deck; tip inertias and products that make no
    inertia tensor; an offset from the shear centre longer than the span; a zero polar inertia;
    and whatever :class:`Beam` refuses, named by the deck.

    Parameters
    ----------
    deck
        A deck, as :func:`read_bmodes` reads it.
    compat
        Read the deck as BModes v3.00 does (see above) rather than as its labels say.

    Returns
    -------
    (Beam, Ends, Scaling)
        The coupled beam (carrying its scaling and turning at the deck's speed), the ends of
        hub_conn, and the scaling L, EI_ref, m_ref.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     beam, ends, scaling = bmodes_beam(read_bmodes(_example_deck(Path(folder))))
    >>> scaling.length, round(scaling.mass, 9), beam.is_coupled, ends.torsion  # m_ref: 100 kg/m x sec_mass_mult 1.1
    (9.5, 110.0, True, (inf, 0.0))
    >>> round(float(beam.coupled.torsion(np.array([0.5]))[0]), 6)  # GJ / EI_ref = 1e6 / 1e7
    0.1
    >>> round(float(beam.coupled.axial(np.array([0.0]))[0]), 3)  # EA L^2 / EI_ref = 1e9 * 9.5^2 / 1e7
    9025.0
    """
    if deck.beam_type != 1:
        raise InvalidInputError(
            _line(deck, "beam_type"), deck.beam_type, "beam_type: a blade deck (1); tower decks (2) are not read yet"
        )
    table = deck.scaled_sections
    length = deck.length
    try:
        scaling = Scaling(length=length, rigidity=float(table.flap_stiffness[0]), mass=float(table.mass[0]))
    except InvalidInputError as exc:
        raise _named(exc, f"{deck.sec_props_file}:{deck.section_lines[0]}") from None
    xi = table.span.copy()
    xi[0], xi[-1] = 0.0, 1.0  # the reader admits 1e-9 at the ends; the laws span [0, 1] exactly
    cg, tc = _offsets(deck, table, compat)
    _check_section(deck, table, cg, tc, length, compat)
    theta = np.deg2rad(table.structural_twist_deg + deck.bl_thp)
    inertial = np.deg2rad(table.inertial_twist_deg + deck.bl_thp)
    inertia = scaling.mass * length**2

    def law(values: FloatArray) -> dict[str, FloatArray]:
        return {"xi": xi, "value": np.asarray(values, dtype=np.float64)}

    try:
        beam = Beam.principal(
            B1=law(scaling.rigidity_ratio(table.flap_stiffness)), B2=law(scaling.rigidity_ratio(table.edge_stiffness)),
            twist=law(theta), M=law(scaling.mass_ratio(table.mass)),
        )  # fmt: skip
        flap_inertia: object = law(table.flap_inertia / inertia)
        edge_inertia: object = law(table.edge_inertia / inertia)
        if compat:  # BModes interpolates the radii of gyration I/m, not the inertias (BModes.f90:1114-1140)
            flap_inertia, edge_inertia = (
                _mass_times_ratio(xi, scaling.mass_ratio(table.mass), column / inertia / scaling.mass_ratio(table.mass))
                for column in (table.flap_inertia, table.edge_inertia)
            )
        section = CoupledSection.of(
            torsion=law(scaling.rigidity_ratio(table.torsion_stiffness)),
            flap_inertia=flap_inertia, edge_inertia=edge_inertia,
            axial=law(table.axial_stiffness * length**2 / scaling.rigidity), inertial_twist=law(inertial),
            # a zero offset is no offset (BModes's energy refuses a coned blade with an offset centre of mass)
            cg_offset=law(cg / length) if np.any(cg) else None,
            tension_offset=law(tc / length) if np.any(tc) else None,
            bmodes=compat,  # BModes's energy too: no A e_t² κ², no axial spin softening, no tip-mass rotation
        )  # fmt: skip
    except InvalidInputError as exc:
        raise _named(exc, deck.sec_props_file) from None
    beam = beam.with_coupling(section).with_scaling(scaling)
    beam = _rotating(deck, beam, scaling, compat)
    return _with_tip_body(deck, beam, scaling, float(theta[-1]), compat), bmodes_ends(deck.hub_conn), scaling


def bmodes_ends(hub_conn: int) -> Ends:
    """The ends of a blade deck's ``hub_conn``, the tip free.

    1 cantilevered: W, W', V, V', Φ and U held at the root; 2 free–free: nothing held, Φ and U
    included; 3 only the axial motion U and the twist Φ held at the root, bending free
    (β1..β4 = 0).

    Parameters
    ----------
    hub_conn
        1, 2 or 3, as in the deck.

    Returns
    -------
    Ends
        β1..β8 with the springs on the twist and the axial motion, (root, tip).

    Examples
    --------
    >>> ends = bmodes_ends(3)
    >>> ends.beta[:4], ends.torsion, ends.axial
    ((0.0, 0.0, 0.0, 0.0), (inf, 0.0), (inf, 0.0))
    """
    held, free = (math.inf, 0.0), (0.0, 0.0)
    if hub_conn == 1:
        return Ends(beta=(math.inf,) * 4 + (0.0,) * 4, torsion=held, axial=held)
    if hub_conn == 2:
        return Ends(beta=(0.0,) * 8, torsion=free, axial=free)
    if hub_conn == 3:
        return Ends(beta=(0.0,) * 8, torsion=held, axial=held)
    raise InvalidInputError("hub_conn", hub_conn, "1 (cantilevered), 2 (free-free) or 3 (axial and torsion only)")


def _line(deck: BModesDeck, key: str) -> str:
    """``file:line`` of the value ``key`` of the ``.bmi`` file."""
    return f"{deck.path}:{deck.lines[key]}" if key in deck.lines else deck.path


def _named(exc: InvalidInputError, where: str) -> InvalidInputError:
    """``exc`` of a law or a setting made from a deck, named by the file (and line) it came from."""
    return InvalidInputError(f"{where} ({exc.field})", exc.value, exc.allowed)


def _offsets(deck: BModesDeck, table: SectionTable, compat: bool) -> tuple[FloatArray, FloatArray]:
    """The chordwise offsets [m] of the centre of mass and the tension centre that the beam takes:
    from the shear centre, each times its own multiplier (the labels), or as BModes takes them
    (the cg from the reference line; the tension centre from the shear centre, times both
    multipliers, as :meth:`PropertyMultipliers.apply` has already formed it)."""
    if compat:
        return np.asarray(table.cg_offset), np.asarray(table.tc_offset - table.sc_offset)
    m, raw = deck.multipliers, deck.sections
    shear = m.sc_offst_mult * raw.sc_offset
    return np.asarray(m.cg_offst_mult * raw.cg_offset - shear), np.asarray(m.tc_offst_mult * raw.tc_offset - shear)


def _check_section(
    deck: BModesDeck, table: SectionTable, cg: FloatArray, tc: FloatArray, length: float, compat: bool
) -> None:
    """Refuse, at its row of the section file, an offset from the shear centre longer than the
    span, or a station without polar inertia (no torsion inertia)."""
    name = deck.sec_props_file
    cg_label = "cg_offst" if compat else "cg_offst - sc_offst"
    for label, values in ((cg_label, cg), ("tc_offst - sc_offst", tc)):
        bad = np.abs(values) > MAX_OFFSET * length
        if np.any(bad):
            i = int(np.argmax(bad))
            raise InvalidInputError(
                f"{name}:{deck.section_lines[i]}", float(values[i]),
                f"{label} (the offset the beam takes, m, with the multipliers): within the flexible length "
                f"{length:g} m",
            )  # fmt: skip
    polar = table.flap_inertia + table.edge_inertia
    if np.any(polar <= 0):
        i = int(np.argmax(polar <= 0))
        raise InvalidInputError(
            f"{name}:{deck.section_lines[i]}", float(polar[i]),
            "flp_iner + edge_iner (the polar mass inertia, with the multipliers): positive, for the torsion",
        )  # fmt: skip


def _rotating(deck: BModesDeck, beam: Beam, scaling: Scaling, compat: bool) -> Beam:
    """The beam turning at the deck's speed, hub radius and precone (0 with ``compat``); a
    rotating blade whose root is not cantilevered (hub_conn 2 or 3 lets it translate rigidly,
    which the spin softening makes unstable) is refused at its hub_conn line."""
    if deck.rotor_speed_rpm != 0 and deck.hub_conn != 1:
        raise InvalidInputError(
            _line(deck, "hub_conn"), deck.hub_conn,
            f"hub_conn: 1 (cantilevered) for a rotating blade (rot_rpm*rpm_mult = {deck.rotor_speed_rpm:g}); "
            "a root free to translate has no modes under spin softening (give rot_rpm = 0 for hub_conn 2 or 3)",
        )  # fmt: skip
    precone = 0.0 if compat else math.radians(deck.precone)
    try:
        return beam.rotating(
            scaling.eta(deck.rotor_speed_rpm), hub_radius=scaling.hub_radius(deck.hub_rad), precone=precone
        )
    except InvalidInputError as exc:
        key = {"rotation.precone": "precone", "rotation.hub_radius": "hub_rad"}.get(exc.field, "rot_rpm")
        raise _named(exc, _line(deck, key)) from None


def _with_tip_body(deck: BModesDeck, beam: Beam, scaling: Scaling, tip_twist: float, compat: bool) -> Beam:
    """The beam with the deck's tip mass as a rigid end body (none when the block is all 0).

    As the labels say (``compat=False``): the centre of mass lies ``cm_axial`` beyond the tip
    along the span and ``cm_loc`` along the tip section's y reference axis, the chord, which
    turns with the tip's structural twist and the pitch (``tip_twist``, the angle of
    :class:`CoupledSection`'s chord direction (cos θ, sin θ)); the inertias and products are
    about the tip section's axes x_r (flapwise normal), y_r (chord), z_r (span), turned with
    it.  With ``compat``, BModes v3.00's reading (``BldVib.f90``:679-724): the offset of
    :meth:`TipMass.bmodes_offsets` along V and nothing along the span, in the blade's axes at
    every twist.  Both take the products into pretwist's tensor as BModes's code maps them:
    (J_xy, J_yz, J_zx) = (iyz_tip, −ixy_tip, izx_tip) in the beam's axes (x span, y lag, z
    flap), before the turn to the tip section."""
    tip = deck.tip_mass
    values = (tip.tip_mass, tip.cm_loc, tip.cm_axial, tip.ixx, tip.iyy, tip.izz, tip.ixy, tip.izx, tip.iyz)
    if not any(values):
        return beam
    for key in ("cm_axial", "cm_loc"):  # as written, before BModes's reading or the turn mixes them
        if abs(getattr(tip, key)) > deck.length:
            raise InvalidInputError(
                _line(deck, key), getattr(tip, key),
                f"{dict(_TIP)[key]}: within the flexible length {deck.length:g} m of the tip",
            )  # fmt: skip
    if compat:
        transverse, axial = tip.bmodes_offsets(deck.beam_type, deck.sections.n_secs)
        offset, angle = np.array([axial, transverse, 0.0]), 0.0
    else:
        offset, angle = np.array([tip.cm_axial, tip.cm_loc, 0.0]), tip_twist
    # the tensor in the blade's axes at zero twist (x span, y lag, z flap), then turned about x
    tensor = np.array([[tip.izz, -tip.iyz, -tip.izx], [-tip.iyz, tip.iyy, tip.ixy], [-tip.izx, tip.ixy, tip.ixx]])
    if np.linalg.eigvalsh(tensor)[0] < -1e-12 * float(np.trace(tensor)):
        raise InvalidInputError(
            _line(deck, "ixy"), tip.ixy,
            "ixy_tip, izx_tip, iyz_tip (the tip mass's products of inertia, kg m^2): with ixx_tip, iyy_tip and "
            "izz_tip, an inertia tensor (positive semi-definite)",
        )  # fmt: skip
    c, s = math.cos(angle), math.sin(angle)
    turn = np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])
    tensor, offset = turn @ tensor @ turn.T, turn @ offset
    j, length = scaling.end_inertia, scaling.length
    try:
        body = EndMass(
            at=1.0, mass=scaling.end_mass(tip.tip_mass),
            inertia_torsion=j(float(tensor[0, 0])), inertia_W=j(float(tensor[1, 1])), inertia_V=j(float(tensor[2, 2])),
            offset=(float(offset[0]) / length, float(offset[1]) / length, float(offset[2]) / length),
            products=(j(-float(tensor[0, 1])), j(-float(tensor[1, 2])), j(-float(tensor[2, 0]))),
        )  # fmt: skip
    except InvalidInputError as exc:
        key = {"ends.mass.offset": "cm_loc", "ends.mass.products": "ixy"}.get(exc.field, "tip_mass")
        raise _named(exc, _line(deck, key)) from None
    return replace(beam, end_masses=(*beam.end_masses, body))


def _mass_times_ratio(xi: FloatArray, mass: FloatArray, ratio: FloatArray) -> Callable[[FloatArray], FloatArray]:
    """M(ξ)·r(ξ), each read piecewise linearly between the stations: an inertia as BModes forms it
    from its interpolated radius of gyration (the product is piecewise quadratic; the stations,
    which the mass law already makes breakpoints, are where its pieces meet)."""
    xs, ms, rs = (np.array(a, dtype=np.float64) for a in (xi, mass, ratio))

    def inertia(x: FloatArray) -> FloatArray:
        x = np.asarray(x, dtype=np.float64)
        return np.asarray(np.interp(x, xs, ms) * np.interp(x, xs, rs), dtype=np.float64)

    return inertia
