"""BModes v3.00's finite-element model of a rotating blade, re-implemented from its Fortran.

An independent reference for the tests: numpy and scipy only, nothing from pretwist.  It is
written from NREL's BModes v3.00.00 source (``src/bmodes/*.f90`` of ``old-NWTC/BModes``) and
reproduces what that code computes, including where it departs from its deck's labels or
leaves physics out; each departure is a switch of :class:`Fidelity` whose default is BModes's
own behaviour, so a test can measure what the departure is worth.  ``docs/theory_coupled.md``
derives the model and lists the departures with their Fortran lines.

The model (``Struct.f90``, ``Struct``, the branch ``ielrot(l) /= 1`` with ``indrns = -1``):

* fields along the reference axis x (from the rotation axis, over the radius R): axial u, lag v
  (in the plane of rotation), flap w (out of it) and twist φ;
* a 15-dof element: u cubic Lagrange on 4 nodes (ξ = 0, 1/3, 2/3, 1), v and w Hermite cubics
  (value and slope at each end), φ quadratic Lagrange on 3 nodes (ξ = 0, 1/2, 1);
* section properties constant over an element, interpolated linearly in the section table at
  the element's midpoint (``BModes.f90`` 1114-1140); the pitch-plus-twist angle θ interpolated
  at each of the 6 Gauss points (``Struct.f90`` 974-993);
* centrifugal tension T(x) = Ω² ∫ m x dx from the tip, exact for the element-constant mass
  (``BldVib.f90`` 286-292, ``Struct.f90`` 1084), spin softening −mΩ² on v only, the propeller
  moment Ω² m (k₂² − k₁²) cos 2θ on φ, and the cg-offset centrifugal couplings;
* a tip mass, its offsets and inertia tensor in the mass matrix only (``BldVib.f90`` 677-709);
* everything non-dimensional with m_ref = 10 kg/m, Ω_ref = 10 rad/s and the radius R.

For converged values of the same model, :data:`CONVERGED` samples the section table's continuous
law at the Gauss points, :func:`station_mesh` puts a node on every station (graded where a law
falls steeply) and :func:`refined_frequencies` solves fine meshes without the round-off of a dense
solver; the elements then converge at their optimal h⁴ (bending, torsion) and h⁶ (axial).

Example
-------
>>> import numpy as np
>>> s = Sections.uniform(mass=2.0, flap_stiffness=3.0, edge_stiffness=30.0, torsion_stiffness=1e3,
...                      axial_stiffness=1e6, flap_inertia=1e-4, edge_inertia=1e-4)
>>> f, shapes = bmodes_frequencies(s, radius=1.5, hub_rad=0.0, element_edges=np.linspace(0, 1, 17), count=1)
>>> exact = 1.8751040687**2 * np.sqrt(3.0 / (2.0 * 1.5**4)) / (2 * np.pi)  # the first flap mode, Hz
>>> print(f"{f[0] / exact - 1:.1e}", shapes.dominant())  # h^4: 1.3e-7 on 16 elements
1.3e-07 ['flap']
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field, fields, replace
from pathlib import Path
from typing import Literal

import numpy as np
import scipy.linalg
import scipy.sparse
import scipy.sparse.csgraph
import scipy.sparse.linalg

RM = 10.0  # BModes.f90:388   rm   = 10.0  reference mass per length, kg/m
ROMG = 10.0  # BModes.f90:389 romg = 10.0  reference angular speed, rad/s

# gqi6pt (utilss.f90:218-259) builds its 6 points on [0, 1] from this table: the abscissae
# on [-1, 1] and their weights, written as default-REAL literals (no _ReKi or d0 suffix).
_GAU6 = (0.93246951420315, 0.66120938646627, 0.23861918608320, 0.17132449237917, 0.36076157304814, 0.46791393457269)

# ivecbe (BModes.f90:336): global dof offset (1-based, add 9 (i-1) for element i counted from
# the tip) of local dof j = (u1 u2 u3 u4 | v1 v1' v2 v2' | w1 w1' w2 w2' | φ1 φ2 φ3), 1 = inboard.
_IVECBE = np.array([10, 9, 7, 1, 11, 12, 2, 3, 13, 14, 4, 5, 15, 8, 6])

# local dof slices of the 15-dof element
_U, _V, _W, _PHI = slice(0, 4), slice(4, 8), slice(8, 12), slice(12, 15)

FIELDS = ("flap", "lag", "torsion", "axial")


# ----------------------------------------------------------------------------------------------
# inputs


@dataclass(frozen=True, kw_only=True)
class Sections:
    """The section table of a BModes blade (``sec_props_file``), in SI units, as the deck gives it.

    Every array has shape (n_secs,); ``span`` is the fraction of the flexible length from the root
    (``sec_loc``), increasing.  Columns, in the file's order: ``structural_twist_deg`` (str_tw),
    ``inertial_twist_deg`` (tw_iner), ``mass`` (kg/m), ``flap_inertia`` and ``edge_inertia``
    (kg m), ``flap_stiffness``, ``edge_stiffness``, ``torsion_stiffness`` (N m²),
    ``axial_stiffness`` (N), ``cg_offset``, ``sc_offset``, ``tc_offset`` (m).
    """

    span: np.ndarray
    structural_twist_deg: np.ndarray
    inertial_twist_deg: np.ndarray
    mass: np.ndarray
    flap_inertia: np.ndarray
    edge_inertia: np.ndarray
    flap_stiffness: np.ndarray
    edge_stiffness: np.ndarray
    torsion_stiffness: np.ndarray
    axial_stiffness: np.ndarray
    cg_offset: np.ndarray
    sc_offset: np.ndarray
    tc_offset: np.ndarray

    def __post_init__(self) -> None:
        n = np.asarray(self.span).size
        for f in fields(self):
            value = np.asarray(getattr(self, f.name), dtype=float)
            if value.shape != (n,):
                raise ValueError(f"Sections.{f.name} has shape {value.shape}; every column needs shape ({n},)")
            object.__setattr__(self, f.name, value)
        if n < 2 or np.any(np.diff(self.span) < 0):
            raise ValueError(f"Sections.span = {self.span} must hold at least 2 non-decreasing stations")

    @classmethod
    def uniform(cls, *, twist_deg: float = 0.0, cg_offset: float = 0.0, sc_offset: float = 0.0,
                tc_offset: float = 0.0, **values: float) -> Sections:  # fmt: skip
        """A uniform blade: two stations at span 0 and 1 carrying the same values."""
        two = np.ones(2)
        return cls(span=np.array([0.0, 1.0]), structural_twist_deg=twist_deg * two, inertial_twist_deg=twist_deg * two,
                   cg_offset=cg_offset * two, sc_offset=sc_offset * two, tc_offset=tc_offset * two,
                   **{k: v * two for k, v in values.items()})  # fmt: skip


@dataclass(frozen=True, kw_only=True)
class TipMass:
    """The deck's tip-mass block (``BModes.f90`` 444-455), values as the deck labels them (SI)."""

    mass: float = 0.0
    cm_loc: float = 0.0
    cm_axial: float = 0.0
    ixx: float = 0.0
    iyy: float = 0.0
    izz: float = 0.0
    ixy: float = 0.0
    izx: float = 0.0
    iyz: float = 0.0


@dataclass(frozen=True, kw_only=True)
class Scaling:
    """The deck's ten property multipliers (``BModes.f90`` 474-483)."""

    sec_mass: float = 1.0
    flp_iner: float = 1.0
    lag_iner: float = 1.0
    flp_stff: float = 1.0
    edge_stff: float = 1.0
    tor_stff: float = 1.0
    axial_stff: float = 1.0
    cg_offst: float = 1.0
    sc_offst: float = 1.0
    tc_offst: float = 1.0


@dataclass(frozen=True, kw_only=True)
class Fidelity:
    """Which of BModes v3.00's departures to reproduce; the defaults are what its Fortran does.

    Each flag set the other way replaces BModes's behaviour by what its deck labels say or by the
    physics it leaves out (``docs/theory_coupled.md`` derives each):

    ``tip_offset_read_into_cm_loc``
        BModes.f90:449 reads the ``cm_axial`` line into ``cm_loc``; ``cm_axial`` stays 0.
        False: ``cm_loc`` and ``cm_axial`` as labelled.
    ``cm_loc_negated_per_section``
        BModes.f90:680 negates ``cm_loc`` inside the loop over sections, n_secs times.
        False: negated once (the wind-turbine sign convention the other offsets get).
    ``tc_scaled_by_sc_multiplier``
        BModes.f90:896 scales the tension-centre offset by ``tc_offst_mult*sc_offst_mult``.
    ``cg_referred_to_shear_centre``
        BModes.f90:706 refers the tension centre to the shear centre (tc − sc) but uses the cg
        offset as it is.  True: the cg offset is referred to the shear centre too (cg − sc).
    ``tip_mass_rotation``
        BldVib.f90:279 starts the tension at 0 at the tip: the tip mass adds no centrifugal
        tension and no spin softening.  True: it adds both.
    ``precone``
        btp (precone) reaches only the load vector and the Coriolis matrix, unused for modes
        (Struct.f90:1056, 1204).  True: tension × cos²β, flap spin softening −mΩ² sin²β.
    ``axial_spin_softening``
        Struct.f90:1166 has no −mΩ² u² term.  True: −mΩ² (u cos β − w sin β)² is added.
    ``inertia_product``
        BModes.f90:696-705 rotates the section inertias from tw_iner to str_tw but keeps only the
        diagonal, so the propeller moment loses its product-of-inertia part.  True: kept.
    ``twist_rate_coupling``
        Struct.f90:990 sets th0p = 0, dropping the pretwist-rate tension–torsion coupling
        E(I_flap + I_edge) θ' u' φ' (Struct.f90:1245).  True: θ' of the interpolated twist.
    ``bending_about_tension_centre``
        Struct.f90:1166-1174 pair EA e_A u' with v'', w'' but add no EA e_A² to EI: exact if the
        deck's EI is about the element axis.  True: EI is about the tension centre, so the
        element axis's bending stiffness gains EA e_A² (v'' cos θ + w'' sin θ)².
    ``inertia_about_cg``
        Struct.f90:1302 takes flp_iner + edge_iner as the polar inertia about the element axis.
        True: they are about the cg, so m e_g² is added to it and to the propeller moment.
    ``properties_at_gauss_points``
        BModes.f90:1114-1140 give each element the table's values at its midpoint, which limits
        the convergence on a non-uniform blade to h².  True: the table interpolated at every
        Gauss point, and the tension integrated exactly; h⁴ again.
    ``gauss``
        ``"double"``: the 6-point Gauss rule in double precision; ``"single"``: its table
        rounded to single precision, as default-REAL literals compile without /real_size:64.
    ``gauss_points``
        gqi6pt's 6 points per element (exact to degree 11, which holds every product of the
        shape functions with the piecewise-linear properties, their products and the cubic
        tension; only the trigonometric factors of θ(x) are not polynomial), or more.
    """

    tip_offset_read_into_cm_loc: bool = True
    cm_loc_negated_per_section: bool = True
    tc_scaled_by_sc_multiplier: bool = True
    cg_referred_to_shear_centre: bool = False
    tip_mass_rotation: bool = False
    precone: bool = False
    axial_spin_softening: bool = False
    inertia_product: bool = False
    twist_rate_coupling: bool = False
    bending_about_tension_centre: bool = False
    inertia_about_cg: bool = False
    properties_at_gauss_points: bool = False
    gauss: Literal["double", "single"] = "double"
    gauss_points: int = 6


BMODES = Fidelity()


# ----------------------------------------------------------------------------------------------
# results


@dataclass(frozen=True, kw_only=True)
class ModeShapes:
    """Mode shapes at the element end nodes, root to tip, as BModes prints them, and energy shares.

    ``span`` (n_nodes,) is BModes's span_loc, the fraction of the flexible length.  ``flap``,
    ``flap_slope``, ``lag``, ``lag_slope``, ``twist``, ``axial`` have shape (count, n_nodes) and
    ``twist_mid`` (count, n_elements): the modes' unit-L2-norm vectors (BModes's normev), in
    BModes's non-dimensional units (displacements over R, slopes, radians).  ``kinetic_share``
    and ``strain_share`` (count, 4) are, per field in :data:`FIELDS` order (flap w, lag v,
    torsion φ, axial u), qᵀ M_ff q and qᵀ K_ff q of that field's diagonal block over their sum
    (cross-field terms left out, so each row sums to 1).  ``vectors`` (count, n_free) are the
    reduced unit vectors in BModes's global numbering.
    """

    span: np.ndarray
    flap: np.ndarray
    flap_slope: np.ndarray
    lag: np.ndarray
    lag_slope: np.ndarray
    twist: np.ndarray
    twist_mid: np.ndarray
    axial: np.ndarray
    kinetic_share: np.ndarray
    strain_share: np.ndarray
    vectors: np.ndarray

    def dominant(self, energy: Literal["kinetic", "strain"] = "kinetic") -> list[str]:
        """The field holding the largest share of each mode's energy."""
        share = self.kinetic_share if energy == "kinetic" else self.strain_share
        return [FIELDS[i] for i in np.argmax(share, axis=1)]


@dataclass(frozen=True, kw_only=True)
class Model:
    """The assembled, non-dimensional BModes system and what is needed to read its modes.

    ``stiffness`` and ``mass`` (n_free, n_free) are BModes's gk and gm on the unconstrained dofs,
    ``free`` (n_free,) their 0-based global dof numbers among the 9 n_el + 6, ``field_of`` (n_free,)
    the index into :data:`FIELDS` of each, ``span`` (n_el + 1,) the nodes' span_loc, root to tip.
    """

    stiffness: np.ndarray
    mass: np.ndarray
    free: np.ndarray
    field_of: np.ndarray
    n_elements: int
    span: np.ndarray


# ----------------------------------------------------------------------------------------------
# non-dimensional element properties (BModes.f90)


def gauss_rule(kind: Literal["double", "single"] = "double", count: int = 6) -> tuple[np.ndarray, np.ndarray]:
    """gqi6pt's 6 points and weights on [0, 1], ascending: (6,), (6,); or ``count`` Gauss–Legendre points."""
    if kind == "single" and count != 6:
        raise ValueError(f"count = {count}: the single-precision table (utilss.f90:238) has 6 points")
    gau = np.array(_GAU6, dtype=np.float32 if kind == "single" else np.float64).astype(np.float64)
    if kind == "double":  # the table's 14 digits are the Gauss–Legendre values to ~2e-15
        t, w = np.polynomial.legendre.leggauss(count)
        return 0.5 * (1.0 + t), 0.5 * w
    points = np.concatenate([0.5 * (1.0 - gau[:3]), 0.5 * (1.0 + gau[2::-1])])
    weights = np.concatenate([0.5 * gau[3:], 0.5 * gau[5:2:-1]])
    return points, weights


def _interp_closed(x: np.ndarray, xp: np.ndarray, fp: np.ndarray) -> np.ndarray:
    """BModes.f90:1120-1136: the first table interval with xp[j] <= x <= xp[j+1], linear."""
    j = np.clip(np.searchsorted(xp, x, side="left") - 1, 0, xp.size - 2)
    xfact = (x - xp[j]) / (xp[j + 1] - xp[j])
    return fp[j] + (fp[j + 1] - fp[j]) * xfact


def _moment_to_tip(x: np.ndarray, xp: np.ndarray, mass: np.ndarray) -> np.ndarray:
    """∫ₓ^xp[-1] m(ξ) ξ dξ for the table's piecewise-linear m, exactly (Simpson on each piece)."""

    def piece(a: np.ndarray, b: np.ndarray) -> np.ndarray:  # ∫ₐᵇ m ξ dξ within one table interval
        ma, mb, mc = (_interp_closed(t, xp, mass) for t in (a, b, 0.5 * (a + b)))
        return (b - a) / 6.0 * (ma * a + 4.0 * mc * 0.5 * (a + b) + mb * b)

    whole = piece(xp[:-1], xp[1:])
    after = np.concatenate([np.cumsum(whole[::-1])[::-1][1:], [0.0]])  # ∫ from xp[j+1] to the tip
    j = np.clip(np.searchsorted(xp, x, side="right") - 1, 0, xp.size - 2)
    return piece(x, xp[j + 1]) + after[j]


def _interp_twist(x: np.ndarray, xp: np.ndarray, fp: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Struct.f90:976-982: the interval with xp[j] <= x < xp[j+1]; the value and its slope."""
    j = np.clip(np.searchsorted(xp, x, side="right") - 1, 0, xp.size - 2)
    slope = (fp[j + 1] - fp[j]) / (xp[j + 1] - xp[j])
    return fp[j] + (fp[j + 1] - fp[j]) * (x - xp[j]) / (xp[j + 1] - xp[j]), slope


@dataclass(frozen=True, kw_only=True)
class _Stations:
    """The section table after BModes.f90:658-709 and 883-901: non-dimensional, internal signs."""

    x: np.ndarray  # sec_loc over R
    twist: np.ndarray  # str_tw, rad, sign-flipped (wind-turbine id_form = 1)
    mass: np.ndarray  # amass_den / rm
    k1: np.ndarray  # sq_km1: flap inertia / mass / R²  (rotated to the structural axes)
    k2: np.ndarray  # sq_km2: edge inertia / mass / R²
    k12: np.ndarray  # the product term BModes drops: (edge - flap)/2 sin 2θg / mass / R²
    flap: np.ndarray  # eiy
    edge: np.ndarray  # eiz
    torsion: np.ndarray  # gj
    axial: np.ndarray  # eac
    cg: np.ndarray  # eg
    tc: np.ndarray  # ea


def _stations(s: Sections, radius: float, hub_rad: float, scaling: Scaling, fid: Fidelity) -> _Stations:
    bl_len = radius - hub_rad
    d2r = math.pi / 180.0
    ref2 = RM * ROMG**2 * radius**2
    ref4 = ref2 * radius**2
    # wind-turbine blade (id_form = 1, beam_type = 1): offsets and twists change sign (680-684)
    cg, tc, sc = -s.cg_offset, -s.tc_offset, -s.sc_offset
    thetg = -s.inertial_twist_deg + s.structural_twist_deg
    rad_iner = 0.5 * (s.edge_inertia - s.flap_inertia)
    avg_iner = 0.5 * (s.edge_inertia + s.flap_inertia)
    c2tg = np.cos(thetg * math.pi / 90.0)
    s2tg = np.sin(thetg * math.pi / 90.0)
    flp_r, edge_r = avg_iner - rad_iner * c2tg, avg_iner + rad_iner * c2tg
    tc = tc - sc  # 706: "tc_offst(i) = tc_offst(i) - sc_offst(i) !modify later"
    if fid.cg_referred_to_shear_centre:
        cg = cg - sc
    tc_mult = scaling.tc_offst * (scaling.sc_offst if fid.tc_scaled_by_sc_multiplier else 1.0)
    to_radius = 1.0 / radius**2 / scaling.sec_mass
    return _Stations(
        x=(s.span * bl_len + hub_rad) / radius,
        twist=-s.structural_twist_deg * d2r,
        mass=scaling.sec_mass * s.mass / RM,
        k1=scaling.flp_iner * (flp_r / s.mass) * to_radius,
        k2=scaling.lag_iner * (edge_r / s.mass) * to_radius,
        k12=0.5 * (scaling.flp_iner + scaling.lag_iner) * (rad_iner * s2tg / s.mass) * to_radius,
        flap=scaling.flp_stff * s.flap_stiffness / ref4,
        edge=scaling.edge_stff * s.edge_stiffness / ref4,
        torsion=scaling.tor_stff * s.torsion_stiffness / ref4,
        axial=scaling.axial_stff * s.axial_stiffness / ref2,
        cg=scaling.cg_offst * cg / radius,
        tc=tc_mult * tc / radius,
    )


# ----------------------------------------------------------------------------------------------
# element matrices (Struct.f90, the straight-element branch)


def _shape_functions(points: np.ndarray, length: np.ndarray) -> dict[str, np.ndarray]:
    """Struct.f90:911-946 at the Gauss points, for each element: arrays (n_el, n_g, 15).

    Each is the row that maps the 15 local dofs to one field quantity: u, u', v, v', v'', w, w',
    w'', φ, φ'.
    """
    c = points[None, :]
    L = length[:, None]
    n_el, n_g = length.size, points.size
    one = np.ones((n_el, n_g))
    hu = [-4.5 * c**3 + 9.0 * c**2 - 5.5 * c + 1.0, 13.5 * c**3 - 22.5 * c**2 + 9.0 * c,
          -13.5 * c**3 + 18.0 * c**2 - 4.5 * c, 4.5 * c**3 - 4.5 * c**2 + c]  # fmt: skip
    hup = [(-13.5 * c**2 + 18.0 * c - 5.5) / L, (40.5 * c**2 - 45.0 * c + 9.0) / L,
           (-40.5 * c**2 + 36.0 * c - 4.5) / L, (13.5 * c**2 - 9.0 * c + 1.0) / L]  # fmt: skip
    h = [2 * c**3 - 3 * c**2 + 1, L * (c**3 - 2 * c**2 + c), -2 * c**3 + 3 * c**2, L * (c**3 - c**2)]
    hp = [6 * (c**2 - c) / L, 3 * c**2 - 4 * c + 1, -6 * (c**2 - c) / L, 3 * c**2 - 2 * c]
    hs = [(12 * c - 6) / L**2, (6 * c - 4) / L, -(12 * c - 6) / L**2, (6 * c - 2) / L]
    hf = [2 * c**2 - 3 * c + 1, -4 * c**2 + 4 * c, 2 * c**2 - c]
    hfp = [(4 * c - 3) / L, (-8 * c + 4) / L, (4 * c - 1) / L]

    def row(block: slice, values: list[np.ndarray]) -> np.ndarray:
        out = np.zeros((n_el, n_g, 15))
        for k, value in enumerate(values):
            out[:, :, block.start + k] = value * one
        return out

    return {
        "u": row(_U, hu), "u'": row(_U, hup),
        "v": row(_V, h), "v'": row(_V, hp), "v''": row(_V, hs),
        "w": row(_W, h), "w'": row(_W, hp), "w''": row(_W, hs),
        "phi": row(_PHI, hf), "phi'": row(_PHI, hfp),
    }  # fmt: skip


def _form(coef: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Σ_g coef a_i b_j over the Gauss points, symmetrised when a ≠ b: (n_el, 15, 15)."""
    out = np.einsum("eg,egi,egj->eij", coef, a, b)
    return out if a is b else out + np.swapaxes(out, 1, 2)


# One term of an element's energy: (coef (n_el, n_g), a, b), Σ_g coef a(q) b(q), a and b keys of
# _shape_functions; counted twice when a ≠ b (the symmetric pair).
_Term = tuple[np.ndarray, str, str]


def element_matrices(
    *, xb: np.ndarray, length: np.ndarray, tension: np.ndarray, props: dict[str, np.ndarray],
    stations: _Stations, omega2: float, theta0: float, precone: float, fid: Fidelity,
) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
    """The elements' stiffness and mass matrices, (n_el, 15, 15) each, as Struct.f90:891-1306.

    ``xb`` inboard radii and ``length`` element lengths (n_el,) over R; ``tension`` the Ω-free
    centrifugal tension ∫ m x dx from the tip and ``props`` the properties keyed as
    :class:`_Stations`, at the Gauss points, (n_el, n_g) (BModes: constant over an element);
    ``theta0`` the pitch th75 (rad, internal sign).
    """
    n, k_terms, m_terms = _element_terms(xb=xb, length=length, tension=tension, props=props, stations=stations,
                                         omega2=omega2, theta0=theta0, precone=precone, fid=fid)  # fmt: skip
    return _sum_forms(n, k_terms), _sum_forms(n, m_terms)


def _sum_forms(n: dict[str, np.ndarray], terms: list[_Term]) -> np.ndarray:
    """Σ of the terms' :func:`_form`, in order: (n_el, 15, 15)."""
    total = _form(terms[0][0], n[terms[0][1]], n[terms[0][2]])
    for coef, a, b in terms[1:]:
        total = total + _form(coef, n[a], n[b])
    return total


def _energies(n: dict[str, np.ndarray], terms: list[_Term], q: np.ndarray) -> np.ndarray:
    """Σ over elements and Gauss points of the terms' coef a(q) b(q) (×2 when a ≠ b): (k,).

    ``q`` (n_el, 15, k) holds k vectors' local dofs.  This is qᵀ K q (or qᵀ M q) summed from the
    fields' values at the Gauss points, where the element matrices' entries, O(EI/h³), would make
    q's displacements and slopes cancel to the field's curvature in floating point.
    """
    at = {key: np.einsum("egi,eik->egk", n[key], q) for key in {t[1] for t in terms} | {t[2] for t in terms}}
    return sum(((1.0 if a == b else 2.0) * np.einsum("eg,egk,egk->k", coef, at[a], at[b]) for coef, a, b in terms),
               start=np.zeros(q.shape[2]))  # fmt: skip


def _element_terms(
    *, xb: np.ndarray, length: np.ndarray, tension: np.ndarray, props: dict[str, np.ndarray],
    stations: _Stations, omega2: float, theta0: float, precone: float, fid: Fidelity,
) -> tuple[dict[str, np.ndarray], list[_Term], list[_Term]]:  # fmt: skip
    """The shape-function rows (:func:`_shape_functions`) and the stiffness and mass terms of
    :func:`element_matrices` (Struct.f90:1150-1306), in the Fortran's order."""
    points, weights = gauss_rule(fid.gauss, fid.gauss_points)
    n = _shape_functions(points, length)
    x = xb[:, None] + points[None, :] * length[:, None]  # (n_el, n_g) Gauss-point radii
    wl = weights[None, :] * length[:, None]  # gqwl
    p = props
    wm = wl * p["mass"]  # gqwml
    twist, twist_rate = _interp_twist(x, stations.x, stations.twist)
    theta = theta0 + twist  # th0 = th75 + twx
    ct, st = np.cos(theta), np.sin(theta)
    cb2 = math.cos(precone) ** 2 if fid.precone else 1.0
    sb = math.sin(precone) if fid.precone else 0.0
    cb = math.cos(precone) if fid.precone else 1.0
    tension = tension * omega2 * cb2  # fi (Struct.f90:1084)

    ei_v = p["edge"] * ct**2 + p["flap"] * st**2  # ceicss
    ei_w = p["edge"] * st**2 + p["flap"] * ct**2  # ceiscs
    ei_vw = (p["edge"] - p["flap"]) * ct * st  # deicst
    ea_tc = p["axial"] * p["tc"]  # eacea
    eg = p["cg"]
    dsk = p["k2"] - p["k1"]
    propeller = wm * dsk * (ct**2 - st**2) * omega2  # dskc2t Ω²
    if fid.inertia_product:
        propeller = propeller - wm * 2.0 * p["k12"] * 2.0 * ct * st * omega2
    polar = p["k1"] + p["k2"]
    if fid.inertia_about_cg:
        propeller = propeller + wm * eg**2 * (ct**2 - st**2) * omega2
        polar = polar + eg**2

    k_terms: list[_Term] = [
        (wl * p["axial"], "u'", "u'"),
        (-wl * ea_tc * ct, "u'", "v''"),
        (-wl * ea_tc * st, "u'", "w''"),
        (wl * tension, "v'", "v'"),
        (wl * ei_v, "v''", "v''"),
        (-wm * omega2, "v", "v"),
        (wl * ei_vw, "v''", "w''"),
        (wl * tension, "w'", "w'"),
        (wl * ei_w, "w''", "w''"),
        (wm * omega2 * eg * st, "v", "phi"),
        (-wm * omega2 * eg * x * st, "v'", "phi"),
        (wm * omega2 * eg * x * ct, "w'", "phi"),
        (propeller, "phi", "phi"),
        (wl * p["torsion"], "phi'", "phi'"),
    ]
    if fid.precone:  # flap spin softening, −mΩ² sin²β w²
        k_terms.append((-wm * omega2 * sb**2, "w", "w"))
    if fid.axial_spin_softening:  # −mΩ² (u cos β − w sin β)²
        k_terms += [(-wm * omega2 * cb**2, "u", "u"), (wm * omega2 * cb * sb, "u", "w")]
    if fid.twist_rate_coupling:  # aeithp = (eiz + eiy) th0p, ek(i, j12) += gqwl hup hfp aeithp
        k_terms.append((wl * (p["edge"] + p["flap"]) * twist_rate, "u'", "phi'"))
    if fid.bending_about_tension_centre:  # EA e_A² (v'' cos θ + w'' sin θ)²
        k = wl * ea_tc * p["tc"]
        k_terms += [(k * ct**2, "v''", "v''"), (k * ct * st, "v''", "w''"), (k * st**2, "w''", "w''")]
    m_terms: list[_Term] = [
        (wm, "u", "u"),
        (wm, "v", "v"),
        (wm, "w", "w"),
        (-wm * eg * st, "v", "phi"),
        (wm * eg * ct, "w", "phi"),
        (wm * polar, "phi", "phi"),
    ]
    return n, k_terms, m_terms


# ----------------------------------------------------------------------------------------------
# assembly (BldVib.f90)


def _tip_mass_matrix(tip: TipMass, radius: float, n_secs: int, fid: Fidelity) -> np.ndarray:
    """BldVib.f90:679-709 on the tip node's dofs (u, v, v', w, w', φ): (6, 6), non-dimensional."""
    cm_loc, cm_axial = (tip.cm_axial, 0.0) if fid.tip_offset_read_into_cm_loc else (tip.cm_loc, tip.cm_axial)
    cm_loc = cm_loc * ((-1.0) ** n_secs if fid.cm_loc_negated_per_section else -1.0)
    ref_mr, ref_mr3 = RM * radius, RM * radius**3
    m = tip.mass / ref_mr
    y, z = cm_loc / radius, cm_axial / radius
    # BModes.f90:719-724, the wind-turbine blade's axes: ixx <- izz, izz <- ixx, ixy <- -iyz, iyz <- -ixy
    ixx, iyy, izz = tip.izz / ref_mr3, tip.iyy / ref_mr3, tip.ixx / ref_mr3
    ixy, iyz, izx = -tip.iyz / ref_mr3, -tip.ixy / ref_mr3, tip.izx / ref_mr3
    g = np.zeros((6, 6))
    g[0, 0] = g[1, 1] = g[3, 3] = m
    g[0, 2] = -m * y
    g[1, 2] = m * z
    g[2, 2] = m * y * y + m * z * z + izz
    g[2, 4] = -iyz
    g[2, 5] = izx
    g[3, 4] = m * z
    g[3, 5] = m * y
    g[4, 4] = iyy + m * z * z
    g[4, 5] = -ixy + m * y * z
    g[5, 5] = ixx + m * y * y
    return np.triu(g) + np.triu(g, 1).T


@dataclass(frozen=True, kw_only=True)
class _Discrete:
    """A blade's elements before assembly: their shape-function rows and energy terms
    (:func:`_element_terms`), the tip body's 6 × 6 blocks on the tip dofs (u, v, v', w, w', φ),
    and the dof bookkeeping :class:`Model` keeps."""

    rows: dict[str, np.ndarray]
    k_terms: list[_Term]
    m_terms: list[_Term]
    tip_stiffness: np.ndarray
    tip_mass: np.ndarray
    n_elements: int
    free: np.ndarray
    field_of: np.ndarray
    span: np.ndarray


def _discretise(
    sections: Sections, *, radius: float, hub_rad: float, rpm: float, precone_deg: float, pitch_deg: float,
    hub_conn: int, tip_mass: TipMass | None, element_edges: np.ndarray, scaling: Scaling | None, fidelity: Fidelity,
) -> _Discrete:  # fmt: skip
    if hub_conn not in (1, 2, 3):
        raise ValueError(f"hub_conn = {hub_conn!r}; BModes v3.00 accepts 1, 2 or 3")
    if not radius > hub_rad >= 0.0:
        raise ValueError(f"radius = {radius}, hub_rad = {hub_rad}: need radius > hub_rad >= 0")
    scaling = scaling or Scaling()
    tip = tip_mass or TipMass()
    fid = fidelity
    st = _stations(sections, radius, hub_rad, scaling, fid)
    bl_len = radius - hub_rad
    edges = (np.asarray(element_edges, dtype=float) * bl_len + hub_rad) / radius  # el_loc, BModes.f90:620
    n_el = edges.size - 1
    length = edges[::-1][:-1] - edges[::-1][1:]  # el(i), element 1 at the tip (626)
    xb = 1.0 - np.cumsum(length)  # BldVib.f90:289 xbi = xbi - el(i), from 1 at the tip
    points, _ = gauss_rule(fid.gauss, fid.gauss_points)
    x = xb[:, None] + points[None, :] * length[:, None]  # (n_el, n_g) Gauss-point radii
    names = ("mass", "k1", "k2", "k12", "flap", "edge", "torsion", "axial", "cg", "tc")
    tip_tension = tip.mass / (RM * radius) if fid.tip_mass_rotation else 0.0
    if fid.properties_at_gauss_points:
        props = {k: _interp_closed(x, st.x, getattr(st, k)) for k in names}
        tension = tip_tension + _moment_to_tip(x, st.x, st.mass)
    else:
        xmid = xb + 0.5 * length  # BModes.f90:1114-1140, one value per element
        props = {k: np.broadcast_to(_interp_closed(xmid, st.x, getattr(st, k))[:, None], x.shape) for k in names}
        # tension at each element's outboard end, from the tip (BldVib.f90:286-292), then inside it (Struct.f90:1084)
        outer = xb + length
        increments = 0.5 * props["mass"][:, 0] * (outer**2 - xb**2)
        tension_out = tip_tension + np.concatenate([[0.0], np.cumsum(increments)[:-1]])
        tension = tension_out[:, None] + 0.5 * props["mass"] * (outer[:, None] ** 2 - x**2)
    omega = rpm * math.pi / 30.0 / ROMG
    omega2 = omega * omega
    precone = precone_deg * math.pi / 180.0
    theta0 = -pitch_deg * math.pi / 180.0  # th75 = -bl_thp*d2r (BModes.f90:791)
    rows, k_terms, m_terms = _element_terms(xb=xb, length=length, tension=tension, props=props, stations=st,
                                            omega2=omega2, theta0=theta0, precone=precone, fid=fid)  # fmt: skip
    tip_k = np.zeros((6, 6))
    if fid.tip_mass_rotation:  # the tip mass's spin softening, as the distributed mass's
        m_tip = tip.mass / (RM * radius)
        cb, sb = (math.cos(precone), math.sin(precone)) if fid.precone else (1.0, 0.0)
        tip_k[1, 1] = -(m_tip * omega2)
        tip_k[3, 3] = -(m_tip * omega2 * sb**2)
        if fid.axial_spin_softening:
            tip_k[0, 0] = -(m_tip * omega2 * cb**2)
            tip_k[0, 3] = tip_k[3, 0] = m_tip * omega2 * cb * sb
    ndt = 9 * n_el + 6
    root = 9 * n_el + np.arange(6)  # the root node: u, v, v', w, w', φ
    held = {1: root, 2: root[:0], 3: root[[0, 5]]}[hub_conn]
    free = np.setdiff1d(np.arange(ndt), held)
    field_of = np.empty(ndt, dtype=int)
    # 0-based offsets within a 9-dof block: u v v' w w' φ (node), u(2/3) φ(mid) u(1/3)
    block = np.array([3, 1, 1, 0, 0, 2, 3, 2, 3])
    field_of[: 9 * n_el] = np.tile(block, n_el)
    field_of[9 * n_el :] = block[:6]
    return _Discrete(rows=rows, k_terms=k_terms, m_terms=m_terms, tip_stiffness=tip_k,
                     tip_mass=_tip_mass_matrix(tip, radius, sections.span.size, fid), n_elements=n_el, free=free,
                     field_of=field_of[free], span=(edges * radius - hub_rad) / bl_len)  # fmt: skip


def assemble(
    sections: Sections, *, radius: float, hub_rad: float, rpm: float = 0.0, precone_deg: float = 0.0,
    pitch_deg: float = 0.0, hub_conn: int = 1, tip_mass: TipMass | None = None,
    element_edges: np.ndarray, scaling: Scaling | None = None, fidelity: Fidelity = BMODES,
) -> Model:  # fmt: skip
    """BModes's global stiffness and mass matrices (BldVib.f90:224-709), constrained per hub_conn.

    ``element_edges`` (n_el + 1,) are the deck's el_loc, fractions of the flexible length from
    the root; ``rpm`` the rotor speed (rot_rpm × rpm_mult); ``hub_conn`` 1 cantilevered,
    2 free-free, 3 axial and torsion held (BModes.f90:912-920, BldVib.f90:384-455).
    """
    d = _discretise(sections, radius=radius, hub_rad=hub_rad, rpm=rpm, precone_deg=precone_deg, pitch_deg=pitch_deg,
                    hub_conn=hub_conn, tip_mass=tip_mass, element_edges=element_edges, scaling=scaling,
                    fidelity=fidelity)  # fmt: skip
    ke, me = _sum_forms(d.rows, d.k_terms), _sum_forms(d.rows, d.m_terms)
    n_el = d.n_elements
    ndt = 9 * n_el + 6
    K = np.zeros((ndt, ndt))
    M = np.zeros((ndt, ndt))
    for i in range(n_el):  # asbgmk (utilss.f90:2-85)
        dofs = _IVECBE - 1 + 9 * i
        K[np.ix_(dofs, dofs)] += ke[i]
        M[np.ix_(dofs, dofs)] += me[i]
    M[:6, :6] += d.tip_mass
    K[:6, :6] += d.tip_stiffness  # BModes: none (BldVib.f90:278-279)
    return Model(stiffness=K[np.ix_(d.free, d.free)], mass=M[np.ix_(d.free, d.free)], free=d.free,
                 field_of=d.field_of, n_elements=n_el, span=d.span)  # fmt: skip


# ----------------------------------------------------------------------------------------------
# the eigenproblem and the mode shapes


def solve(model: Model, count: int) -> tuple[np.ndarray, ModeShapes]:
    """The ``count`` lowest frequencies (Hz) and their shapes.

    BModes solves inv(gm) gk (eigsolver.f) and keeps |λ| (BldVib.f90:769), sorted ascending; here
    the symmetric pencil goes to a dense ``scipy.linalg.eigh`` and is sorted by |λ| the same way.
    """
    K, M = 0.5 * (model.stiffness + model.stiffness.T), 0.5 * (model.mass + model.mass.T)
    # Fields that share no matrix entry (no offsets: u and φ apart from v, w) are solved apart.
    # The spectrum is the same; the round-off is not: EA and GJ orders of magnitude above EI
    # make one pencil's condition number ~1e15 and cost its low modes ~1e-4 of accuracy.
    n_parts, part = scipy.sparse.csgraph.connected_components((K != 0) | (M != 0), directed=False)
    lam = np.empty(K.shape[0])
    vec = np.zeros_like(K)
    for c in range(n_parts):
        sel = np.flatnonzero(part == c)
        lam[sel], vec[np.ix_(sel, sel)] = scipy.linalg.eigh(K[np.ix_(sel, sel)], M[np.ix_(sel, sel)])
    order = np.argsort(np.abs(lam), kind="stable")[:count]
    lam, vec = np.abs(lam[order]), vec[:, order]
    freqs = np.sqrt(lam) * ROMG / (2.0 * math.pi)
    vec = vec / np.linalg.norm(vec, axis=0)  # normev (utilss.f90:261-298)
    return freqs, _shapes(model, vec)


def _shapes(model: Model, vec: np.ndarray) -> ModeShapes:
    n_el = model.n_elements
    full = np.zeros((9 * n_el + 6, vec.shape[1]))
    full[model.free] = vec
    nodes = 9 * np.arange(n_el + 1)[::-1]  # node block starts, root (element n_el's inboard) to tip

    def at(offset: int) -> np.ndarray:
        return full[nodes + offset].T

    mid = 9 * np.arange(n_el)[::-1] + 7  # twist at each element's mid node, root to tip
    kinetic, strain = [], []
    for f in range(4):
        sel = model.field_of == f  # field_of holds indices into FIELDS
        q = vec[sel]
        kinetic.append(np.einsum("im,ij,jm->m", q, model.mass[np.ix_(sel, sel)], q))
        strain.append(np.einsum("im,ij,jm->m", q, model.stiffness[np.ix_(sel, sel)], q))
    kin = np.abs(np.array(kinetic).T)
    stn = np.abs(np.array(strain).T)
    return ModeShapes(
        span=model.span, flap=at(3), flap_slope=at(4), lag=at(1), lag_slope=at(2), twist=at(5),
        twist_mid=full[mid].T, axial=at(0),
        kinetic_share=kin / kin.sum(axis=1, keepdims=True), strain_share=stn / stn.sum(axis=1, keepdims=True),
        vectors=vec.T,
    )  # fmt: skip


def bmodes_frequencies(
    sections: Sections, *, radius: float, hub_rad: float, rpm: float = 0.0, precone_deg: float = 0.0,
    pitch_deg: float = 0.0, hub_conn: int = 1, tip_mass: TipMass | None = None,
    element_edges: np.ndarray, count: int = 20, scaling: Scaling | None = None,
    fidelity: Fidelity = BMODES,
) -> tuple[np.ndarray, ModeShapes]:  # fmt: skip
    """BModes v3.00's lowest ``count`` frequencies (Hz, (count,)) and mode shapes of a blade.

    Arguments as the deck's (SI): ``radius`` and ``hub_rad`` (m, along the blade axis),
    ``rpm`` = rot_rpm × rpm_mult, ``precone_deg`` (btp), ``pitch_deg`` (bl_thp), ``hub_conn``,
    ``tip_mass``, ``element_edges`` (el_loc), ``scaling`` (the multipliers).  ``fidelity``
    chooses which of BModes's departures to keep (default: all, BModes exactly).
    """
    model = assemble(sections, radius=radius, hub_rad=hub_rad, rpm=rpm, precone_deg=precone_deg,
                     pitch_deg=pitch_deg, hub_conn=hub_conn, tip_mass=tip_mass, element_edges=element_edges,
                     scaling=scaling, fidelity=fidelity)  # fmt: skip
    return solve(model, count)


# ----------------------------------------------------------------------------------------------
# the converged model: elements refined on the deck's stations, properties at the Gauss points

# BModes's model with the section table's continuous law: every column piecewise linear in the span
# between the stations, the inertias as the mass times the linear I/m (BModes interpolates the radii
# of gyration), sampled at the Gauss points, and the tension ∫ m x dx exact.  With nodes on the
# stations each element sees polynomial properties and the elements converge at their optimal rate.
CONVERGED = replace(BMODES, properties_at_gauss_points=True)


def station_mesh(sections: Sections, subdivisions: int = 1, *, longest: float = 0.05, grading: float = 0.5,
                 shortest: float = 1e-3) -> np.ndarray:  # fmt: skip
    """Element edges (fractions of the flexible length, root to tip) with a node on every station.

    The base mesh: within each station interval, elements no longer than ``longest`` and, for each
    column p of mass, flap, edge, torsion and axial stiffness and polar inertia that is positive,
    no longer than ``grading`` × p/|p'| but not shorter than ``shortest`` on that account.  A linear
    law that falls steeply to a small value (CertTest01's root, 1448 to 180 kg/m over 2 % of the
    span; a tip whose flap stiffness ends at a tenth of the last station's) makes the modes vary on
    the scale p/|p'|, and the elements shrink geometrically towards it: uniform elements per
    station interval stay short of their asymptotic rate until they resolve it (on CertTest01,
    h^2.8 at 2, 4, 8 per interval).  The floor keeps a near-vanishing law (IEA-10's tip flap
    stiffness, p/|p'| = 6e-6 of the span) from grading the mesh into round-off, where the energy it
    holds is negligible.  Each base element is then cut into ``subdivisions`` equal parts, so a
    sequence over subdivisions = 1, 2, 4 is one mesh refined uniformly, h ∝ 1/subdivisions, as
    Richardson extrapolation needs.

    Returns (n_el + 1,) edges.
    """
    stations = np.unique(np.concatenate([[0.0], sections.span, [1.0]]))
    columns = [sections.mass, sections.flap_stiffness, sections.edge_stiffness, sections.torsion_stiffness,
               sections.axial_stiffness, sections.flap_inertia + sections.edge_inertia]  # fmt: skip
    nodes = [0.0]
    for a, b in zip(stations[:-1], stations[1:], strict=True):
        t = np.linspace(a, b, 401)
        density = np.full(t.shape, 1.0 / longest)  # elements per unit span wanted at t
        for column in columns:
            if np.all(column > 0):
                pa, pb = _interp_closed(np.array([a, b]), sections.span, column)
                p = pa + (pb - pa) * (t - a) / (b - a)  # the law is linear on [a, b]
                density = np.maximum(density, np.minimum(np.abs(pb - pa) / (b - a) / p / grading, 1.0 / shortest))
        # equidistribute: count elements by the integral of the density (trapezoids on 400 pieces)
        g = np.concatenate([[0.0], np.cumsum(0.5 * (density[1:] + density[:-1]) * np.diff(t))])
        k = max(1, math.ceil(g[-1] - 1e-9))
        nodes += list(np.interp(np.linspace(0.0, g[-1], k + 1)[1:-1], g, t)) + [b]
    base = np.array(nodes)
    cut = base[:-1, None] + np.diff(base)[:, None] * (np.arange(subdivisions) / subdivisions)[None, :]
    return np.append(cut.ravel(), 1.0)


def refined_frequencies(
    sections: Sections, *, radius: float, hub_rad: float, rpm: float = 0.0, precone_deg: float = 0.0,
    pitch_deg: float = 0.0, hub_conn: int = 1, tip_mass: TipMass | None = None,
    element_edges: np.ndarray, count: int = 20, scaling: Scaling | None = None,
    fidelity: Fidelity = CONVERGED,
) -> np.ndarray:  # fmt: skip
    """The ``count`` lowest frequencies (Hz) of the same pencil as :func:`bmodes_frequencies`, for
    fine meshes: sparse assembly, shift-invert Lanczos about 0 for the vectors, and each frequency
    from the Rayleigh quotient of its vector, the energies summed from the fields at the Gauss
    points (:func:`_energies`).

    Why: on a few hundred elements the bending stiffness matrix has a condition number of 1e12 and
    more, and a dense generalized solver (Cholesky of M) loses up to 1e-3 of the first mode; the
    shift-invert vectors are accurate far beyond the square root of 1e-16 the quotient needs, and
    the quotient, stationary at an eigenvector, does not see the matrix's condition.  Cantilevered
    blades only (hub_conn 1: the stiffness matrix is nonsingular).
    """
    if hub_conn != 1:
        raise ValueError(f"hub_conn = {hub_conn!r}: refined_frequencies takes cantilevered blades (1) only")
    d = _discretise(sections, radius=radius, hub_rad=hub_rad, rpm=rpm, precone_deg=precone_deg, pitch_deg=pitch_deg,
                    hub_conn=hub_conn, tip_mass=tip_mass, element_edges=element_edges, scaling=scaling,
                    fidelity=fidelity)  # fmt: skip
    n_el = d.n_elements
    ndt = 9 * n_el + 6
    dofs = (_IVECBE - 1)[None, :] + 9 * np.arange(n_el)[:, None]  # (n_el, 15)
    rows = np.repeat(dofs, 15, axis=1).ravel()
    cols = np.tile(dofs, (1, 15)).ravel()
    tip_r, tip_c = (a.ravel() for a in np.meshgrid(np.arange(6), np.arange(6), indexing="ij"))

    def global_matrix(terms: list[_Term], tip: np.ndarray) -> scipy.sparse.csr_matrix:
        data = np.concatenate([_sum_forms(d.rows, terms).ravel(), tip.ravel()])
        a = scipy.sparse.coo_matrix((data, (np.concatenate([rows, tip_r]), np.concatenate([cols, tip_c]))),
                                    shape=(ndt, ndt)).tocsr()  # fmt: skip
        return a[d.free][:, d.free]

    K, M = global_matrix(d.k_terms, d.tip_stiffness), global_matrix(d.m_terms, d.tip_mass)
    n_parts, part = scipy.sparse.csgraph.connected_components((abs(K) + abs(M)) != 0, directed=False)
    vec = np.zeros((d.free.size, 0))
    for c in range(n_parts):
        sel = np.flatnonzero(part == c)
        k = min(count, sel.size)
        v = np.zeros((d.free.size, k))
        if sel.size <= 3 * count + 20:
            v[sel] = scipy.linalg.eigh(K[sel][:, sel].toarray(), M[sel][:, sel].toarray())[1][:, :k]
        else:
            v[sel] = scipy.sparse.linalg.eigsh(K[sel][:, sel].tocsc(), k=k, M=M[sel][:, sel].tocsc(), sigma=0.0,
                                               which="LM", tol=0.0)[1]  # fmt: skip
        vec = np.concatenate([vec, v], axis=1)
    full = np.zeros((ndt, vec.shape[1]))
    full[d.free] = vec
    local = full[dofs]  # (n_el, 15, k)
    tip = full[:6]

    def quadratic(terms: list[_Term], tip_block: np.ndarray) -> np.ndarray:
        return _energies(d.rows, terms, local) + np.einsum("ik,ij,jk->k", tip, tip_block, tip)

    lam = quadratic(d.k_terms, d.tip_stiffness) / quadratic(d.m_terms, d.tip_mass)
    lam = np.sort(np.abs(lam))[:count]
    return np.sqrt(lam) * ROMG / (2.0 * math.pi)


# ----------------------------------------------------------------------------------------------
# a minimal reader for BModes blade decks (beam_type 1)


@dataclass(frozen=True, kw_only=True)
class Deck:
    """What a blade deck (.bmi + its section file) gives :func:`bmodes_frequencies`."""

    title: str
    sections: Sections
    radius: float
    hub_rad: float
    rpm: float
    precone_deg: float
    pitch_deg: float
    hub_conn: int
    modepr: int
    tip_mass: TipMass
    scaling: Scaling
    element_edges: np.ndarray = field(repr=False)

    def frequencies(self, count: int | None = None, fidelity: Fidelity = BMODES,
                    **changes: object) -> tuple[np.ndarray, ModeShapes]:  # fmt: skip
        """:func:`bmodes_frequencies` of this deck (``changes`` replace its fields)."""
        deck = replace(self, **changes) if changes else self
        return bmodes_frequencies(
            deck.sections, radius=deck.radius, hub_rad=deck.hub_rad, rpm=deck.rpm, precone_deg=deck.precone_deg,
            pitch_deg=deck.pitch_deg, hub_conn=deck.hub_conn, tip_mass=deck.tip_mass,
            element_edges=deck.element_edges, count=count or deck.modepr, scaling=deck.scaling, fidelity=fidelity,
        )  # fmt: skip

    def refined(self, count: int, subdivisions: int, fidelity: Fidelity = CONVERGED, **mesh: float) -> np.ndarray:
        """:func:`refined_frequencies` of this deck on :func:`station_mesh` (``mesh`` its options)."""
        return refined_frequencies(
            self.sections, radius=self.radius, hub_rad=self.hub_rad, rpm=self.rpm, precone_deg=self.precone_deg,
            pitch_deg=self.pitch_deg, hub_conn=self.hub_conn, tip_mass=self.tip_mass,
            element_edges=station_mesh(self.sections, subdivisions, **mesh), count=count, scaling=self.scaling,
            fidelity=fidelity,
        )  # fmt: skip


_NUMBER = re.compile(r"^[-+]?(\d+\.?\d*|\.\d+)([eEdD][-+]?\d+)?$")


def _value(line: str) -> str:
    token = line.split()[0]
    return token.strip("'\"")


def _number(line: str) -> float:
    token = _value(line)
    if not _NUMBER.match(token):
        raise ValueError(f"expected a number at the start of {line!r}")
    return float(token.replace("d", "e").replace("D", "e"))


def read_deck(path: str | Path) -> Deck:
    """Read a BModes v3.00 blade deck line by line in BModes.f90's order (394-499, 645-660)."""
    path = Path(path)
    lines = path.read_text().splitlines()
    pos = 0

    def take() -> str:
        nonlocal pos
        pos += 1
        return lines[pos - 1]

    take()  # header
    title = take().strip()
    take(), take()  # blank, "General parameters"
    take()  # Echo
    beam_type = int(_number(take()))
    if beam_type != 1:
        raise ValueError(f"{path.name}: beam_type = {beam_type}; this reader takes blades (1) only")
    rot_rpm, rpm_mult, radius, hub_rad, btp, bl_thp = (_number(take()) for _ in range(6))
    hub_conn, modepr = int(_number(take())), int(_number(take()))
    take(), take()  # TabDelim, mid_node_tw
    take(), take()  # blank, tip-mass comment
    tip = [_number(take()) for _ in range(9)]
    take(), take(), take()  # blank, comment, id_mat
    sec_file = path.parent / _value(take())
    take(), take()  # blank, "Property scaling factors"
    mults = [_number(take()) for _ in range(10)]
    take(), take()  # blank, discretisation comment
    nselt = int(_number(take()))
    take()  # el_loc comment
    edges: list[float] = []
    while len(edges) < nselt + 1:  # list-directed read: values may run over lines
        edges += [float(t) for t in take().split()]
    sections = read_sections(sec_file)
    return Deck(
        title=title, sections=sections, radius=radius, hub_rad=hub_rad, rpm=rot_rpm * rpm_mult, precone_deg=btp,
        pitch_deg=bl_thp, hub_conn=hub_conn, modepr=modepr,
        tip_mass=TipMass(mass=tip[0], cm_loc=tip[1], cm_axial=tip[2], ixx=tip[3], iyy=tip[4], izz=tip[5],
                         ixy=tip[6], izx=tip[7], iyz=tip[8]),
        scaling=Scaling(**dict(zip([f.name for f in fields(Scaling)], mults, strict=True))),
        element_edges=np.array(edges[: nselt + 1]),
    )  # fmt: skip


def read_sections(path: str | Path) -> Sections:
    """A BModes section-properties file (BModes.f90:645-660): header, n_secs, blank, 2 title lines."""
    lines = Path(path).read_text().splitlines()
    n = int(_number(lines[1]))
    rows = [[float(t) for t in line.split()[:13]] for line in lines[5 : 5 + n]]
    table = np.array(rows).T
    names = [f.name for f in fields(Sections)]
    return Sections(**dict(zip(names, table, strict=True)))
