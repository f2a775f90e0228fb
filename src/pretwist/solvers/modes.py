"""The modal layer's values: the modes of a beam with its ends, whatever solver found them.

:class:`Modes` holds the natural frequencies Λn with their error estimates and the mode
shapes, normalised to εn = 1 (Eq. 44); :func:`span_quadrature` is the rule that every
modal projection (mass products, loads, initial conditions) integrates with.  The
eigen-solvers (:mod:`pretwist.solvers.frequencies`, Galerkin; :mod:`pretwist.solvers.transfer`, the paper's
method) both build these, so neither imports the other's module for them.
"""

from __future__ import annotations

import functools
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, NamedTuple, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._tables import format_table
from .._values import freeze_arrays
from ..errors import InvalidInputError
from ..model.beam import Beam
from ..model.ends import Ends
from ..model.ends import end_quantities as quantities_of_states
from ..model.operator import mass_product
from ..units import Scaling, require_scaling

FloatArray = NDArray[np.float64]

#: The largest number of modes one call may ask for.
MAX_MODES = 500
EPS = np.finfo(float).eps
SIGN_GRID = np.linspace(0.0, 1.0, 101)


class ModeShapes(NamedTuple):
    """Mode shapes and their derived quantities; each field has shape (n_modes, n_xi).

    ``moment_W`` is Mw = Byy Ŵ'' + Byz V̂'' (= −Mz), ``shear_W`` is Sw = Mw' − T Ŵ'
    (the operator's shear, :func:`pretwist.model.operator.shears`); the ``_V`` fields are
    Mv = Bzz V̂'' + Byz Ŵ'' and Mv' − T V̂'.  A coupled beam's are the forces conjugate to its
    end quantities: Mw − e_t s N, Mv − e_t c N with its tension-centre offset
    (:func:`pretwist.model.operator.moments`), and the shears less gw Φ̂, gv Φ̂ rotating
    (:func:`pretwist.model.operator.twist_slope_terms`).

    Examples
    --------
    >>> from pretwist import natural_frequencies
    >>> cantilever = Ends.from_restraints(left="clamped", right="free")
    >>> modes = natural_frequencies(Beam.fixed_frame(Byy=1.0, Bzz=4.0), cantilever, 1)
    >>> shapes = modes.shapes(np.array([0.0, 1.0]))
    >>> np.round(shapes.W[0], 6), np.round(shapes.moment_W[0], 6) + 0.0  # εn = 1: tip 2, root moment 2(βL)²
    (array([0., 2.]), array([7.032031, 0.      ]))
    """

    W: FloatArray
    V: FloatArray
    slope_W: FloatArray
    slope_V: FloatArray
    moment_W: FloatArray
    moment_V: FloatArray
    shear_W: FloatArray
    shear_V: FloatArray


class Shapes(Protocol):
    def __call__(self, xi: FloatArray, derived: bool = True) -> ModeShapes: ...


@dataclass(frozen=True, kw_only=True)
class Modes:
    """The first modes of a restrained beam.

    Attributes
    ----------
    beam, ends
        What was solved.
    frequencies
        Λn, dimensionless natural frequencies in τ units (Λn² is the eigenvalue
        of Eq. 38); shape (n,), ascending, rigid-body zeros first.
    error_estimate
        Estimated absolute error of each Λn; shape (n,).
    rigid_body_modes
        How many of the leading modes are rigid-body motions (Λ = 0).
    method
        The solver that produced them.
    resolution
        A short description of the discretisation (e.g. "1 element, p = 36").

    Examples
    --------
    >>> from pretwist import natural_frequencies
    >>> modes = natural_frequencies(Beam.uniform(), Ends.from_restraints(left="clamped", right="free"), 2)
    >>> modes.count, np.round(modes.norms(), 10)
    (2, array([1., 1.]))
    """

    beam: Beam
    ends: Ends
    frequencies: FloatArray
    error_estimate: FloatArray
    rigid_body_modes: int
    method: str
    resolution: str
    _shapes: Shapes = field(repr=False, compare=False)

    def __post_init__(self) -> None:
        n = self.frequencies.shape
        assert self.frequencies.ndim == 1 and self.error_estimate.shape == n
        assert np.all(np.diff(self.frequencies) >= -1e-12 * max(1.0, float(np.max(self.frequencies))))
        freeze_arrays(self)  # results are values: read-only arrays

    @property
    def count(self) -> int:
        return int(self.frequencies.size)

    @property
    def scaling(self) -> Scaling | None:
        """The SI scaling of the solved beam (``beam.scaling``), None for a dimensionless beam."""
        return self.beam.scaling

    @property
    def frequencies_hz(self) -> FloatArray:
        """fn = Λn / (2π t_ref) in Hz, shape (n,); InvalidInputError for a dimensionless beam."""
        hint = "or convert by hand: scaling.hertz(modes.frequencies)"
        return require_scaling(self.beam.scaling, "modes.frequencies_hz", "a dimensionless beam", hint).hertz(
            self.frequencies
        )

    @property
    def error_estimate_hz(self) -> FloatArray:
        """The error estimate of each fn in Hz, shape (n,); InvalidInputError for a dimensionless beam."""
        hint = "or convert by hand: scaling.hertz(modes.error_estimate)"
        return require_scaling(self.beam.scaling, "modes.error_estimate_hz", "a dimensionless beam", hint).hertz(
            self.error_estimate
        )

    @property
    def eigenvalues(self) -> FloatArray:
        """Λn², shape (n,)."""
        return np.asarray(self.frequencies**2, dtype=float)

    def shapes(self, xi: ArrayLike) -> ModeShapes:
        """Ŵn, V̂n with slopes, moments and shears at ``xi`` (1-D in [0, 1])."""
        return self._shapes(_stations(xi))

    def displacements(self, xi: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """Ŵn, V̂n only (cheaper than :meth:`shapes`); (n_modes, n_xi) each."""
        s = self._shapes(_stations(xi), derived=False)
        return s.W, s.V

    def extension(self, xi: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """The twist Φ̂n and the axial Ûn of a coupled beam's modes at ``xi``; (n_modes, n_xi)
        each, zeros for a field the beam does not have (bending only, or inextensible) or a
        solver that does not compute it.

        Examples
        --------
        >>> from pretwist import natural_frequencies
        >>> modes = natural_frequencies(Beam.uniform(), Ends.from_restraints(left="clamped", right="free"), 1)
        >>> [float(np.max(np.abs(f))) for f in modes.extension([0.5, 1.0])]
        [0.0, 0.0]
        """
        return extension_shapes(self._shapes, _stations(xi))

    def norms(self) -> FloatArray:
        """εn = ∫ M (Ŵn² + V̂n²) dξ (Eq. 44; 1 after normalisation), by the modal layer's
        quadrature (:class:`ModalQuadrature`, split at the beam's breakpoints)."""
        q = ModalQuadrature.of(self.beam, self)
        return np.asarray(np.diag(q.gram(q)), dtype=float)

    def to_table(self, xi: ArrayLike, report: Mapping[str, Any] | None = None, *, speed: str = "") -> str:
        """The frequencies and the shapes at ``xi`` as text: what ``pretwist modes`` prints.

        ``report`` adds what :func:`pretwist.io.polynomials.modal_report` gives: each mode's
        label and flap fraction, the frequencies in Hz (and the shapes in metres) of an SI beam,
        and the ElastoDyn polynomials; ``speed`` is a line on the rotor speed.

        Examples
        --------
        >>> from pretwist import natural_frequencies
        >>> modes = natural_frequencies(Beam.uniform(), Ends.from_restraints(left="clamped", right="free"), 1)
        >>> print(modes.to_table([1.0]).splitlines()[2])
        mode         Lambda     error est.
        """
        x = _stations(xi)
        given = dict(report or {})
        scaling = self.scaling if "frequencies_hz" in given else None
        lines = [f"natural frequencies ({self.method}, {self.resolution}); shapes have eps_n = 1"]
        lines += [speed] if speed else []
        lines.append("")
        labelled = "labels" in given
        header = ["mode", *(["label", "flap frac."] if labelled else []), "Lambda", "error est."]
        header += ["f (Hz)"] if scaling else []
        rows: list[list[float | str]] = []
        for k in range(self.count):
            row: list[float | str] = [str(k + 1)]
            row += [given["labels"][k], float(given["flap_fraction"][k])] if labelled else []
            row += [float(self.frequencies[k]), float(self.error_estimate[k])]
            row += [float(given["frequencies_hz"][k])] if scaling else []
            rows.append(row)
        lines.append(format_table(header, rows, width=14))
        polynomials = given.get("elastodyn")
        if isinstance(polynomials, dict):
            lines += ["", "ElastoDyn mode-shape polynomials (x^2..x^6, sum 1; residual = max deviation)"]
            for block in ("BldFl1Sh", "BldFl2Sh", "BldEdgSh"):
                if block in polynomials["absent"]:
                    lines.append(f"  {block}: absent ({polynomials['absent'][block]})")
                    continue
                numbers = "  ".join(f"{c: .7e}" for c in polynomials[block])
                lines.append(f"  {block}: {numbers}   residual {polynomials['residual'][block]:.2e}")
        shapes = self.shapes(x)
        position, at = ("x (m)", scaling.metres(x)) if scaling else ("xi", x)
        names = field_names(self.beam)  # W, V and a coupled beam's twist Phi [rad] (and U)
        phi, u = self.extension(x) if len(names) > 2 else (None, None)
        fields = [shapes.W, shapes.V, *(f for f in (phi, u) if f is not None)][: len(names)]
        for k in range(self.count):
            title = f"mode {k + 1} ({given['labels'][k]})" if labelled else f"mode {k + 1}"
            table = format_table([position, *names], [[p, *(f[k, j] for f in fields)] for j, p in enumerate(at)])
            lines += ["", title, table]
        return "\n".join(lines)

    def to_dict(self, xi: ArrayLike) -> dict[str, object]:
        """The frequencies, their estimates and W, V at ``xi``: what ``pretwist modes --json`` prints."""
        x = _stations(xi)
        shapes = self.shapes(x)
        return {"frequencies": self.frequencies, "error_estimate": self.error_estimate, "xi": x,
                "W": shapes.W, "V": shapes.V}  # fmt: skip


def extension_shapes(shapes: Shapes, xi: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Φ and U of the modes of ``shapes`` at ``xi`` (zeros where it does not compute them)."""
    extension = getattr(shapes, "extension", None)
    if extension is not None:
        phi, u = extension(xi)
        return np.asarray(phi, dtype=float), np.asarray(u, dtype=float)
    n = shapes(xi[:1], False).W.shape[0]
    return np.zeros((n, xi.size)), np.zeros((n, xi.size))


def field_names(beam: Beam) -> tuple[str, ...]:
    """The displacement fields a response of ``beam`` has: W, V, and a coupled beam's twist Phi
    and (with an axial field) U.

    Examples
    --------
    >>> field_names(Beam.uniform())
    ('W', 'V')
    """
    if beam.coupled is None:
        return ("W", "V")
    return ("W", "V", "Phi", "U") if beam.coupled.has_axial else ("W", "V", "Phi")


def state_extension(states: FloatArray) -> tuple[FloatArray, FloatArray]:
    """The twist Φ and the axial U of states (…, n, m) of a beam's strong form (rows 8 and 10 of
    a coupled beam's, :data:`~pretwist.model.operator.COUPLED_STATE_INDEX`): (…, m) each, zeros
    for a field the state does not have (a bending beam's 8 states, an inextensible beam's 10).

    Examples
    --------
    >>> phi, u = state_extension(np.arange(20.0).reshape(10, 2))
    >>> phi.tolist(), u.tolist()
    ([16.0, 17.0], [0.0, 0.0])
    """
    y = np.asarray(states, dtype=float)
    size = y.shape[-2]
    zero = np.zeros(y.shape[:-2] + y.shape[-1:])
    return (y[..., 8, :] if size > 8 else zero), (y[..., 10, :] if size > 10 else zero.copy())


def extension_end_values(phi: FloatArray, u: FloatArray) -> FloatArray:
    """(Φ(0), U(0), Φ(1), U(1)) of fields at ξ = (0, 1), (…, 2) each: the order of a coupled
    beam's end terms (:attr:`Structure.extension_terms <pretwist.model.structure.Structure.extension_terms>`),
    (4, …), for :meth:`ModalQuadrature.mass_projection`."""
    phi, u = np.asarray(phi, dtype=float), np.asarray(u, dtype=float)
    return np.stack([phi[..., 0], u[..., 0], phi[..., 1], u[..., 1]])


def end_quantities(modes: Modes) -> FloatArray:
    """The boundary quantities i = 1..8 (W'(0), W(0), V'(0), V(0), W'(1), ...) of every mode; (n, 8)."""
    s = modes._shapes(np.array([0.0, 1.0]), derived=False)
    states = np.zeros(s.W.shape + (8,))  # (n, 2, 8): the shapes as states y at both ends
    states[..., 0], states[..., 1], states[..., 4], states[..., 5] = s.W, s.slope_W, s.V, s.slope_V
    return quantities_of_states(states[:, 0], states[:, 1])


def _stations(xi: ArrayLike) -> FloatArray:
    x = np.atleast_1d(np.asarray(xi, dtype=float))
    if x.ndim != 1 or np.any((x < 0) | (x > 1)) or not np.all(np.isfinite(x)):
        raise InvalidInputError("xi", x.tolist(), "stations must be finite and lie in [0, 1]")
    return x


def same_frequency(a: float, b: float, error_a: float, error_b: float) -> bool:
    """Whether two computed frequencies are one degenerate eigenvalue, within what is resolved."""
    return abs(b - a) <= max(1e-9 * a, 10 * (error_a + error_b))


def span_quadrature(beam: Beam, count: int, stations: tuple[float, ...] = ()) -> tuple[FloatArray, FloatArray]:
    """Gauss–Legendre nodes and weights on [0, 1], split at the beam's breakpoints and at
    ``stations`` (point loads: their static responses have a kink there), for the modal
    projections (mass products, loads, initial conditions) of ``count`` modes.

    Each piece of length h gets 3·count·h + 52 points (at least 20): mode n has
    about n/2 half-waves over the span, so a piece needs points in proportion to
    its share of them (on one piece, [0, 1], this is the former rule, 3·count + 32
    with a floor of 64; a 49-station table no longer gets that on each of its 48).

    Parameters
    ----------
    beam
        The beam, whose breakpoints split the span.
    count
        The number of modes to be integrated (it sets the rule's order).
    stations
        More stations at which to split (point loads).

    Returns
    -------
    (points, weights)
        The quadrature over [0, 1].

    Examples
    --------
    >>> points, weights = span_quadrature(Beam.uniform(), 4)
    >>> round(float(weights.sum()), 14), bool(np.all(np.diff(points) > 0))
    (1.0, True)
    """
    edges = np.unique(np.array([0.0, *beam.breakpoints, *stations, 1.0], dtype=float))
    xs, ws = [], []
    for a, b in zip(edges[:-1], edges[1:], strict=True):
        n = max(20, int(np.ceil((3 * count + 32) * (b - a))) + 20, 64 if b - a == 1.0 else 0)
        t, w = _gauss_legendre(n)
        xs.append(a + 0.5 * (b - a) * (t + 1))
        ws.append(0.5 * (b - a) * w)
    return np.concatenate(xs), np.concatenate(ws)


@functools.lru_cache(maxsize=64)
def _gauss_legendre(n: int) -> tuple[FloatArray, FloatArray]:
    t, w = np.polynomial.legendre.leggauss(n)
    t.flags.writeable = False
    w.flags.writeable = False
    return t, w


@dataclass(frozen=True)
class ModalQuadrature:
    """The modes at the span quadrature points, and the projections every modal solver makes.

    One place for the mass inner product of Eq. (44), ∫ M (Ŵₙ w + V̂ₙ v) dξ, and for the
    load projection ∫ (Ŵₙ p + V̂ₙ q) dξ (Eqs. 45–47, 61–63): the transient and the harmonic
    solvers project boundary inputs (through the shifting functions), loads and initial
    conditions with it.
    """

    points: FloatArray  # (n_q,)
    weights: FloatArray  # (n_q,)
    mass: FloatArray  # M times the weights, (n_q,)
    shape_w: FloatArray  # (n_modes, n_q)
    shape_v: FloatArray
    end_shapes: FloatArray = field(default_factory=lambda: np.zeros((0, 8)))  # modes' q_i, (n_modes, 8)
    end_mass: FloatArray = field(default_factory=lambda: np.zeros(8))  # the end masses on q_i, (8,)
    #: a coupled beam's twist and axial shapes at the points, (n_modes, n_q) each, with the
    #: operator's mass terms in them (weighted) and its end bodies' masses on (Φ(0), U(0), Φ(1), U(1))
    coupled: tuple[dict[str, FloatArray], tuple[tuple[FloatArray, str, str], ...], FloatArray, FloatArray] | None = None
    #: the end bodies' off-diagonal mass (:attr:`Structure.body_coupling
    #: <pretwist.model.structure.Structure.body_coupling>`, an offset centre or products of
    #: inertia), the modes' values of its end quantities, (n_modes, n), and which of (the eight
    #: bending quantities, Φ(0), U(0), Φ(1), U(1)) those are; None for point bodies
    body: tuple[FloatArray, FloatArray, NDArray[np.int_]] | None = None

    @classmethod
    def of(cls, beam: Beam, modes: Modes, stations: tuple[float, ...] = ()) -> ModalQuadrature:
        """The quadrature of :func:`span_quadrature`, split also at ``stations``."""
        points, weights = span_quadrature(beam, modes.count, stations)
        shape_w, shape_v = modes.displacements(points)
        end_mass = beam.end_mass_matrix()
        end_shapes = end_quantities(modes) if np.any(end_mass) else np.zeros((modes.count, 8))
        from ..model.structure import Structure

        structure = Structure(beam, modes.ends)
        coupled, ext_shapes = None, np.zeros((modes.count, 4))
        if beam.is_coupled:  # the full kinetic energy: + J Φ² + M U² + the cg's cross terms
            from ..model.operator import BeamOperator, mass_terms

            phi, u = modes.extension(points)
            fields = {"W": shape_w, "V": shape_v, "P": phi, "U": u}
            bending = {("W", "W"), ("V", "V")}
            terms = tuple(
                (coefficient * weights, a, b)
                for coefficient, a, b in mass_terms(BeamOperator.of(beam).at(points))
                if (a, b) not in bending
            )
            ends = structure.extension_terms
            ext_mass = np.zeros(4) if ends is None else np.where(ends.held, 0.0, ends.mass)
            at_ends = modes.extension(np.array([0.0, 1.0]))
            ext_shapes = np.stack([at_ends[0][:, 0], at_ends[1][:, 0], at_ends[0][:, 1], at_ends[1][:, 1]], axis=1)
            coupled = (fields, terms, ext_shapes, ext_mass)
        body = None
        if structure.body_coupling is not None:
            values = np.concatenate([end_shapes, ext_shapes], axis=1)[:, structure.end_quantities]
            body = (np.asarray(values, dtype=np.float64), structure.body_coupling.mass, structure.end_quantities)
        return cls(points, weights, beam.M(points) * weights, shape_w, shape_v, end_shapes, end_mass, coupled, body)

    def gram(self, other: ModalQuadrature) -> FloatArray:
        """The mass products (Eq. 44, :func:`pretwist.model.operator.mass_product`) of these modes with
        ``other``'s at the same points, end masses included; (n_modes, n_other).  For a coupled
        beam, the full kinetic energy's product (the operator's mass terms in Φ and U too)."""
        out = mass_product(
            (self.shape_w, self.shape_v, self.end_shapes), (other.shape_w, other.shape_v, other.end_shapes),
            self.mass, self.end_mass,
        )  # fmt: skip
        if self.coupled is not None and other.coupled is not None:
            mine, terms, ext_a, ext_mass = self.coupled
            theirs, _, ext_b, _ = other.coupled
            for weighted, a, b in terms:
                out = out + (mine[a] * weighted) @ theirs[b].T
            out = out + (ext_a * ext_mass) @ ext_b.T
        if self.body is not None and other.body is not None:  # the bodies' offsets and products
            out = out + self.body[0] @ self.body[1] @ other.body[0].T
        return np.asarray(out, dtype=float)

    def mass_projection(
        self, w: FloatArray, v: FloatArray, ends: FloatArray | None = None, *,
        phi: FloatArray | None = None, u: FloatArray | None = None, extension_ends: FloatArray | None = None,
    ) -> FloatArray:  # fmt: skip
        """∫ M (Ŵₙ w + V̂ₙ v) dξ + Σᵢ mᵢ qᵢ(Ŵₙ) qᵢ(field) for fields w, v at the points, (n_q, ...)
        → (n_modes, ...).  ``ends`` are the field's boundary quantities i = 1..8, (8, ...), for
        the end masses' terms (required when the beam has end masses).

        For a coupled beam the product is the full kinetic energy's, as in :meth:`gram` (Eq. 44
        with the operator's mass terms, :func:`pretwist.model.operator.mass_terms`)::

            ∫ M (Ŵₙ w + V̂ₙ v + Ûₙ u) + M e_g [(cos θ Ŵₙ − sin θ V̂ₙ) φ + Φ̂ₙ (cos θ w − sin θ v)]
              + J Φ̂ₙ φ dξ + (the end bodies' terms)

        with the field's twist ``phi`` and axial ``u`` at the points (zero when not given: a
        field in W, V only still meets the modes' twist through the cg offset), and its
        ``extension_ends`` (Φ(0), U(0), Φ(1), U(1)), (4, ...), for the end bodies' torsional
        inertia and mass (zero when not given)."""
        w, v = np.asarray(w), np.asarray(v)
        if np.any(self.end_mass) and ends is None:
            raise ValueError("a beam with end masses needs the field's end values in its mass product")
        columns = w.reshape(w.shape[0], -1).shape[1]
        q = np.zeros((8, columns)) if ends is None else np.asarray(ends, dtype=float).reshape(8, columns)
        fields = (w.reshape(w.shape[0], -1).T, v.reshape(v.shape[0], -1).T, q.T)
        out = mass_product((self.shape_w, self.shape_v, self.end_shapes), fields, self.mass, self.end_mass)
        if self.coupled is not None:
            mine, terms, ext_shapes, ext_mass = self.coupled

            def flat(value: FloatArray | None, rows: int) -> FloatArray:
                if value is None:
                    return np.zeros((rows, columns))
                return np.asarray(value, dtype=float).reshape(rows, columns)

            n_q = w.shape[0]
            field = {"W": fields[0].T, "V": fields[1].T, "P": flat(phi, n_q), "U": flat(u, n_q)}
            for weighted, a, b in terms:
                out = out + (mine[a] * weighted) @ field[b]
            out = out + (ext_shapes * ext_mass) @ flat(extension_ends, 4)
        if self.body is not None:  # the bodies' offsets and products, on the field's end quantities
            at_ends, body_mass, keep = self.body
            extension = np.zeros((4, columns)) if extension_ends is None else np.reshape(extension_ends, (4, columns))
            out = out + at_ends @ body_mass @ np.concatenate([q, extension])[keep]
        return np.asarray(out.reshape((out.shape[0],) + w.shape[1:]))

    def load_projection(self, p: FloatArray, q: FloatArray) -> FloatArray:
        """∫ (Ŵₙ p + V̂ₙ q) dξ for loads p, q at the points, (n_q, ...) → (n_modes, ...)."""
        return np.asarray((self.shape_w * self.weights) @ p + (self.shape_v * self.weights) @ q)


def first_modes(modes: Modes, count: int) -> Modes:
    """The first ``count`` of ``modes``."""
    return Modes(
        beam=modes.beam,
        ends=modes.ends,
        frequencies=modes.frequencies[:count].copy(),
        error_estimate=modes.error_estimate[:count].copy(),
        rigid_body_modes=min(modes.rigid_body_modes, count),
        method=modes.method,
        resolution=modes.resolution,
        _shapes=_TruncatedShapes(modes._shapes, count),
    )


@dataclass(frozen=True)
class _TruncatedShapes:
    shapes: Shapes
    count: int

    def __call__(self, xi: FloatArray, derived: bool = True) -> ModeShapes:
        full = self.shapes(xi, derived)
        return ModeShapes(*(field[: self.count] for field in full))

    def extension(self, xi: FloatArray) -> tuple[FloatArray, FloatArray]:
        phi, u = extension_shapes(self.shapes, xi)
        return phi[: self.count], u[: self.count]
