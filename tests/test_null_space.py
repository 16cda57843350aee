"""Identities of the null space function (eq. 8-9), general and diagonal forms."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from sccli.core.sc import null_space, null_space_diagonal

finite = st.floats(-10, 10, allow_nan=False, allow_infinity=False)


def matrices(n):
    return arrays(np.float64, (n, n + 1), elements=finite)


def scale(J):
    return max(1.0, float(np.prod(np.linalg.norm(J, axis=1))))


@settings(max_examples=200, deadline=None)
@given(st.integers(1, 6).flatmap(matrices))
def test_general_form_identities(J):
    n = J.shape[0]
    nu = null_space(J)
    tol = 1e-9 * scale(J) * max(1.0, np.abs(J).max())
    assert np.allclose(J @ nu, 0.0, atol=tol)
    with np.errstate(divide="ignore", invalid="ignore"):  # exact zeros are fine here
        top = np.linalg.det(np.vstack([nu, J]))
        bottom = np.linalg.det(np.vstack([J, nu]))
    sq = nu @ nu
    assert np.isclose(top, sq, rtol=1e-7, atol=1e-9 * scale(J) ** 2)
    assert np.isclose(bottom, (-1) ** n * sq, rtol=1e-7, atol=1e-9 * scale(J) ** 2)


@settings(max_examples=200, deadline=None)
@given(
    st.integers(1, 6).flatmap(
        lambda n: st.tuples(
            arrays(np.float64, n, elements=finite), arrays(np.float64, n, elements=finite)
        )
    )
)
def test_diagonal_form_agrees_with_general(args):
    j_s, d = args
    J = np.column_stack([j_s, np.diag(d)])
    nu_d = null_space_diagonal(j_s, d)
    nu_g = null_space(J)
    assert np.allclose(nu_d, nu_g, rtol=1e-9, atol=1e-9 * scale(J))
    assert np.allclose(J @ nu_d, 0.0, atol=1e-9 * scale(J) * max(1.0, np.abs(J).max()))
    # eq. 9 as written in the paper, where every d_ii != 0
    if np.all(np.abs(d) > 1e-3):
        prod = np.prod(d)
        np.testing.assert_allclose(
            nu_d, np.concatenate([[prod], -j_s / d * prod]), rtol=1e-9, atol=1e-300
        )


def test_null_space_vanishes_exactly_when_rank_drops():
    J = np.array([[1.0, 2.0, 3.0], [2.0, 4.0, 6.0]])  # rank 1
    np.testing.assert_allclose(null_space(J), 0.0, atol=1e-12)
    assert np.linalg.norm(null_space(J + [[0, 0, 0], [0, 0, 1e-3]])) > 1e-4


@settings(max_examples=100, deadline=None)
@given(arrays(np.float64, (3, 4), elements=finite), arrays(np.float64, (3, 3), elements=finite))
def test_mixed_actuators_give_the_same_zero_set(J, A):
    """Actuators u = A theta: J_u = [j_s | J_theta A^-1], nu_u = (nu_0, A nu_theta) / det A.

    So nu_u vanishes exactly where nu does, and nu_u[0] where nu[0] does.
    """
    det = np.linalg.det(A)
    if abs(det) < 1e-2 or np.linalg.cond(A) > 1e4:
        return
    Ju = np.column_stack([J[:, 0], J[:, 1:] @ np.linalg.inv(A)])
    nu, nu_u = null_space(J), null_space(Ju)
    expected = np.concatenate([[nu[0]], A @ nu[1:]]) / det
    assert np.allclose(nu_u, expected, rtol=1e-6, atol=1e-8 * scale(J) * scale(A) ** 3)


def test_batch_axis():
    rng = np.random.default_rng(1)
    J = rng.normal(size=(5, 4, 3, 4))
    nu = null_space(J)
    assert nu.shape == (5, 4, 4)
    np.testing.assert_allclose(nu[2, 1], null_space(J[2, 1]))
    j_s, d = rng.normal(size=(7, 3)), rng.normal(size=(7, 3))
    assert null_space_diagonal(j_s, d).shape == (7, 4)
