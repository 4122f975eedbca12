"""RFT fits (eqs. 1.3-1.4, Table 1.1): values, symmetries, and agreement with the NumPy twin."""

import math
from dataclasses import replace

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


# --- the poppy-seed fits (data/media/poppy_*.toml, docs/media.md "The poppy-seed coefficients: what was checked")


def test_poppy_lp_coefficients_are_those_of_the_2020_transcription():
    """LP poppy seeds, term by term, as in PeterJochem/Deep_RL
    DDPG/h3pper/createGroundModel/validateModel/DEM_RFT_Comparisons/init_params.m lines 42-53 (commit f0a6cd72,
    2020: "from Table S2 of Li et al. supplementary material", with zeta = 1) and jnskkmhr/IsaacLab
    soft_contact_model.py lines 55-64 (commit 5a1a0057).  Used unscaled: the fit is the medium's stress, N/cm^3."""
    from rftcore.model.media import MEDIA

    m = MEDIA["poppy_lp"]
    record = dict(zip(m.record()["coefficient_order"], m.record()["coefficients"]))
    transcribed = {"A00": 0.051, "A10": 0.047, "B11": 0.053, "B01": 0.083, "B-11": 0.020,
                   "C11": -0.026, "C01": 0.057, "C-11": 0.0, "D10": 0.025}  # fmt: skip
    assert record == transcribed
    assert m.zeta(9.81) == pytest.approx(1.0, rel=1e-15)


def test_poppy_cp_coefficients_are_those_of_the_only_transcription_found():
    """CP poppy seeds as in jnskkmhr/IsaacLab soft_contact_model.py lines 83-92 (commit 5a1a0057); no second
    transcription was found, so the file stays unverified."""
    from rftcore.model.media import MEDIA

    m = MEDIA["poppy_cp"]
    record = dict(zip(m.record()["coefficient_order"], m.record()["coefficients"]))
    transcribed = {"A00": 0.094, "A10": 0.092, "B11": 0.092, "B01": 0.151, "B-11": 0.035,
                   "C11": -0.039, "C01": 0.086, "C-11": 0.018, "D10": 0.046}  # fmt: skip
    assert record == transcribed
    assert m.zeta(9.81) == pytest.approx(1.0, rel=1e-15) and not m.verified


@pytest.mark.parametrize("name, best_zeta, agarwal", [("poppy_lp", 0.2411, 0.35), ("poppy_cp", 0.4261, 0.55)])
def test_generic_shape_fitted_to_li_poppy_fits_falls_below_agarwal_rft_constants(name, best_zeta, agarwal):
    """The generic shape (Table 1.1) fitted by least squares to Li et al.'s own poppy-seed fit over all angles
    (alpha_x and alpha_z) gives zeta = 0.241 (LP) and 0.426 (CP) N/cm^3, a little below the fits' own
    alpha_z(0, pi/2) = 0.254 and 0.464 and well below Agarwal et al. 2019's RFT constants 0.35 and 0.55
    (material table, arXiv:1901.10667): the generic-shape approximation does not account for those gaps."""
    from rftcore.model.media import MEDIA

    beta, gamma = np.meshgrid(  # one period in each angle (beta enters as 2 beta): the Fourier terms are orthogonal
        np.linspace(-math.pi / 2, math.pi / 2, 64, endpoint=False),
        np.linspace(-math.pi, math.pi, 128, endpoint=False),
    )
    generic, poppy = MEDIA["generic"], MEDIA[name]
    g = [a / (generic.zeta(9.81) * 1e6) for a in generic.alpha(beta, gamma, 9.81)]  # N/cm^3, unscaled shape
    p = [a / (poppy.zeta(9.81) * 1e6) for a in poppy.alpha(beta, gamma, 9.81)]
    zeta = sum((gi * pi_).sum() for gi, pi_ in zip(g, p)) / sum((gi * gi).sum() for gi in g)
    assert zeta == pytest.approx(best_zeta, abs=1e-4)
    _, az = poppy.alpha(0.0, math.pi / 2, 9.81)
    assert zeta < az / 1e6 < agarwal


def test_every_one_of_the_24_coefficients_enters_as_eqs_1_3_and_1_4_say():
    # a catalogue file sets nine terms, but Medium takes full (3, 2) tables: the kernel's regrouping of the sums
    # (fit_basis) must be right for the other fifteen too
    beta = rng.uniform(-math.pi / 2, math.pi / 2, 500)
    gamma = rng.uniform(-math.pi / 2, 3 * math.pi / 2, 500)
    for _ in range(5):
        tables = {key: rng.normal(0.0, 0.2, (3, 2)) for key in "ABCD"}
        tables["A"][1, 0] = 1.0 + abs(tables["A"][:, 0].sum() + tables["B"][:, 1].sum())  # resists a plate pushed down
        medium = Medium("random", *(tables[k] for k in "ABCD"))
        twin = {k: {(m - 1, n): tables[k][m, n] for m in range(3) for n in range(2)} for k in "ABCD"}
        ax, az = medium.alpha(beta, gamma, 3.71)
        rx, rz = alpha_numpy(beta, gamma, 3.71, table=twin)
        np.testing.assert_allclose(ax, rx, rtol=0, atol=1e-12 * np.abs(rx).max())
        np.testing.assert_allclose(az, rz, rtol=0, atol=1e-12 * np.abs(rz).max())


def test_zeta_carries_the_density_of_eq_2_9():
    from rftcore.model.media import medium_from_record

    dense = replace(GENERIC_SAND, density=2.0)
    assert dense.zeta(3.71) == 2.0 * GENERIC_SAND.zeta(3.71)
    beta, gamma = rng.uniform(-1.5, 1.5, 50), rng.uniform(-1.5, 4.5, 50)
    for a, b in zip(dense.alpha(beta, gamma, 9.81), GENERIC_SAND.alpha(beta, gamma, 9.81)):
        np.testing.assert_allclose(a, 2.0 * b, rtol=1e-14)
    # a file's scale factor is zeta at its scale gravity, whatever the density: zeta_hat = scale / (g rho)
    record = {
        "name": "dense",
        "coefficient_order": ["A00", "A10", "B11", "B01", "B-11", "C11", "C01", "C-11", "D10"],
        "coefficients": [0.206, 0.169, 0.212, 0.358, 0.055, -0.124, 0.253, 0.007, 0.088],
        "source": "test",
        "scale_factor": 3.0,
        "scale_gravity": 3.71,
        "density": 1.5,
    }
    medium = medium_from_record(record)
    assert medium.zeta(3.71) == pytest.approx(3.0, rel=1e-15) and medium.density == 1.5
    assert medium.zeta(9.81) == pytest.approx(3.0 * 9.81 / 3.71, rel=1e-15)
