"""rft simulate/forces: --medium, --medium-file, --drft-lambda, --drft-surface-drop (docs/media.md)."""

import json

import numpy as np
import pytest

from rftcore.cli import main

WHEEL = ["four-spoke", "--bend-angle-deg", "150", "--length", "0.1", "--tread-width", "0.2"]
SIM = ["simulate", *WHEEL, "--mass", "50", "--omega", "3", "--duration", "0.3", "--averaging", "exact"]


@pytest.mark.parametrize(
    "extra, named, text",
    [
        (["--medium", "sandy"], "--medium", "invalid choice"),
        (["--medium-file", "missing.toml"], "--medium-file", "cannot be read"),
        (["--drft-lambda", "1"], "--drft-lambda", "no bulk density"),
        (["--drft-lambda", "-1", "--medium", "poppy_lp"], "--drft-lambda", "drft_lambda = -1.0"),
        (["--drft-surface-drop", "nan"], "--drft-surface-drop", "drft_surface_drop = nan"),
        (["--medium", "generic", "--medium-file", "x.toml"], "--medium-file", "not allowed with"),
    ],
)
def test_bad_medium_and_dynamic_flags_exit_2_naming_them(extra, named, text, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as exc:
        main(SIM + extra)
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert named in err and text in err, err


def test_medium_file_missing_coefficient_is_refused_naming_it(tmp_path, capsys):
    path = tmp_path / "m.toml"
    path.write_text(
        'name = "m"\ncoefficient_order = ["A00", "A10", "B11", "B01", "B-11", "C11", "C01", "C-11"]\n'
        'coefficients = [1, 1, 1, 1, 1, 1, 1, 1]\nscale_factor = 1.0\nsource = "x"\n'
    )
    with pytest.raises(SystemExit):
        main(SIM + ["--medium-file", str(path)])
    assert "coefficient D10 missing" in capsys.readouterr().err


def test_forces_use_the_chosen_medium(capsys):
    # a catalogue sand scaled by 2.02 instead of 2.576: the quasi-static load scales by 2.02 / 2.576
    base = ["forces", *WHEEL, "--sinkage", "0.03", "--vx", "0.0", "--vz", "-0.01", "--omega", "0.0", "--json"]
    loads = []
    for medium in ("generic", "quikrete_ms"):
        assert main(base + ["--medium", medium]) == 0
        loads.append(json.loads(capsys.readouterr().out))
    assert loads[1]["fz"] == pytest.approx(loads[0]["fz"] * 2.02 / 2.576, rel=1e-12)


def test_an_unverified_medium_is_named_once_on_stderr(capsys):
    forces = ["forces", *WHEEL, "--sinkage", "0.01", "--slip", "0.2", "--omega", "1", "--json"]
    rft3d = forces + ["--model", "rft3d", "--plate-thickness", "0.002"]  # reads the medium twice: warns once
    for argv, medium in ((forces, "poppy_lp"), (rft3d, "poppy_cp")):
        assert main(argv + ["--medium", medium]) == 0
        out = capsys.readouterr()
        assert json.loads(out.out)["fz"] > 0  # stdout stays the result
        assert out.err.count(f"warning: medium {medium!r}: its coefficients are not verified") == 1, out.err
    assert main(forces + ["--medium", "mars_mms"]) == 0
    assert "warning" not in capsys.readouterr().err


GENERIC_FILE = (
    'name = "m"\ncoefficient_order = ["A00", "A10", "B11", "B01", "B-11", "C11", "C01", "C-11", "D10"]\n'
    "coefficients = [{a00}, 0.169, 0.212, 0.358, 0.055, -0.124, 0.253, 0.007, 0.088]\nscale_factor = {scale}\n"
    'density = {density}\nsource = "x"\n'
)


@pytest.mark.parametrize(
    "values, text",
    [
        (dict(density=0), "density = 0.0: must be a finite number > 0"),
        (dict(density=-1), "density = -1.0: must be a finite number > 0"),
        (dict(scale=-2.576), "scale_factor = -2.576: must be a finite number > 0"),
        # A00 = -50: sand that pulls a plate pushed straight down
        (dict(a00=-50), "alpha_z(beta = 0, gamma = 90 deg) / zeta = A00 + A10 + B01 + B11 + B-11 = -49.206"),
    ],
)
def test_an_impossible_medium_file_is_refused_naming_the_key(values, text, tmp_path, capsys):
    path = tmp_path / "m.toml"
    path.write_text(GENERIC_FILE.format(**{"a00": 0.206, "scale": 2.576, "density": 1.0, **values}))
    with pytest.raises(SystemExit) as exc:
        main(SIM + ["--medium-file", str(path)])
    err = capsys.readouterr().err
    assert exc.value.code == 2 and "--medium-file" in err and text in err, err


def test_the_catalogue_generic_coefficients_written_as_a_file_are_the_thesis_sand(tmp_path):
    import tomllib

    from rftcore.model.media import GENERIC_SAND, medium_from_record

    record = tomllib.loads(GENERIC_FILE.format(a00=0.206, scale=2.576, density=1.0))
    m = medium_from_record(record)
    assert m.zeta(9.81) == pytest.approx(GENERIC_SAND.zeta(9.81), rel=1e-12)
    assert np.allclose(m.alpha(0.3, 1.1), GENERIC_SAND.alpha(0.3, 1.1), rtol=1e-12, atol=0)
