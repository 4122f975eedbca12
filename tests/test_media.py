"""RFT fits (eqs. 1.3-1.4, Table 1.1): values, symmetries, and agreement with the NumPy twin."""

import math

import numpy as np
import pytest
from reference import TABLE_1_1, alpha_numpy

from rftcore.model.media import GENERIC_SAND, THESIS_ZETA_HAT, Medium

rng = np.random.default_rng(20150601)


def test_table_1_1_coefficients():
    for key, entries in TABLE_1_1.items():
        table = getattr(GENERIC_SAND, key)
        expected = np.zeros((3, 2))
        for (m, n), v in entries.items():
            expected[m + 1, n] = v
        np.testing.assert_array_equal(table, expected)


def test_zeta_is_the_thesis_scale_factor():
    # A.1: scaleFactor = 2.576 * (g / 9.81); Table 2.3 prints zeta_hat = 0.2626
    assert GENERIC_SAND.zeta(9.81) == pytest.approx(2.576, rel=1e-15)
    assert GENERIC_SAND.zeta(3.71) == pytest.approx(2.576 * 3.71 / 9.81, rel=1e-15)
    assert round(THESIS_ZETA_HAT, 4) == 0.2626


def test_kernel_matches_numpy_twin_over_full_range():
    beta = rng.uniform(-math.pi / 2, math.pi / 2, 2000)
    gamma = rng.uniform(-math.pi / 2, 3 * math.pi / 2, 2000)
    for g in (9.81, 3.71):
        ax, az = GENERIC_SAND.alpha(beta, gamma, g)
        rx, rz = alpha_numpy(beta, gamma, g)
        np.testing.assert_allclose(ax, rx, rtol=0, atol=1e-12 * np.abs(rx).max())
        np.testing.assert_allclose(az, rz, rtol=0, atol=1e-12 * np.abs(rz).max())


def test_generic_fit_is_normalised_at_horizontal_plate_moving_down():
    # eq. 1.5: the fit's alpha_z(0, pi/2) is the reference stress; with Table 1.1 it is 1.000 N/cm^3 (times zeta)
    _, az = GENERIC_SAND.alpha(0.0, math.pi / 2, 9.81)
    assert az == pytest.approx(1.0 * 2.576e6, rel=1e-12)


def test_section_1_2_1_symmetry_examples():
    # alpha_z(-pi/4, -pi/4) = alpha_z(pi/4, 5pi/4) and alpha_x(-pi/4, -pi/4) = -alpha_x(pi/4, 5pi/4)
    ax1, az1 = GENERIC_SAND.alpha(-math.pi / 4, -math.pi / 4)
    ax2, az2 = GENERIC_SAND.alpha(math.pi / 4, 5 * math.pi / 4)
    assert az1 == pytest.approx(az2, rel=1e-13)
    assert ax1 == pytest.approx(-ax2, rel=1e-13)
    assert abs(ax1) > 1e4  # not trivially zero


def test_mirror_symmetry_for_random_angles():
    # mirroring x -> -x maps (beta, gamma) to (-beta, pi - gamma): alpha_z even, alpha_x odd
    beta = rng.uniform(-math.pi / 2, math.pi / 2, 500)
    gamma = rng.uniform(-math.pi / 2, 3 * math.pi / 2, 500)
    ax1, az1 = GENERIC_SAND.alpha(beta, gamma)
    ax2, az2 = GENERIC_SAND.alpha(-beta, math.pi - gamma)
    np.testing.assert_allclose(az1, az2, atol=1e-9 * np.abs(az1).max())
    np.testing.assert_allclose(ax1, -ax2, atol=1e-9 * np.abs(ax1).max())


def test_beta_enters_only_through_two_beta():
    # so the thesis' wrapping of beta (eq. 1.12) changes nothing
    beta = rng.uniform(-math.pi / 2, math.pi / 2, 300)
    gamma = rng.uniform(-math.pi / 2, 3 * math.pi / 2, 300)
    ax1, az1 = GENERIC_SAND.alpha(beta, gamma)
    ax2, az2 = GENERIC_SAND.alpha(beta + math.pi, gamma)
    np.testing.assert_allclose(ax1, ax2, atol=1e-6)
    np.testing.assert_allclose(az1, az2, atol=1e-6)


def test_medium_validation_names_the_field():
    with pytest.raises(ValueError, match="zeta_hat"):
        GENERIC_SAND.with_zeta_hat(-1.0)
    with pytest.raises(ValueError, match=r"Medium.A must have shape \(3, 2\)"):
        Medium("bad", np.zeros(3), np.zeros((3, 2)), np.zeros((3, 2)), np.zeros((3, 2)))
