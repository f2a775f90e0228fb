"""An end body's matrices against a cloud of point masses moved by the exact rigid kinematics.

:class:`EndMass` writes a rigid body's kinetic energy and centrifugal potential from its mass,
centre and inertia tensor.  Here the body is a cloud of particles (tests/reference/tip_body.py,
no pretwist code): its kinetic energy is Σ m |ḋ + ϑ̇ × ρ|² summed over the particles, and its
centrifugal potential −½ η² Σ m |P (X + d + Rot(ϑ) ρ)|² with the finite (Rodrigues) rotation,
differentiated by Cauchy's integral (spectrally accurate).  The body pretwist gets is built
from the cloud's mass, centre, inertias and products only.
"""

import itertools

import numpy as np
import pytest

from pretwist.model.rotation import EndMass, Rotation
from reference import tip_body

SEEDS = (1, 2, 3, 4)
SPEED = 1.7
SETTINGS = list(itertools.product((0.0, 0.1, -0.3), (0.0, 0.2), (0.0, 1.0)))  # precone, hub radius, end


def body_of(cloud: tip_body.Cloud, at: float) -> EndMass:
    return EndMass(at=at, **cloud.end_mass_keywords())


def clouds():
    for seed in SEEDS:
        yield tip_body.random_cloud(np.random.default_rng(seed), particles=3 + seed)


def relative(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))


def test_a_cloud_built_from_a_tensor_has_that_mass_centre_and_tensor():
    tensor = np.array([[0.02, -0.003, 0.001], [-0.003, 0.015, -0.002], [0.001, -0.002, 0.025]])
    cloud = tip_body.cloud_from(0.7, (0.1, -0.05, 0.03), tensor)
    assert cloud.mass == pytest.approx(0.7, rel=1e-15)
    assert np.allclose(cloud.centre, (0.1, -0.05, 0.03), rtol=0, atol=1e-15)
    assert np.allclose(cloud.inertia, tensor, rtol=0, atol=1e-15)
    assert np.allclose(cloud.products, (0.003, 0.002, -0.001), rtol=0, atol=1e-15)


@pytest.mark.parametrize("at", [0.0, 1.0])
def test_the_inertia_tensor_is_the_clouds(at):
    for cloud in clouds():
        assert relative(body_of(cloud, at).inertia_tensor(), cloud.inertia) < 1e-14


@pytest.mark.parametrize("at", [0.0, 1.0])
def test_the_mass_matrix_is_the_clouds_kinetic_energy(at):
    for cloud in clouds():
        body = body_of(cloud, at)
        reference = tip_body.kinetic_hessian(cloud)
        assert relative(body.mass_matrix(), reference) < 1e-13, body.mass_matrix() - reference


@pytest.mark.parametrize(("precone", "hub_radius", "at"), SETTINGS)
def test_the_centrifugal_stiffness_is_the_exact_potentials_hessian(precone, hub_radius, at):
    rotation = Rotation(speed=SPEED, hub_radius=hub_radius, precone=precone)
    for cloud in clouds():
        stiffness = body_of(cloud, at).centrifugal_stiffness(rotation)
        reference = tip_body.centrifugal_hessian(cloud, speed=SPEED, hub_radius=hub_radius, precone=precone, at=at)
        assert relative(stiffness, reference) < 1e-10, np.array2string(stiffness - reference, precision=3)


@pytest.mark.parametrize(("precone", "hub_radius", "at"), SETTINGS)
def test_the_axial_pull_is_the_span_component_of_the_centrifugal_force(precone, hub_radius, at):
    rotation = Rotation(speed=SPEED, hub_radius=hub_radius, precone=precone)
    for cloud in clouds():
        pull = body_of(cloud, at).axial_pull(rotation)
        force = tip_body.span_pull(cloud, hub_radius=hub_radius, precone=precone, at=at)
        gradient = tip_body.centrifugal_gradient(cloud, speed=SPEED, hub_radius=hub_radius, precone=precone, at=at)
        assert pull == pytest.approx(force, rel=1e-13, abs=1e-15)
        assert -gradient[5] / SPEED**2 == pytest.approx(force, rel=1e-12, abs=1e-14)  # the potential's −∂V/∂U


def test_nothing_turns_without_speed():
    body = body_of(next(clouds()), 1.0)
    assert not np.any(body.centrifugal_stiffness(Rotation(speed=0.0, hub_radius=0.2, precone=0.1)))
    assert body.axial_pull(None) == 0.0


def test_the_reference_hessian_against_plain_differences():
    """The Cauchy-integral Hessian of the reference against real central differences (h = 1e-4)."""
    cloud = next(clouds())
    keywords = {"speed": SPEED, "hub_radius": 0.2, "precone": -0.3, "at": 1.0}
    h, e = 1e-4, np.eye(6)

    def v(q):
        return float(tip_body.centrifugal_potential(cloud, np.asarray(q, dtype=float), **keywords))

    plain = np.array(
        [[(v(h * (a + b)) - v(h * (a - b)) - v(h * (b - a)) + v(-h * (a + b))) / (4 * h * h) for b in e] for a in e]
    )
    assert relative(plain, tip_body.centrifugal_hessian(cloud, **keywords)) < 1e-6
