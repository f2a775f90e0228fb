"""End restraints: the eight spring constants β1..β8 and their γ's.

The eight boundary quantities are numbered as in the paper (Eqs. 5–12)::

    i = 1  slope W'   at ξ = 0      (rotational spring, z plane)
    i = 2  displacement W at ξ = 0  (translational spring, z plane)
    i = 3  slope V'   at ξ = 0      (rotational spring, y plane)
    i = 4  displacement V at ξ = 0  (translational spring, y plane)
    i = 5..8  the same four at ξ = 1

βi ∈ [0, ∞] is the dimensionless spring constant (∞ = rigid), and Eq. (13)
defines γi1 = βi/(1 + βi), γi2 = 1/(1 + βi), so that β = ∞ gives (1, 0)
(the slope or displacement is prescribed) and β = 0 gives (0, 1) (the
moment or shear is prescribed).
"""

from __future__ import annotations

import enum
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

from ..errors import InvalidInputError

__all__ = [
    "Ends",
    "Restraint",
    "Plane",
    "QuantityKind",
    "BoundaryQuantity",
    "BOUNDARY_QUANTITIES",
    "QUANTITY_NAMES",
    "STATE_NAMES",
    "input_index",
    "end_quantities",
]

FloatArray = NDArray[np.float64]


class Plane(enum.Enum):
    """A bending plane: Z carries W (β1, β2, β5, β6), Y carries V (β3, β4, β7, β8).

    Examples
    --------
    >>> Plane.Y.offsets
    (2, 3)
    """

    Z = "z"
    Y = "y"

    @property
    def index(self) -> int:
        """0 for Z (W), 1 for Y (V): the order of the planes in every array."""
        return 0 if self is Plane.Z else 1

    @property
    def offsets(self) -> tuple[int, int]:
        """0-based indices of (rotation, translation) at ξ = 0; add 4 for ξ = 1."""
        rotation, translation = (q for q in BOUNDARY_QUANTITIES[:4] if q.plane is self)
        return rotation.index - 1, translation.index - 1


class QuantityKind(enum.Enum):
    """What a boundary quantity is, and so what its spring, its input F and its load F* are.

    Examples
    --------
    >>> QuantityKind.ROTATION.derivative, QuantityKind.TRANSLATION.derivative
    (1, 0)
    """

    ROTATION = "rotation"  # a slope; a rotational spring; F prescribes the slope, F* is an end moment
    TRANSLATION = "translation"  # a displacement; a translational spring; F* is an end force

    @property
    def derivative(self) -> int:
        """The order of the derivative of W or V that the quantity is: 1 for a slope, 0 for a value."""
        return 1 if self is QuantityKind.ROTATION else 0


#: The state vector y(ξ) used for the boundary operator: displacement, slope,
#: moment Mw = Byy W'' + Byz V'' (= −Mz), shear Sw = Mw' (= −Qz), then the y-plane twins.
STATE_NAMES: tuple[str, ...] = ("W", "W'", "Mw", "Sw", "V", "V'", "Mv", "Sv")


@dataclass(frozen=True)
class BoundaryQuantity:
    """One of the eight boundary quantities of Eqs. (5)–(12): where it is and what it is.

    Attributes
    ----------
    index
        i = 1..8, the paper's numbering.
    name
        ``"W'(0)"``, ``"W(0)"``, ...
    end
        0 at ξ = 0, 1 at ξ = 1 (also the station ξ of the end).
    plane
        The bending plane: Z for W, Y for V.
    kind
        A rotation (slope) or a translation (displacement).

    Examples
    --------
    >>> q = BOUNDARY_QUANTITIES[5]
    >>> q.name, q.end, q.plane.value, q.kind.value, STATE_NAMES[q.state], STATE_NAMES[q.conjugate], q.sign
    ('W(1)', 1, 'z', 'translation', 'W', 'Sw', -1.0)
    """

    index: int
    name: str
    end: int
    plane: Plane
    kind: QuantityKind

    @property
    def state(self) -> int:
        """Row of the quantity in the state y of :data:`STATE_NAMES` (W 0, W' 1, V 4, V' 5)."""
        return 4 * self.plane.index + self.kind.derivative

    @property
    def conjugate(self) -> int:
        """Row of its conjugate end force in y: the moment (Mw 2, Mv 6) of a slope, the shear
        (Sw 3, Sv 7) of a displacement."""
        return 4 * self.plane.index + 3 - self.kind.derivative

    @property
    def sign(self) -> float:
        """The sign of γi2 × (conjugate force) in condition i: −Mw at ξ = 0 (Eq. 5), +Sw at ξ = 0
        (Eq. 6), +Mw at ξ = 1 (Eq. 9), −Sw at ξ = 1 (Eq. 10), and the same in the y plane."""
        return (1.0 if self.end == 1 else -1.0) * (1.0 if self.kind is QuantityKind.ROTATION else -1.0)

    @property
    def nodal(self) -> int:
        """Its place among a node's four nodal values (W, W', V, V'), the order of the nodal
        degrees of freedom of the element solvers."""
        return 2 * self.plane.index + self.kind.derivative

    @property
    def load(self) -> str:
        """What its end load F*i is: ``"moment"`` or ``"force"``."""
        return "moment" if self.kind is QuantityKind.ROTATION else "force"


#: The eight boundary quantities, in the paper's order: every map from i = 1..8 to an end, a plane,
#: a state row or a degree of freedom reads this table.
BOUNDARY_QUANTITIES: tuple[BoundaryQuantity, ...] = tuple(
    BoundaryQuantity(
        index=4 * end + 2 * plane.index + (1 if kind is QuantityKind.TRANSLATION else 0) + 1,
        name=f"{'W' if plane is Plane.Z else 'V'}{chr(39) if kind is QuantityKind.ROTATION else ''}({end})",
        end=end,
        plane=plane,
        kind=kind,
    )
    for end in (0, 1)
    for plane in (Plane.Z, Plane.Y)
    for kind in (QuantityKind.ROTATION, QuantityKind.TRANSLATION)
)

#: Names of the eight boundary quantities, in the paper's order.
QUANTITY_NAMES: tuple[str, ...] = tuple(q.name for q in BOUNDARY_QUANTITIES)

#: The state rows of the quantities i = 1..8 and of their conjugate forces, and the rotations.
QUANTITY_STATES = np.array([q.state for q in BOUNDARY_QUANTITIES])
CONJUGATE_STATES = np.array([q.conjugate for q in BOUNDARY_QUANTITIES])
ROTATIONS = np.array([q.kind is QuantityKind.ROTATION for q in BOUNDARY_QUANTITIES])
for _array in (QUANTITY_STATES, CONJUGATE_STATES, ROTATIONS):
    _array.flags.writeable = False


def end_quantities(left: FloatArray, right: FloatArray) -> FloatArray:
    """The boundary quantities i = 1..8 of states y (…, 8) at ξ = 0 and ξ = 1; (…, 8).

    Parameters
    ----------
    left, right
        States y = (W, W', Mw, Sw, V, V', Mv, Sv) at ξ = 0 and at ξ = 1; (…, 8) each.

    Returns
    -------
    FloatArray
        W'(0), W(0), V'(0), V(0), W'(1), W(1), V'(1), V(1); (…, 8).

    Examples
    --------
    >>> y0, y1 = np.arange(8.0), 10 + np.arange(8.0)  # (W, W', Mw, Sw, V, V', Mv, Sv)
    >>> end_quantities(y0, y1).tolist()  # W'(0), W(0), V'(0), V(0), W'(1), ...
    [1.0, 0.0, 5.0, 4.0, 11.0, 10.0, 15.0, 14.0]
    """
    left, right = np.asarray(left, dtype=float), np.asarray(right, dtype=float)
    return np.concatenate([left[..., QUANTITY_STATES[:4]], right[..., QUANTITY_STATES[4:]]], axis=-1)


def input_index(key: object, field_name: str) -> int:
    """A boundary-input index 1..8 (the paper's numbering), from an int or its text.

    Parameters
    ----------
    key
        The index as an int or its text.
    field_name
        Named in the error if the key is not 1..8.

    Returns
    -------
    int
        The index 1..8.

    Examples
    --------
    >>> input_index("6", "excitation.F")
    6
    """
    try:
        i = int(str(key).strip())
    except ValueError:
        i = -1
    if isinstance(key, bool) or str(key).strip() != str(i) or not 1 <= i <= 8:
        raise InvalidInputError(field_name, key, "an input index 1..8 (the paper's numbering)")
    return i


class Restraint(enum.Enum):
    """Named end conditions: (rotational β, translational β) in one plane.

    Examples
    --------
    >>> Restraint("hinged").betas
    (0.0, inf)
    """

    CLAMPED = "clamped"
    FREE = "free"
    HINGED = "hinged"
    SLIDING = "sliding"

    @property
    def betas(self) -> tuple[float, float]:
        return {
            Restraint.CLAMPED: (math.inf, math.inf),
            Restraint.FREE: (0.0, 0.0),
            Restraint.HINGED: (0.0, math.inf),
            Restraint.SLIDING: (math.inf, 0.0),
        }[self]

    @classmethod
    def parse(cls, value: object, *, field_name: str) -> Restraint:
        if isinstance(value, Restraint):
            return value
        aliases = {"pinned": "hinged", "guided": "sliding", "fixed": "clamped"}
        if isinstance(value, str):
            key = aliases.get(value.strip().lower(), value.strip().lower())
            for member in cls:
                if member.value == key:
                    return member
        allowed = ", ".join(m.value for m in cls) + " (or pinned, guided)"
        raise InvalidInputError(field_name, value, f"a restraint is one of {allowed}")


@dataclass(frozen=True, kw_only=True)
class Ends:
    """The spring constants β1..β8 at both ends, in the paper's order.

    Examples
    --------
    >>> ends = Ends.from_restraints(left="clamped", right="free")
    >>> ends.beta
    (inf, inf, inf, inf, 0.0, 0.0, 0.0, 0.0)
    >>> ends.gamma1.tolist()
    [1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0, 0.0]
    """

    beta: tuple[float, ...]
    #: Springs on the twist Φ at (ξ = 0, ξ = 1), for a coupled beam (:mod:`pretwist.model.coupling`);
    #: None: held where both translations of that end are held, free elsewhere (:attr:`torsion_springs`).
    torsion: tuple[float, float] | None = None
    #: Springs on the axial U at (ξ = 0, ξ = 1), likewise (:attr:`axial_springs`).
    axial: tuple[float, float] | None = None

    def __post_init__(self) -> None:
        for name in ("torsion", "axial"):
            pair = getattr(self, name)
            if pair is None:
                continue
            values = tuple(pair)
            ok = len(values) == 2 and all(
                not isinstance(v, bool) and isinstance(v, int | float | np.integer | np.floating) and float(v) >= 0
                for v in values
            )
            if not ok:
                raise InvalidInputError(f"ends.{name}", list(values), "two spring constants in [0, inf]: (root, tip)")
            object.__setattr__(self, name, (float(values[0]), float(values[1])))
        beta = tuple(self.beta)
        if len(beta) != 8:
            raise InvalidInputError("ends.beta", list(beta), "exactly eight spring constants beta1..beta8")
        checked = []
        for i, b in enumerate(beta, start=1):
            if isinstance(b, bool) or not isinstance(b, int | float | np.integer | np.floating):
                raise InvalidInputError(f"ends.beta[{i}]", b, "a number in [0, inf]")
            value = float(b)
            if math.isnan(value) or value < 0:
                raise InvalidInputError(f"ends.beta[{i}]", b, "a spring constant must lie in [0, inf]")
            checked.append(value)
        object.__setattr__(self, "beta", tuple(checked))

    @classmethod
    def from_betas(cls, beta: Sequence[float]) -> Ends:
        return cls(beta=tuple(beta))

    @classmethod
    def from_restraints(
        cls,
        *,
        left: Restraint | str,
        right: Restraint | str,
        left_y: Restraint | str | None = None,
        right_y: Restraint | str | None = None,
    ) -> Ends:
        """Named restraints at each end; ``left``/``right`` apply to both planes
        unless ``left_y``/``right_y`` give the y plane (V) its own."""
        lz = Restraint.parse(left, field_name="ends.left")
        rz = Restraint.parse(right, field_name="ends.right")
        ly = Restraint.parse(left_y, field_name="ends.left.y") if left_y is not None else lz
        ry = Restraint.parse(right_y, field_name="ends.right.y") if right_y is not None else rz
        return cls(beta=(*lz.betas, *ly.betas, *rz.betas, *ry.betas))

    def with_spring(self, i: int, beta: float) -> Ends:
        """A copy with βi (1-based, the paper's numbering) replaced."""
        if not 1 <= i <= 8:
            raise InvalidInputError("i", i, "a boundary quantity index in 1..8")
        values = list(self.beta)
        values[i - 1] = beta
        return replace(self, beta=tuple(values))

    def with_restraint(self, end: str, restraint: Restraint | str, *, plane: Plane | str | None = None) -> Ends:
        """A copy with a named restraint at ``end`` ("left" or "right"), in one plane or both."""
        if end not in ("left", "right"):
            raise InvalidInputError("end", end, "'left' or 'right'")
        r = Restraint.parse(restraint, field_name=f"ends.{end}")
        planes = [Plane(plane)] if plane is not None else [Plane.Z, Plane.Y]
        values = list(self.beta)
        rotational, translational = r.betas
        for q in BOUNDARY_QUANTITIES:
            if q.end == (0 if end == "left" else 1) and q.plane in planes:
                values[q.index - 1] = rotational if q.kind is QuantityKind.ROTATION else translational
        return replace(self, beta=tuple(values))

    @property
    def torsion_springs(self) -> tuple[float, float]:
        """The springs on Φ(0), Φ(1): as given, else held (∞) at an end whose translations W and V
        are both held (clamped, hinged), free (0) elsewhere."""
        return self.torsion if self.torsion is not None else self._held_with_translations()

    @property
    def axial_springs(self) -> tuple[float, float]:
        """The springs on U(0), U(1), by the rule of :attr:`torsion_springs`."""
        return self.axial if self.axial is not None else self._held_with_translations()

    def _held_with_translations(self) -> tuple[float, float]:
        held = [
            all(math.isinf(self.beta[q.index - 1]) for q in BOUNDARY_QUANTITIES
                if q.end == end and q.kind is QuantityKind.TRANSLATION)
            for end in (0, 1)
        ]  # fmt: skip
        return (math.inf if held[0] else 0.0, math.inf if held[1] else 0.0)

    # --- Eq. (13) ----------------------------------------------------------------------------

    @property
    def gamma1(self) -> FloatArray:
        """γi1 = βi/(1 + βi), exactly 1 for β = ∞; shape (8,)."""
        b = np.array(self.beta)
        with np.errstate(invalid="ignore"):
            g = b / (1.0 + b)
        return np.where(np.isinf(b), 1.0, g)

    @property
    def gamma2(self) -> FloatArray:
        """γi2 = 1/(1 + βi), exactly 0 for β = ∞; shape (8,)."""
        b = np.array(self.beta, dtype=np.float64)
        return 1.0 / (1.0 + b)

    @property
    def rigid(self) -> tuple[bool, ...]:
        """βi = ∞: the slope or displacement i is prescribed."""
        return tuple(math.isinf(b) for b in self.beta)

    @property
    def free(self) -> tuple[bool, ...]:
        """βi = 0: the moment or shear i is prescribed."""
        return tuple(b == 0.0 for b in self.beta)

    @cached_property
    def _rigid_body_motions(self) -> dict[Plane, FloatArray]:
        return self._compute_rigid_body_motions()

    def rigid_body_motions(self) -> dict[Plane, FloatArray]:
        """The rigid motions a + bξ that the ends allow, per plane (cached; see below)."""
        return {plane: basis.copy() for plane, basis in self._rigid_body_motions.items()}

    def _compute_rigid_body_motions(self) -> dict[Plane, FloatArray]:
        """The rigid motions a + bξ that the ends allow, per plane.

        A motion W = a + bξ strains no spring when every βi > 0 sees a zero
        quantity.  Returns, for each plane, an orthonormal basis of the allowed
        (a, b) as the rows of an array of shape (k, 2), k = 0, 1 or 2.
        """
        import scipy.linalg

        motions: dict[Plane, FloatArray] = {}
        for plane in Plane:
            # quantity i of (a + b ξ): the slope b, the displacement a + b ξ at its end ξ
            rows = [
                [0.0, 1.0] if q.kind is QuantityKind.ROTATION else [1.0, float(q.end)]
                for q in BOUNDARY_QUANTITIES
                if q.plane is plane and self.beta[q.index - 1] > 0
            ]
            constraint = np.array(rows).reshape(-1, 2)
            basis = scipy.linalg.null_space(constraint) if rows else np.eye(2)
            motions[plane] = np.asarray(basis.T, dtype=float)
        return motions

    def boundary_matrices(self) -> tuple[FloatArray, FloatArray]:
        """The left-hand sides of the boundary conditions (5)–(12) as matrices.

        Returns ``(B0, B1)``, each of shape (8, 8), such that condition i reads
        ``B0[i] @ y(0) + B1[i] @ y(1) = F̄i`` for the state
        y = (W, W', Mw, Sw, V, V', Mv, Sv) of :data:`STATE_NAMES`.  γi2
        multiplies the whole moment or shear bracket (the corrected Eqs. 6, 8,
        10, 12; see the seed README).
        """
        g1, g2 = self.gamma1, self.gamma2
        b = np.zeros((2, 8, 8))  # the rows of ξ = 0 act on y(0), those of ξ = 1 on y(1)
        for q in BOUNDARY_QUANTITIES:
            i = q.index - 1
            b[q.end, i, q.state], b[q.end, i, q.conjugate] = g1[i], q.sign * g2[i]  # (5)–(12)
        return b[0], b[1]

    def boundary_inputs(self, prescribed: Mapping[int, float], loads: Mapping[int, float]) -> FloatArray:
        """F̄ᵢ = γᵢ₁ Fᵢ + γᵢ₂ F*ᵢ (Eq. 13) of amplitudes keyed by i = 1..8; shape (8,).

        Examples
        --------
        >>> Ends.from_betas([1.0] * 8).boundary_inputs({2: 4.0}, {2: 2.0, 8: 6.0}).tolist()
        [0.0, 3.0, 0.0, 0.0, 0.0, 0.0, 0.0, 3.0]
        """
        g1, g2 = self.gamma1, self.gamma2
        out = np.zeros(8)
        for i, value in prescribed.items():
            out[i - 1] += g1[i - 1] * value
        for i, value in loads.items():
            out[i - 1] += g2[i - 1] * value
        return out

    def check_inputs(self, prescribed: Mapping[int, object], loads: Mapping[int, object], where: str) -> None:
        """Refuse boundary inputs these ends make contradictory (keys are indices 1..8).

        A prescribed slope or displacement Fᵢ needs a spring (βᵢ > 0), and an end load
        F*ᵢ has no effect where the quantity is prescribed (βᵢ = ∞).
        """
        for i, value in loads.items():
            if math.isinf(self.beta[i - 1]):
                raise InvalidInputError(
                    f"{where}.Fstar.{i}", value,
                    f"beta{i} = inf prescribes {QUANTITY_NAMES[i - 1]} (through F{i}), so an end load F*{i} "
                    "there is contradictory; remove it or make the spring finite",
                )  # fmt: skip
        for i, value in prescribed.items():
            if self.beta[i - 1] == 0.0:
                raise InvalidInputError(
                    f"{where}.F.{i}", value,
                    f"beta{i} = 0: no spring carries a prescribed {QUANTITY_NAMES[i - 1]}; "
                    f"give the end load as F*{i} or a stiffness beta{i} > 0",
                )  # fmt: skip

    def describe(self) -> str:
        text = ", ".join(f"beta{i}={b:g}" for i, b in enumerate(self.beta, start=1))
        for name in ("torsion", "axial"):
            pair = getattr(self, name)
            if pair is not None:
                text += f", {name}=({pair[0]:g}, {pair[1]:g})"
        return text
