"""An independent finite-element model of a coupled flap–lag–torsion–axial beam (numpy and scipy
only, nothing from pretwist), for the coupled harmonic and transient responses.

The energies, written here from the section's physics (the chord along (cos θ, sin θ) in (y, z),
the bending rigidities about the tension centre, the elastic axis as the beam line; the same
model as docs/theory_coupled.md §0, without rotation)::

    2U = ∫ [W'' V''] B [W'' V'']ᵀ + G Φ'² + A (U' − e_t (cos θ V'' + sin θ W''))² dξ + Σ β q²
    2T = ∫ M (U̇² + V̇² + Ẇ²) + 2 M e_g (cos θ Ẇ − sin θ V̇) Φ̇ + J Φ̇² dξ

with B = R diag(B1, B2) Rᵀ rotated by the pretwist θ (Byy = B1 c² + B2 s², Bzz = B2 c² + B1 s²,
Byz = (B2 − B1) s c) and J = I_f + I_e.  W and V are Hermite cubics (C¹); Φ and U are cubic
Lagrange polynomials (C⁰, two interior nodes per element).  Every element integral is an
8-point Gauss–Legendre sum (exact for the polynomial parts, 1e-14 for the smooth twist).

The harmonic system is assembled and solved in extended precision (numpy's 80-bit long double,
ε = 1.1e-19, by banded Gaussian elimination with partial pivoting written here): a cubic beam
element's stiffness grows like h⁻³, and in double precision the solution's round-off (about
ε × N⁴) overtook its h⁴ discretisation error from N = 80 elements on (measured: the change
from 80 to 160 elements was 3.7e-8, three times that from 40 to 80).

Boundary conditions as a finite-element code applies them: a held quantity (β = ∞) is a
prescribed degree of freedom (its value moved to the right-hand side); a spring β adds β to
the diagonal and the load β F + F* on the conjugate degree of freedom (F the prescribed
displacement of its far end, F* an end force on a translation).  The steady harmonic response
solves (K − ϖ²M) x = f; the transient is summed in the complete set of the model's own modes
(none truncated) with each coordinate's closed form for the forcing f(τ) = f₀ sin ϖτ or
f₀ (1 − cos ϖτ) from rest.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass

import numpy as np
import scipy.linalg

Law = Callable[[np.ndarray], np.ndarray]

_GAUSS = np.polynomial.legendre.leggauss(8)
#: node dofs: W, W', V, V', Φ, U; then the element's interior Φa, Φb, Ua, Ub (banded numbering)
_NODE = 6
_STRIDE = _NODE + 4
_WIDE = np.longdouble
#: the paper's boundary quantities i = 1..8 as (node end, dof in the node)
_QUANTITIES = {1: (0, 1), 2: (0, 0), 3: (0, 3), 4: (0, 2), 5: (1, 1), 6: (1, 0), 7: (1, 3), 8: (1, 2)}


def _law(value: float | Law) -> Law:
    if callable(value):
        return value
    return lambda x: np.full_like(np.asarray(x, dtype=float), float(value))


@dataclass(frozen=True)
class CoupledSectionLaws:
    """The laws of the reference beam, as plain functions of ξ (or constants)."""

    B1: float | Law
    B2: float | Law
    twist: float | Law
    M: float | Law
    G: float | Law
    flap_inertia: float | Law
    edge_inertia: float | Law
    A: float | Law | None = None
    cg_offset: float | Law = 0.0
    tension_offset: float | Law = 0.0


@dataclass(frozen=True)
class Restraints:
    """β1..β8 (the paper's order), and the twist and axial springs at (ξ = 0, ξ = 1)."""

    beta: tuple[float, ...]
    torsion: tuple[float, float]
    axial: tuple[float, float]


class CoupledFE:
    """The assembled model on ``elements`` equal elements."""

    def __init__(self, laws: CoupledSectionLaws, restraints: Restraints, elements: int) -> None:
        self.laws, self.restraints, self.elements = laws, restraints, elements
        self.size = _STRIDE * elements + _NODE
        self.K, self.M = self._assemble()  # extended precision
        self.prescribed: dict[int, float] = {}
        self.spring_dofs: dict[int, float] = {}
        self._restrain()

    # --- dofs and shape functions --------------------------------------------------------------

    def node_dof(self, node: int, k: int) -> int:
        return _STRIDE * node + k

    def element_dofs(self, e: int) -> np.ndarray:
        """W0, W0', V0, V0', Φ0, U0, W1, W1', V1, V1', Φ1, U1, Φa, Φb, Ua, Ub of element e."""
        left, right = np.arange(_NODE) + _STRIDE * e, np.arange(_NODE) + _STRIDE * (e + 1)
        inner = _STRIDE * e + _NODE + np.arange(4)
        return np.concatenate([left, right, inner])

    @staticmethod
    def _shapes(t: np.ndarray, h: float | np.longdouble) -> dict[str, np.ndarray]:
        """The 16 local functions' rows (16, n_t) for W, W'', V, V'', Φ, Φ', U, U' at t in [0, 1]."""
        n_t = t.size
        names = ("W", "W'", "W''", "V", "V'", "V''", "P", "P'", "U", "U'")
        out = {name: np.zeros((16, n_t), dtype=t.dtype) for name in names}
        hermite = np.stack([1 - 3 * t**2 + 2 * t**3, h * (t - 2 * t**2 + t**3), 3 * t**2 - 2 * t**3, h * (t**3 - t**2)])
        slope = np.stack([(-6 * t + 6 * t**2) / h, 1 - 4 * t + 3 * t**2, (6 * t - 6 * t**2) / h, 3 * t**2 - 2 * t])
        curvature = np.stack([(-6 + 12 * t) / h**2, (-4 + 6 * t) / h, (6 - 12 * t) / h**2, (6 * t - 2) / h])
        nodes = np.array([0, 1, 2, 3], dtype=t.dtype) / 3
        lagrange, dlagrange = np.zeros((4, n_t), dtype=t.dtype), np.zeros((4, n_t), dtype=t.dtype)
        for k in range(4):
            others = [m for m in range(4) if m != k]
            denominator = np.prod([nodes[k] - nodes[m] for m in others])
            lagrange[k] = np.prod([t - nodes[m] for m in others], axis=0) / denominator
            dlagrange[k] = sum(
                np.prod([t - nodes[m] for m in others if m != skip], axis=0) for skip in others
            ) / (denominator * h)
        w_rows, v_rows = [0, 1, 6, 7], [2, 3, 8, 9]
        out["W"][w_rows], out["W'"][w_rows], out["W''"][w_rows] = hermite, slope, curvature
        out["V"][v_rows], out["V'"][v_rows], out["V''"][v_rows] = hermite, slope, curvature
        p_rows, u_rows = [4, 12, 13, 10], [5, 14, 15, 11]  # end, interior a, interior b, end
        out["P"][p_rows], out["P'"][p_rows] = lagrange, dlagrange
        out["U"][u_rows], out["U'"][u_rows] = lagrange, dlagrange
        return out

    def _gauss_elements(self) -> Iterator[tuple[int, np.ndarray, np.ndarray, dict[str, np.ndarray]]]:
        """Each element's index, its Gauss points x, their weights and the shapes there (the same
        local shapes on every element of the uniform mesh)."""
        h = _WIDE(1) / self.elements
        gt, gw = _gauss_wide()
        t = (gt + 1) / 2
        shapes = self._shapes(t, h)
        for e in range(self.elements):
            yield e, e * h + h * t, h * gw / 2, shapes

    def _assemble(self) -> tuple[np.ndarray, np.ndarray]:
        laws = self.laws
        K, M = np.zeros((self.size, self.size), dtype=_WIDE), np.zeros((self.size, self.size), dtype=_WIDE)
        for e, x, w, s in self._gauss_elements():
            theta = _law(laws.twist)(x)
            c, sn = np.cos(theta), np.sin(theta)
            b1, b2 = _law(laws.B1)(x), _law(laws.B2)(x)
            byy, bzz, byz = b1 * c**2 + b2 * sn**2, b2 * c**2 + b1 * sn**2, (b2 - b1) * sn * c
            mass, g = _law(laws.M)(x), _law(laws.G)(x)
            j = _law(laws.flap_inertia)(x) + _law(laws.edge_inertia)(x)
            mcg = mass * _law(laws.cg_offset)(x)
            ke = (s["W''"] * w * byy) @ s["W''"].T + (s["V''"] * w * bzz) @ s["V''"].T
            ke += (s["W''"] * w * byz) @ s["V''"].T + (s["V''"] * w * byz) @ s["W''"].T
            ke += (s["P'"] * w * g) @ s["P'"].T
            me = (s["W"] * w * mass) @ s["W"].T + (s["V"] * w * mass) @ s["V"].T + (s["P"] * w * j) @ s["P"].T
            cross = s["W"] * c - s["V"] * sn  # cos θ W − sin θ V
            me += (cross * w * mcg) @ s["P"].T + (s["P"] * w * mcg) @ cross.T
            if laws.A is not None:
                axial = _law(laws.A)(x)
                strain = s["U'"] - _law(laws.tension_offset)(x) * (c * s["V''"] + sn * s["W''"])
                ke += (strain * w * axial) @ strain.T
                me += (s["U"] * w * mass) @ s["U"].T
            dofs = self.element_dofs(e)
            K[np.ix_(dofs, dofs)] += ke
            M[np.ix_(dofs, dofs)] += me
        return K, M

    def _restrain(self) -> None:
        """Held quantities become prescribed dofs; springs join the diagonal."""
        r = self.restraints
        last = self.elements
        for i, beta in enumerate(r.beta, start=1):
            end, k = _QUANTITIES[i]
            dof = self.node_dof(0 if end == 0 else last, k)
            self._hold_or_spring(dof, beta)
        for end, (torsion, axial) in enumerate(zip(r.torsion, r.axial, strict=True)):
            node = 0 if end == 0 else last
            self._hold_or_spring(self.node_dof(node, 4), torsion)
            self._hold_or_spring(self.node_dof(node, 5), axial if self.laws.A is not None else np.inf)
        if self.laws.A is None:  # no axial field: every U dof is zero
            for node in range(last + 1):
                self.prescribed[self.node_dof(node, 5)] = 0.0
            inner = _STRIDE * np.arange(last) + _NODE
            for dof in np.concatenate([inner + 2, inner + 3]):
                self.prescribed[int(dof)] = 0.0

    def _hold_or_spring(self, dof: int, beta: float) -> None:
        if np.isinf(beta):
            self.prescribed[dof] = 0.0
        elif beta > 0:
            self.K[dof, dof] += beta
            self.spring_dofs[dof] = beta

    # --- loads ---------------------------------------------------------------------------------

    def load_vector(
        self, p: float | Law = 0.0, q: float | Law = 0.0, points: tuple[tuple[float, float, float], ...] = (),
        F: Mapping[int, float] | None = None, Fstar: Mapping[int, float] | None = None,
    ) -> tuple[np.ndarray, dict[int, float]]:  # fmt: skip
        """The consistent load of distributed p (on W), q (on V), point loads (at, P, Q) and the
        boundary inputs: β F + F* on a spring's dof, F on a held one (returned as prescribed values)."""
        f = np.zeros(self.size, dtype=_WIDE)
        for e, x, w, s in self._gauss_elements():
            f[self.element_dofs(e)] += s["W"] @ (w * _law(p)(x)) + s["V"] @ (w * _law(q)(x))
        h = _WIDE(1) / self.elements
        for at, pw, qv in points:
            e = min(int(at / h + 1e-12), self.elements - 1)
            local = self._shapes(np.array([_WIDE(at) / h - e]), h)
            f[self.element_dofs(e)] += local["W"][:, 0] * pw + local["V"][:, 0] * qv
        values = dict(self.prescribed)
        for i, value in (F or {}).items():
            end, k = _QUANTITIES[i]
            dof = self.node_dof(0 if end == 0 else self.elements, k)
            if dof in self.prescribed:
                values[dof] = value
            else:
                f[dof] += self.spring_dofs.get(dof, 0.0) * value
        for i, value in (Fstar or {}).items():
            end, k = _QUANTITIES[i]
            if k not in (0, 2):
                raise ValueError("the reference takes end forces on the translations only")
            dof = self.node_dof(0 if end == 0 else self.elements, k)
            if dof in self.prescribed:
                raise ValueError(f"an end force on the held quantity {i}")
            f[dof] += value
        return f, values

    def _partition(self, values: Mapping[int, float]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        held = np.array(sorted(values), dtype=int)
        free = np.setdiff1d(np.arange(self.size), held)
        return free, held, np.array([values[d] for d in held])

    # --- solutions -----------------------------------------------------------------------------

    def harmonic(self, omega: float, f: np.ndarray, values: Mapping[int, float]) -> np.ndarray:
        """The steady amplitudes x of (K − ϖ²M) x = f with the prescribed values; (size,)."""
        free, held, xp = self._partition(values)
        D = self.K - _WIDE(omega) ** 2 * self.M
        x = np.zeros(self.size, dtype=_WIDE)
        x[held] = xp
        x[free] = banded_solve(D[np.ix_(free, free)], f[free] - D[np.ix_(free, held)] @ xp.astype(_WIDE))
        return np.asarray(x, dtype=float)

    def modes(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The complete set of the model's modes on the free dofs: Λ (ascending), the
        mass-normalised shapes as full vectors (size, n), and the free dofs."""
        free, _, _ = self._partition(self.prescribed)
        K, M = (np.asarray(a[np.ix_(free, free)], dtype=float) for a in (self.K, self.M))
        lam2, phi = scipy.linalg.eigh(K, M)  # double precision (LAPACK): the transient's reference
        full = np.zeros((self.size, free.size))
        full[free] = phi
        return np.sqrt(np.maximum(lam2, 0.0)), full, free

    def transient(self, f0: np.ndarray, omega: float, tau: np.ndarray, kind: str = "sin") -> np.ndarray:
        """x(τ) from rest under f(τ) = f0 sin ϖτ (``kind="sin"``) or f0 (1 − cos ϖτ)
        (``"one_minus_cos"``), homogeneous prescribed values; (n_tau, size)."""
        lam, phi, _ = self.modes()
        g = phi.T @ np.asarray(f0, dtype=float)  # modal forces
        L, T = lam[None, :], tau[:, None]
        if kind == "sin":  # q'' + Λ² q = g sin ϖτ, q(0) = q'(0) = 0
            q = g * (np.sin(omega * T) - omega / L * np.sin(L * T)) / (L**2 - omega**2)
        elif kind == "one_minus_cos":  # q'' + Λ² q = g (1 − cos ϖτ)
            q = g * ((1 - np.cos(L * T)) / L**2 - (np.cos(omega * T) - np.cos(L * T)) / (L**2 - omega**2))
        else:
            raise ValueError(kind)
        return np.asarray(q @ phi.T)

    def fields_at_nodes(self, x: np.ndarray, stations: np.ndarray) -> dict[str, np.ndarray]:
        """W, V, Φ, U of solution vectors x (…, size) at ``stations`` (which must be nodes)."""
        nodes = np.rint(np.asarray(stations) * self.elements).astype(int)
        if not np.allclose(nodes / self.elements, stations, atol=1e-12):
            raise ValueError("stations must be nodes of the mesh")
        return {name: x[..., _STRIDE * nodes + k] for name, k in (("W", 0), ("V", 2), ("Phi", 4), ("U", 5))}


def _gauss_wide() -> tuple[np.ndarray, np.ndarray]:
    """The 8-point Gauss–Legendre rule in extended precision (Newton on P8 from the double nodes)."""
    t = np.asarray(_GAUSS[0], dtype=_WIDE)
    legendre = np.polynomial.legendre.Legendre.basis(8)
    coefficients = np.asarray(legendre.coef, dtype=_WIDE)
    derivative = np.asarray(legendre.deriv().coef, dtype=_WIDE)
    for _ in range(3):
        t = t - np.polynomial.legendre.legval(t, coefficients) / np.polynomial.legendre.legval(t, derivative)
    slope = np.polynomial.legendre.legval(t, derivative)
    return t, 2 / ((1 - t**2) * slope**2)


def banded_solve(A: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Gaussian elimination with partial pivoting of a banded A (any dtype: here long double),
    touching only the band; A (n, n), b (n,) → x (n,)."""
    A, b = A.copy(), b.copy()
    n = A.shape[0]
    rows, cols = np.nonzero(A)
    width = int(np.max(np.abs(rows - cols)))
    for k in range(n):
        stop = min(n, k + width + 1)
        pivot = k + int(np.argmax(np.abs(A[k:stop, k])))
        if pivot != k:
            A[[k, pivot], k : k + 2 * width + 1] = A[[pivot, k], k : k + 2 * width + 1]
            b[[k, pivot]] = b[[pivot, k]]
        right = min(n, k + 2 * width + 1)
        factors = A[k + 1 : stop, k] / A[k, k]
        A[k + 1 : stop, k:right] -= factors[:, None] * A[k, k:right]
        b[k + 1 : stop] -= factors * b[k]
    x = np.zeros(n, dtype=A.dtype)
    for k in range(n - 1, -1, -1):
        right = min(n, k + 2 * width + 1)
        x[k] = (b[k] - A[k, k + 1 : right] @ x[k + 1 : right]) / A[k, k]
    return x


def converged(solve: Callable[[int], dict[str, np.ndarray]], elements: tuple[int, ...]) -> tuple[dict, float]:
    """Richardson extrapolation of ``solve(elements)`` over a sequence of meshes, each twice the
    last, at the rate h⁴ of the cubic elements: the extrapolated fields of the two finest meshes,
    and the reference's own error bound — the largest change of the extrapolation from the
    coarser pair (which the h⁴ rate makes a safe over-estimate once it is in its asymptotic range).
    """
    runs = [solve(n) for n in elements]
    extrapolated = [{k: b[k] + (b[k] - a[k]) / 15.0 for k in b} for a, b in zip(runs[:-1], runs[1:], strict=True)]
    best, previous = extrapolated[-1], extrapolated[-2]
    bound = max(float(np.max(np.abs(best[k] - previous[k]))) for k in best)
    return best, bound
