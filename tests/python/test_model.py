"""uvmsbench.Model on numpy arrays: the identities the dynamics must satisfy, checked on random
seeded states, and the errors for arrays of the wrong size."""

import numpy as np
import pytest

import uvmsbench

from conftest import SOURCE_DIR

RNG = np.random.default_rng(20261217)


def random_state(n=8):
    xi = np.concatenate([RNG.uniform(-2, 2, 3), RNG.uniform(-0.6, 0.6, 3), RNG.uniform(-1, 1, n - 6)])
    zeta = RNG.uniform(-0.5, 0.5, n)
    return xi, zeta


def test_default_model_is_the_paper_uvms():
    model = uvmsbench.Model()
    same = uvmsbench.Model(str(SOURCE_DIR / "plant/models/paper_uvms.json"))
    xi, _ = random_state()
    assert model.num_dof == 8 and model.num_joints == 2
    assert model.dof_names[:6] == ["x", "y", "z", "phi", "theta", "psi"]
    np.testing.assert_array_equal(model.mass_matrix(xi), same.mass_matrix(xi))


def test_mass_matrix_is_symmetric_positive_definite():
    model = uvmsbench.Model()
    for _ in range(20):
        xi, _ = random_state()
        m = model.mass_matrix(xi)
        assert m.shape == (8, 8)
        np.testing.assert_allclose(m, m.T, rtol=0, atol=1e-12 * np.abs(m).max())
        assert np.linalg.eigvalsh(m).min() > 0.0


def test_forward_and_inverse_dynamics_are_inverses():
    model = uvmsbench.Model()
    for _ in range(20):
        xi, zeta = random_state()
        zeta_dot = RNG.uniform(-1, 1, 8)
        tau = model.inverse_dynamics(xi, zeta, zeta_dot)
        np.testing.assert_allclose(model.forward_dynamics(xi, zeta, tau), zeta_dot, rtol=0,
                                   atol=1e-10)
        # tau = M zeta_dot + bias: the three calls agree.
        np.testing.assert_allclose(model.mass_matrix(xi) @ zeta_dot + model.bias(xi, zeta), tau,
                                   rtol=0, atol=1e-10 * max(1.0, np.abs(tau).max()))


def test_rigid_model_at_rest_has_only_restoring_bias():
    model = uvmsbench.Model(rigid=True)
    xi, _ = random_state()
    np.testing.assert_allclose(model.bias(xi, np.zeros(8)), model.restoring(xi), rtol=0,
                               atol=1e-12)


def test_jacobian_maps_zeta_to_xi_dot():
    xi, zeta = random_state()
    np.testing.assert_allclose(uvmsbench.kinematic_jacobian(xi) @ zeta, uvmsbench.xi_dot(xi, zeta),
                               rtol=0, atol=1e-14)


def test_wrong_sizes_are_refused_by_name():
    model = uvmsbench.Model()
    with pytest.raises(ValueError, match="xi: an array of shape 7: expected 8 numbers"):
        model.mass_matrix(np.zeros(7))
    with pytest.raises(ValueError, match="zeta:"):
        model.bias(np.zeros(8), [[0.0] * 8])


def test_a_missing_model_file_is_an_input_error():
    with pytest.raises(uvmsbench.InputError, match="no_such_model.json"):
        uvmsbench.Model("no_such_model.json")
