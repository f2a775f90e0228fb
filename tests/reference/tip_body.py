"""A rigid end body as a cloud of point masses, and two exact references built on it.

Independent of pretwist (numpy and scipy only; mpmath, if installed, only for an optional
high-precision check): nothing here uses pretwist's mass matrix, its solvers or its sign
conventions beyond the kinematics stated below, which are derived here.

Kinematics (beam axes: x along the span, y along V, z along W).  The end point of the beam's
axis moves by d = (U, V, W); the end section turns by the rotation vector ϑ = (Φ, −W', V'):
a turn ψ about y takes x̂ to (cos ψ, 0, −sin ψ), so a slope W' > 0 (x̂ tilting towards +z) is
ψ = −W'; a turn about z takes x̂ to (cos χ, sin χ, 0), so χ = V'.  A particle at ρ from the end
point moves, to first order, by d + ϑ × ρ; exactly, to X + d + Rot(ϑ) ρ with Rot the finite
rotation by |ϑ| about ϑ/|ϑ| (Rodrigues).

* :class:`Cloud`: its mass, centre, inertia tensor about the centre and products
  (J_xy, J_yz, J_zx) = Σ m (x y, y z, z x) about the centre (the tensor holds −J_xy, ...).
* :func:`kinetic_hessian`: 2T = q̇ᵀ M q̇ on q = (W', W, V', V, Φ, U), by polarisation of
  Σ m |ḋ + ϑ̇ × ρ|² summed over the particles.
* :func:`centrifugal_hessian`: the Hessian at q = 0 of the exact centrifugal potential
  V(q) = −½ η² Σ m |P R|² (spin axis â = (sin βp, 0, cos βp), P = 1 − â âᵀ), by Cauchy's
  integral on circles in the complex plane (the potential is entire in q: spectrally
  accurate, no step-size trade-off).
* :func:`frequencies`: the exact natural frequencies of a uniform untwisted beam clamped at
  ξ = 0 carrying the cloud at ξ = 1: the fields solve the uniform ODEs exactly and the tip
  conditions are Newton–Euler for the body (beam's end force and moment = the body's inertia
  forces and their moments about the end point, from the particles' motion d + ϑ × ρ).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.optimize

#: The end quantities, in the order of every 6-vector and 6x6 matrix here.
QUANTITIES = ("W'", "W", "V'", "V", "Phi", "U")


# --- the body ---------------------------------------------------------------------------------


@dataclass(frozen=True)
class Cloud:
    """Point masses ``masses`` (n,) at ``positions`` (n, 3) from the beam's end point, beam axes."""

    masses: np.ndarray
    positions: np.ndarray

    @property
    def mass(self) -> float:
        return float(np.sum(self.masses))

    @property
    def centre(self) -> np.ndarray:
        return np.asarray(self.masses @ self.positions / self.mass)

    def _relative(self) -> np.ndarray:
        return self.positions - self.centre

    @property
    def inertia(self) -> np.ndarray:
        """J = Σ m (|s|² 1 − s sᵀ) about the centre, s = ρ − centre; (3, 3)."""
        s = self._relative()
        return np.asarray(
            sum(m * (float(v @ v) * np.eye(3) - np.outer(v, v)) for m, v in zip(self.masses, s, strict=True))
        )

    @property
    def products(self) -> tuple[float, float, float]:
        """(J_xy, J_yz, J_zx) = Σ m (x y, y z, z x) about the centre."""
        s = self._relative()
        m = self.masses
        return (float(m @ (s[:, 0] * s[:, 1])), float(m @ (s[:, 1] * s[:, 2])), float(m @ (s[:, 2] * s[:, 0])))

    def end_mass_keywords(self) -> dict[str, object]:
        """The keywords of a body with this mass, centre, inertias and products (J_xx on the
        twist, J_yy on W', J_zz on V')."""
        j = self.inertia
        return {
            "mass": self.mass,
            "offset": tuple(float(v) for v in self.centre),
            "inertia_torsion": float(j[0, 0]),
            "inertia_W": float(j[1, 1]),
            "inertia_V": float(j[2, 2]),
            "products": self.products,
        }


def cloud_from(mass: float, offset: tuple[float, float, float], tensor: np.ndarray) -> Cloud:
    """Six equal particles with total ``mass``, centre ``offset`` and inertia ``tensor`` about it:
    pairs at ± √(3 σᵢ/μ) qᵢ from the centre along the eigenvectors qᵢ of the second moments
    S = ½ tr J − J = Σ m s sᵀ (which must be positive semi-definite)."""
    tensor = np.asarray(tensor, dtype=float)
    second = 0.5 * np.trace(tensor) * np.eye(3) - tensor
    sigma, vectors = np.linalg.eigh(second)
    if sigma[0] < -1e-14 * np.trace(tensor):
        raise ValueError("not the inertia tensor of a body")
    centre = np.asarray(offset, dtype=float)
    arms = np.sqrt(3.0 * np.maximum(sigma, 0.0) / mass)
    points = [centre + sign * arms[i] * vectors[:, i] for i in range(3) for sign in (1.0, -1.0)]
    return Cloud(masses=np.full(6, mass / 6.0), positions=np.array(points))


def random_cloud(rng: np.random.Generator, *, particles: int = 5, reach: float = 0.2, spread: float = 0.08) -> Cloud:
    """A random body: ``particles`` masses in [0.05, 0.5] around a centre within ``reach``."""
    centre = rng.uniform(-reach, reach, 3)
    return Cloud(
        masses=rng.uniform(0.05, 0.5, particles),
        positions=centre + rng.normal(0.0, spread, (particles, 3)),
    )


# --- kinematics ----------------------------------------------------------------------------------


def end_motion(q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """d = (U, V, W) and ϑ = (Φ, −W', V') of q = (W', W, V', V, Φ, U) (last axis; any dtype)."""
    q = np.asarray(q)
    d = np.stack([q[..., 5], q[..., 3], q[..., 1]], axis=-1)
    theta = np.stack([q[..., 4], -q[..., 0], q[..., 2]], axis=-1)
    return d, theta


def particle_motion(cloud: Cloud, q: np.ndarray) -> np.ndarray:
    """The particles' small motions d + ϑ × ρ; (n, 3)."""
    d, theta = end_motion(np.asarray(q, dtype=float))
    return d + np.cross(theta, cloud.positions)


def kinetic_hessian(cloud: Cloud) -> np.ndarray:
    """M with 2T = q̇ᵀ M q̇: the polarisation M_ij = T2(eᵢ + eⱼ) − ... of the exact quadratic
    T2(q̇) = Σ m |ḋ + ϑ̇ × ρ|²; (6, 6)."""

    def twice_t(v: np.ndarray) -> float:
        u = particle_motion(cloud, v)
        return float(np.sum(cloud.masses * np.sum(u * u, axis=1)))

    e = np.eye(6)
    out = np.zeros((6, 6))
    for i in range(6):
        for j in range(6):
            out[i, j] = 0.5 * (twice_t(e[i] + e[j]) - twice_t(e[i]) - twice_t(e[j]))
    return out


def rotation_matrix(theta: np.ndarray) -> np.ndarray:
    """Rodrigues's Rot(ϑ) = 1 + (sin θ/θ) K + ((1 − cos θ)/θ²) K², K = [ϑ]×, θ² = ϑ·ϑ; for a
    complex ϑ too (both coefficients are entire, even functions of θ); shape (..., 3, 3)."""
    theta = np.asarray(theta)
    z2 = np.sum(theta * theta, axis=-1)
    zero = z2 == 0
    z = np.sqrt(np.where(zero, 1.0, z2))
    a = np.where(zero, 1.0, np.sin(z) / z)
    b = np.where(zero, 0.5, 2.0 * np.sin(z / 2) ** 2 / np.where(zero, 1.0, z2))
    k = np.zeros((*theta.shape[:-1], 3, 3), dtype=theta.dtype)
    k[..., 0, 1], k[..., 0, 2], k[..., 1, 2] = -theta[..., 2], theta[..., 1], -theta[..., 0]
    k[..., 1, 0], k[..., 2, 0], k[..., 2, 1] = theta[..., 2], -theta[..., 1], theta[..., 0]
    return np.eye(3) + a[..., None, None] * k + b[..., None, None] * (k @ k)


def spin_geometry(hub_radius: float, precone: float, at: float) -> tuple[np.ndarray, np.ndarray]:
    """P = 1 − â âᵀ (â = (sin βp, 0, cos βp)) and the end's position X = δ (cos βp, 0, −sin βp) + at x̂."""
    spin = np.array([math.sin(precone), 0.0, math.cos(precone)])
    project = np.eye(3) - np.outer(spin, spin)
    end = hub_radius * np.array([math.cos(precone), 0.0, -math.sin(precone)]) + np.array([float(at), 0.0, 0.0])
    return project, end


def centrifugal_potential(
    cloud: Cloud, q: np.ndarray, *, speed: float, hub_radius: float, precone: float, at: float
) -> np.ndarray:
    """V(q) = −½ η² Σ m |P (X + d + Rot(ϑ) ρ)|² (no dot product conjugation: analytic in q);
    q of shape (..., 6), real or complex."""
    project, end = spin_geometry(hub_radius, precone, at)
    d, theta = end_motion(q)
    turned = np.einsum("...ij,nj->...ni", rotation_matrix(theta), cloud.positions)
    position = end + d[..., None, :] + turned  # (..., n, 3)
    planar = position @ project.T
    return -0.5 * speed**2 * np.einsum("n,...ni,...ni->...", cloud.masses, planar, planar)


def _second_derivative_along(f, direction: np.ndarray, radius: float = 0.25, points: int = 64) -> float:
    """g''(0) of the entire g(t) = f(t v) by Cauchy's formula, g''(0) = 2/(2πi) ∮ g/t³ dt, on the
    circle |t| = radius with the trapezoid rule (exponentially accurate for an entire g)."""
    t = radius * np.exp(2j * np.pi * np.arange(points) / points)
    values = f(t[:, None] * direction) - f(np.zeros((1, direction.size)))  # g(0) only adds rounding
    return float(np.real(2.0 * np.mean(values * t**-2)))


def _first_derivative_along(f, direction: np.ndarray, radius: float = 0.25, points: int = 64) -> float:
    t = radius * np.exp(2j * np.pi * np.arange(points) / points)
    values = f(t[:, None] * direction)
    return float(np.real(np.mean(values * t**-1)))


def centrifugal_hessian(cloud: Cloud, *, speed: float, hub_radius: float, precone: float, at: float) -> np.ndarray:
    """The Hessian at q = 0 of :func:`centrifugal_potential` on (W', W, V', V, Φ, U); (6, 6).
    Off the diagonal by ∂ᵢⱼ = (g''(eᵢ + eⱼ) − g''(eᵢ − eⱼ))/4."""

    def f(q: np.ndarray) -> np.ndarray:
        return centrifugal_potential(cloud, q, speed=speed, hub_radius=hub_radius, precone=precone, at=at)

    e = np.eye(6)
    out = np.zeros((6, 6))
    for i in range(6):
        out[i, i] = _second_derivative_along(f, e[i])
        for j in range(i):
            out[i, j] = out[j, i] = 0.25 * (
                _second_derivative_along(f, e[i] + e[j]) - _second_derivative_along(f, e[i] - e[j])
            )
    return out


def centrifugal_gradient(cloud: Cloud, *, speed: float, hub_radius: float, precone: float, at: float) -> np.ndarray:
    """∂V/∂q at q = 0 (the centrifugal forces and moments on the end quantities); (6,)."""

    def f(q: np.ndarray) -> np.ndarray:
        return centrifugal_potential(cloud, q, speed=speed, hub_radius=hub_radius, precone=precone, at=at)

    return np.array([_first_derivative_along(f, e) for e in np.eye(6)])


def span_pull(cloud: Cloud, *, hub_radius: float, precone: float, at: float) -> float:
    """The span component of the body's centrifugal force over η²: Σ m x̂ · P (X + ρ)."""
    project, end = spin_geometry(hub_radius, precone, at)
    return float(np.sum(cloud.masses * ((end + cloud.positions) @ project.T)[:, 0]))


# --- the exact frequency equation ------------------------------------------------------------------


@dataclass(frozen=True)
class UniformBeam:
    """A uniform untwisted beam with M = 1: B_y (W), B_z (V), and, if ``torsion`` is given, the
    torsional rigidity G, the polar inertia J_p per length and the axial rigidity A (all three
    or none)."""

    flap: float
    lag: float
    torsion: float | None = None
    polar: float | None = None
    axial: float | None = None

    @property
    def coupled(self) -> bool:
        return self.torsion is not None


def body_maps(cloud: Cloud) -> tuple[np.ndarray, np.ndarray]:
    """F = Σ m u and H = Σ m ρ × u (u = d + ϑ × ρ) as maps of q; two (3, 6)."""
    force, moment = np.zeros((3, 6)), np.zeros((3, 6))
    for j, e in enumerate(np.eye(6)):
        u = particle_motion(cloud, e)
        force[:, j] = cloud.masses @ u
        moment[:, j] = cloud.masses @ np.cross(cloud.positions, u)
    return force, moment


def _bending_columns(k: np.ndarray, x: float) -> np.ndarray:
    """(..., 4 derivatives, 4 functions): cos kx, sin kx, e^(−kx), e^(−k(1−x)) and their first
    three derivatives (bounded at any k)."""
    c, s = np.cos(k * x), np.sin(k * x)
    d, u = np.exp(-k * x), np.exp(-k * (1 - x))
    rows = [
        [c, s, d, u],
        [-k * s, k * c, -k * d, k * u],
        [-(k**2) * c, -(k**2) * s, k**2 * d, k**2 * u],
        [k**3 * s, -(k**3) * c, -(k**3) * d, k**3 * u],
    ]
    return np.moveaxis(np.array(rows), (0, 1), (-2, -1))


def _bending_clamped(k: np.ndarray, x: float) -> np.ndarray:
    """(..., 4, 2): cos kx − cosh kx and sin kx − sinh kx (the clamped root's pair), scaled by
    e^(−k) (their size at x = 1), and derivatives."""
    c, s = np.cos(k * x), np.sin(k * x)
    ch, sh = np.cosh(k * x) * np.exp(-k), np.sinh(k * x) * np.exp(-k)
    g = np.exp(-k)
    rows = [
        [g * c - ch, g * s - sh],
        [k * (-g * s - sh), k * (g * c - ch)],
        [k**2 * (-g * c - ch), k**2 * (-g * s - sh)],
        [k**3 * (g * s - sh), k**3 * (-g * c - ch)],
    ]
    return np.moveaxis(np.array(rows), (0, 1), (-2, -1))


def _tip_equations(lam, beam: UniformBeam, cloud: Cloud, fields) -> np.ndarray:
    """Newton–Euler at the tip from the fields' values there: each row's residual.

    ``fields`` maps a field name to (value, first, second, third derivative) at ξ = 1 as
    arrays (..., ncoef).  The body's inertia force λ F(q) and its moment about the end point
    λ H(q) balance the beam's end force (A U', −B_z V''', −B_y W''') and moment
    (G Φ', −B_y W'', B_z V'') (the force and moment the beam's inboard part feels from the tip,
    which the body feels reversed)."""
    force, moment = body_maps(cloud)
    zero = np.zeros_like(fields["W"][0])
    w, v = fields["W"], fields["V"]
    phi, u = fields.get("Phi", (zero, zero)), fields.get("U", (zero, zero))
    q = np.stack([w[1], w[0], v[1], v[0], phi[0], u[0]], axis=-2)  # (..., 6, ncoef)
    f = np.einsum("ij,...jk->...ik", force, q)
    h = np.einsum("ij,...jk->...ik", moment, q)
    lam = np.asarray(lam)[..., None]
    rows = [
        -beam.lag * v[3] - lam * f[..., 1, :],
        -beam.flap * w[3] - lam * f[..., 2, :],
        -beam.flap * w[2] - lam * h[..., 1, :],
        beam.lag * v[2] - lam * h[..., 2, :],
    ]
    if beam.coupled:
        rows += [beam.axial * u[1] - lam * f[..., 0, :], beam.torsion * phi[1] - lam * h[..., 0, :]]
    return np.stack(rows, axis=-2)


def _wavenumbers(frequency, beam: UniformBeam):
    lam = np.asarray(frequency, dtype=float) ** 2
    kw, kv = np.sqrt(frequency) / beam.flap**0.25, np.sqrt(frequency) / beam.lag**0.25
    if beam.coupled:
        return lam, kw, kv, frequency * math.sqrt(beam.polar / beam.torsion), frequency / math.sqrt(beam.axial)
    return lam, kw, kv, None, None


def _harmonic(p, x: float, clamped: bool):
    """(value, first, second, third) of cos px, sin px (or sin px alone for a held root)."""
    c, s = np.cos(p * x), np.sin(p * x)
    if clamped:
        return (s[..., None], (p * c)[..., None], (-(p**2) * s)[..., None], (-(p**3) * c)[..., None])
    return (
        np.stack([c, s], -1), np.stack([-p * s, p * c], -1),
        np.stack([-(p**2) * c, -(p**2) * s], -1), np.stack([p**3 * s, -(p**3) * c], -1),
    )  # fmt: skip


def system(frequency, beam: UniformBeam, cloud: Cloud, *, formulation: str = "general") -> np.ndarray:
    """The boundary conditions' matrix on the fields' coefficients at Λ = ``frequency`` (array),
    rows scaled to unit length; (..., n, n) with n = 12 (8 in bending only) for "general" (the
    general solution, clamped root imposed as six rows) or 6 (4) for "clamped" (the clamped
    root's solutions: only the tip's rows).  Entries are entire in Λ: no poles."""
    frequency = np.asarray(frequency, dtype=float)
    lam, kw, kv, s, p = _wavenumbers(frequency, beam)
    names = ["W", "V"] + (["Phi", "U"] if beam.coupled else [])
    if formulation == "general":
        bend = {"W": (_bending_columns(kw, 0.0), _bending_columns(kw, 1.0)),
                "V": (_bending_columns(kv, 0.0), _bending_columns(kv, 1.0))}  # fmt: skip
        tip_fields = {}
        widths = {"W": 4, "V": 4, "Phi": 2, "U": 2}
        offsets = np.cumsum([0] + [widths[n] for n in names])
        ncoef = int(offsets[-1])
        root = np.zeros((*frequency.shape, len(names) + 2 * 2, ncoef))
        r = 0
        for i, name in enumerate(names):
            cols = slice(int(offsets[i]), int(offsets[i + 1]))
            if name in bend:
                at0, at1 = bend[name]
                root[..., r, cols], root[..., r + 1, cols] = at0[..., 0, :], at0[..., 1, :]
                r += 2
                values = [at1[..., j, :] for j in range(4)]
            else:
                at0 = _harmonic(s if name == "Phi" else p, 0.0, False)
                at1 = _harmonic(s if name == "Phi" else p, 1.0, False)
                root[..., r, cols] = at0[0]
                r += 1
                values = list(at1)
            tip_fields[name] = tuple(_pad(v, offsets[i], ncoef) for v in values)
        root = root[..., :r, :]
        matrix = np.concatenate([root, _tip_equations(lam, beam, cloud, tip_fields)], axis=-2)
    elif formulation == "clamped":
        widths = {"W": 2, "V": 2, "Phi": 1, "U": 1}
        offsets = np.cumsum([0] + [widths[n] for n in names])
        ncoef = int(offsets[-1])
        tip_fields = {}
        for i, name in enumerate(names):
            if name in ("W", "V"):
                at1 = _bending_clamped(kw if name == "W" else kv, 1.0)
                values = [at1[..., j, :] for j in range(4)]
            else:
                values = list(_harmonic(s if name == "Phi" else p, 1.0, True))
            tip_fields[name] = tuple(_pad(v, offsets[i], ncoef) for v in values)
        matrix = _tip_equations(lam, beam, cloud, tip_fields)
    else:
        raise ValueError(formulation)
    return matrix / np.linalg.norm(matrix, axis=-1, keepdims=True)


def _pad(values: np.ndarray, start: int, total: int) -> np.ndarray:
    out = np.zeros((*values.shape[:-1], total))
    out[..., int(start) : int(start) + values.shape[-1]] = values
    return out


def determinant(frequency, beam: UniformBeam, cloud: Cloud, *, formulation: str = "general"):
    return np.linalg.det(system(frequency, beam, cloud, formulation=formulation))


def frequencies(
    beam: UniformBeam, cloud: Cloud, count: int = 8, *, formulation: str = "general",
    start: float = 0.05, ratio: float = 1.0005, limit: float = 1e5,
) -> np.ndarray:  # fmt: skip
    """The first ``count`` natural frequencies Λ: the determinant's sign changes on a geometric
    grid (step ``ratio``) from ``start``, each closed by Brent's method to rounding."""
    roots: list[float] = []
    lo = start
    while len(roots) < count and lo < limit:
        grid = lo * ratio ** np.arange(4001)
        values = determinant(grid, beam, cloud, formulation=formulation)
        for a, b, fa, fb in zip(grid[:-1], grid[1:], values[:-1], values[1:], strict=True):
            if fa == 0.0:
                roots.append(float(a))
            elif fa * fb < 0:

                def f(x: float) -> float:
                    return float(determinant(np.array([x]), beam, cloud, formulation=formulation)[0])

                roots.append(scipy.optimize.brentq(f, a, b, xtol=1e-300, rtol=1e-15, maxiter=500))
            if len(roots) == count:
                break
        lo = float(grid[-1])
    if len(roots) < count:
        raise RuntimeError(f"found {len(roots)} roots below {limit}")
    return np.array(roots)


def polished_mpmath(beam: UniformBeam, cloud: Cloud, roots: np.ndarray, digits: int = 30) -> list[float]:
    """The roots refined with mpmath at ``digits`` (optional: mpmath is not a test dependency),
    on the clamped formulation written out again in mpmath arithmetic (a check of the float
    roots' precision)."""
    import mpmath as mp  # noqa: PLC0415

    mp.mp.dps = digits
    force, moment = body_maps(cloud)

    def det(x):
        lam = x**2
        kw, kv = mp.sqrt(x) / mp.mpf(beam.flap) ** 0.25, mp.sqrt(x) / mp.mpf(beam.lag) ** 0.25

        def bend(k):
            c, s, ch, sh = mp.cos(k), mp.sin(k), mp.cosh(k), mp.sinh(k)
            return [
                [c - ch, s - sh],
                [k * (-s - sh), k * (c - ch)],
                [k**2 * (-c - ch), k**2 * (-s - sh)],
                [k**3 * (s - sh), k**3 * (-c - ch)],
            ]

        names = ["W", "V"] + (["Phi", "U"] if beam.coupled else [])
        n = 2 * 2 + (2 if beam.coupled else 0)
        fields, col = {}, 0
        for name in names:
            cols = 2 if name in ("W", "V") else 1
            if name in ("W", "V"):
                b = bend(kw if name == "W" else kv)
            else:
                p = x * mp.sqrt(mp.mpf(beam.polar) / beam.torsion) if name == "Phi" else x / mp.sqrt(beam.axial)
                b = [[mp.sin(p)], [p * mp.cos(p)], [-(p**2) * mp.sin(p)], [-(p**3) * mp.cos(p)]]
            fields[name] = [[0] * col + row + [0] * (n - col - cols) for row in b]
            col += cols
        zero = [[0] * n for _ in range(4)]
        w, v = fields["W"], fields["V"]
        phi, u = fields.get("Phi", zero), fields.get("U", zero)
        q = [w[1], w[0], v[1], v[0], phi[0], u[0]]
        fq = [[sum(mp.mpf(force[i, j]) * q[j][c] for j in range(6)) for c in range(n)] for i in range(3)]
        hq = [[sum(mp.mpf(moment[i, j]) * q[j][c] for j in range(6)) for c in range(n)] for i in range(3)]
        rows = [
            [-beam.lag * v[3][c] - lam * fq[1][c] for c in range(n)],
            [-beam.flap * w[3][c] - lam * fq[2][c] for c in range(n)],
            [-beam.flap * w[2][c] - lam * hq[1][c] for c in range(n)],
            [beam.lag * v[2][c] - lam * hq[2][c] for c in range(n)],
        ]
        if beam.coupled:
            rows += [
                [beam.axial * u[1][c] - lam * fq[0][c] for c in range(n)],
                [beam.torsion * phi[1][c] - lam * hq[0][c] for c in range(n)],
            ]
        return mp.det(mp.matrix(rows))

    return [float(mp.findroot(det, mp.mpf(r), verify=False)) for r in roots]
