"""The media catalogue (data/media/, docs/media.md): each entry's source value, the file format's errors."""

import json
import math

import numpy as np
import pytest

from rftcore.model.media import COEFFICIENT_ORDER, GENERIC_SAND, MEDIA, MEDIA_DIR, load_medium, medium
from rftcore.model.units import EARTH_GRAVITY
from rftcore.output.netcdf import provenance

GOOD = """name = "mine"
coefficient_order = ["A00", "A10", "B11", "B01", "B-11", "C11", "C01", "C-11", "D10"]
coefficients = [0.206, 0.169, 0.212, 0.358, 0.055, -0.124, 0.253, 0.007, 0.088]
scale_factor = 1.5
scale_gravity = 9.81
source = "a test"
"""


def _alpha_z_unscaled(m):
    """alpha_z(0, pi/2) of the fit before scaling, N/cm^3."""
    _, az = m.alpha(0.0, math.pi / 2, EARTH_GRAVITY)
    return az / (m.zeta(EARTH_GRAVITY) * 1e6)


def test_generic_fit_gives_one_newton_per_cm3_times_zeta():
    # Table 1.1's coefficients sum to alpha_z(0, pi/2) = 1 N/cm^3 before scaling, alpha_x(0, pi/2) = 0
    m = MEDIA["generic"]
    ax, az = m.alpha(0.0, math.pi / 2, EARTH_GRAVITY)
    assert az == pytest.approx(1.0e6 * m.zeta(EARTH_GRAVITY), rel=1e-12)
    assert abs(ax) < 1e-9 * az
    assert m.zeta(EARTH_GRAVITY) == pytest.approx(2.576, rel=1e-15)  # A.1 scaleFactor
    assert m is GENERIC_SAND and m.verified


@pytest.mark.parametrize("name, zeta", [("quikrete_ms", 2.02), ("mars_mms", 3.05)])
def test_scaled_sands_reproduce_agarwal_2019_scale_factors(name, zeta):
    # Agarwal et al. 2019 (J. Terramech. 85): the generic shape times the "RFT constant", at Earth gravity
    m = MEDIA[name]
    assert m.zeta(9.81) == pytest.approx(zeta, rel=1e-14)
    _, az = m.alpha(0.0, math.pi / 2, 9.81)
    assert az == pytest.approx(zeta * 1e6, rel=1e-12)  # zeta N/cm^3 for a plate pushed straight down
    for key in "ABCD":
        np.testing.assert_array_equal(getattr(m, key), getattr(GENERIC_SAND, key))
    assert m.verified


@pytest.mark.parametrize("name, total", [("poppy_lp", 0.254), ("poppy_cp", 0.464)])
def test_poppy_seed_fits_are_shipped_unverified(name, total):
    # Li et al. 2013's own fits (not the generic shape): unverified against the supplement, said so in the file
    m = MEDIA[name]
    assert not m.verified and "NOT checked" in m.checked
    assert _alpha_z_unscaled(m) == pytest.approx(total, rel=1e-12)  # A00 + A10 + B11 + B01 + B-11
    assert m.bulk_density == 638.0  # rho_c of Agarwal et al. 2021


def test_every_catalogue_file_loads_and_names_itself():
    files = sorted(MEDIA_DIR.glob("*.toml"))
    assert {f.stem for f in files} == set(MEDIA) and len(files) >= 5
    for f in files:
        m = load_medium(f)
        assert m.reference and m.checked
        assert m.record()["coefficient_order"] == list(COEFFICIENT_ORDER)


def test_record_round_trips(tmp_path):
    m = MEDIA["mars_mms"]
    r = m.record()
    text = "\n".join(
        [
            f'name = "{r["name"]}"',
            f"coefficient_order = {json.dumps(r['coefficient_order'])}",
            f"coefficients = {json.dumps(r['coefficients'])}",
            f"zeta_hat = {r['zeta_hat']!r}",
            f'source = "{r["source"]}"',
        ]
    )
    (tmp_path / "m.toml").write_text(text)
    back = load_medium(tmp_path / "m.toml")
    np.testing.assert_array_equal(back.kernel_coefficients(9.81), m.kernel_coefficients(9.81))


@pytest.mark.parametrize(
    "edit, message",
    [
        (lambda t: t.replace(', "D10"]', "]").replace(", 0.088]", "]"), "coefficient D10 missing"),
        (lambda t: t.replace(", 0.088]", "]"), "8 coefficients for 9 terms"),
        (lambda t: t.replace("0.358", '"a lot"'), "coefficient B01 = 'a lot': must be a finite number"),
        (lambda t: t.replace('source = "a test"\n', ""), "missing key 'source'"),
        (lambda t: t + "zeta_hat = 0.3\n", "exactly one of zeta_hat or scale_factor"),
        (lambda t: t + "colour = 3\n", "unknown keys ['colour']"),
        (
            lambda t: t.replace("scale_factor = 1.5", "scale_factor = -1.5"),
            "scale_factor = -1.5: must be a finite number > 0",
        ),
        (lambda t: t.replace("coefficients = [", "coefficients = ["), None),
    ],
)
def test_user_file_errors_name_the_problem(tmp_path, edit, message):
    path = tmp_path / "user.toml"
    path.write_text(edit(GOOD))
    if message is None:
        assert load_medium(path).zeta(9.81) == pytest.approx(1.5)
        return
    with pytest.raises(ValueError, match="user.toml") as info:
        load_medium(path)
    assert message in str(info.value)


def test_config_medium_is_a_name_or_a_file(tmp_path):
    path = tmp_path / "mine.toml"
    path.write_text(GOOD)
    assert medium("generic") is GENERIC_SAND
    assert medium(str(path)).name == "mine"
    with pytest.raises(ValueError, match="medium = 'sandy'"):
        medium("sandy")


def test_provenance_records_the_medium_in_full():
    attrs = provenance({"medium": "quikrete_ms"}, git_rev="x")
    assert attrs["medium"] == "quikrete_ms"
    record = json.loads(attrs["medium_json"])
    assert record["zeta_hat"] == pytest.approx(2.02 / 9.81) and "Agarwal" in record["source"]


def test_schema_names_the_catalogue():
    # the config schema's pattern lists exactly the catalogue's names (besides files ending in .toml)
    import re
    from pathlib import Path

    from rftcore.config import load_yaml

    schema = load_yaml(Path(__file__).resolve().parents[1] / "workflow" / "schemas" / "config.schema.yaml")
    pattern = schema["properties"]["medium"]["pattern"]
    names = re.match(r"\^\((.*)\|\.\+", pattern).group(1).split("|")
    assert sorted(names) == sorted(MEDIA)
    assert schema["properties"]["media"]["properties"]["media"]["items"]["pattern"] == pattern
