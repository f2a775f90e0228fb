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
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

from .errors import InvalidInputError

__all__ = ["Ends", "Restraint", "Plane", "QUANTITY_NAMES", "STATE_NAMES", "input_index"]

FloatArray = NDArray[np.float64]

#: Names of the eight boundary quantities, in the paper's order.
QUANTITY_NAMES: tuple[str, ...] = (
    "W'(0)",
    "W(0)",
    "V'(0)",
    "V(0)",
    "W'(1)",
    "W(1)",
    "V'(1)",
    "V(1)",
)


#: The state vector y(ξ) used for the boundary operator: displacement, slope,
#: moment Mw = Byy W'' + Byz V'' (= −Mz), shear Sw = Mw' (= −Qz), then the y-plane twins.
STATE_NAMES: tuple[str, ...] = ("W", "W'", "Mw", "Sw", "V", "V'", "Mv", "Sv")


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
    def offsets(self) -> tuple[int, int]:
        """0-based indices of (rotation, translation) at ξ = 0; add 4 for ξ = 1."""
        return (0, 1) if self is Plane.Z else (2, 3)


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

    def __post_init__(self) -> None:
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
        return Ends(beta=tuple(values))

    def with_restraint(self, end: str, restraint: Restraint | str, *, plane: Plane | str | None = None) -> Ends:
        """A copy with a named restraint at ``end`` ("left" or "right"), in one plane or both."""
        if end not in ("left", "right"):
            raise InvalidInputError("end", end, "'left' or 'right'")
        r = Restraint.parse(restraint, field_name=f"ends.{end}")
        planes = [Plane(plane)] if plane is not None else [Plane.Z, Plane.Y]
        values = list(self.beta)
        shift = 0 if end == "left" else 4
        for p in planes:
            rot, trans = p.offsets
            values[shift + rot], values[shift + trans] = r.betas
        return Ends(beta=tuple(values))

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
        b = np.array(self.beta)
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
            rot, trans = plane.offsets
            rows = []
            # quantity i of (a + b ξ): slope b, displacement a + b ξ at ξ = 0 and 1
            if self.beta[rot] > 0:
                rows.append([0.0, 1.0])
            if self.beta[trans] > 0:
                rows.append([1.0, 0.0])
            if self.beta[4 + rot] > 0:
                rows.append([0.0, 1.0])
            if self.beta[4 + trans] > 0:
                rows.append([1.0, 1.0])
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
        b0 = np.zeros((8, 8))
        b1 = np.zeros((8, 8))
        # rows 1-4 at ξ = 0, rows 5-8 at ξ = 1; each plane uses (slope, moment) and (disp, shear)
        for base, (rot, trans) in ((0, (0, 1)), (4, (2, 3))):
            b0[rot, base + 1], b0[rot, base + 2] = g1[rot], -g2[rot]  # (5), (7)
            b0[trans, base + 0], b0[trans, base + 3] = g1[trans], g2[trans]  # (6), (8)
            b1[4 + rot, base + 1], b1[4 + rot, base + 2] = g1[4 + rot], g2[4 + rot]  # (9), (11)
            b1[4 + trans, base + 0], b1[4 + trans, base + 3] = g1[4 + trans], -g2[4 + trans]  # (10), (12)
        return b0, b1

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
        return ", ".join(f"beta{i}={b:g}" for i, b in enumerate(self.beta, start=1))
