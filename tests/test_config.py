"""Config validation: every bad value is rejected with its key, value and allowed range; defaults and grids."""

import copy
from pathlib import Path

import numpy as np
import pytest

from rftcore.config import ConfigError, grid, load_config, validate_config

ROOT = Path(__file__).resolve().parents[1]
SCHEMA = ROOT / "workflow/schemas/config.schema.yaml"


@pytest.fixture(scope="module")
def default():
    return load_config(ROOT / "config/config.yaml", SCHEMA)


def test_default_config_is_valid_and_complete(default):
    assert validate_config({}, SCHEMA) == default  # config.yaml spells out exactly the schema's defaults
    for section in ("solver", "stress_maps", "four_spoke", "length_study", "mass_study", "superball"):
        assert section in default


def test_schema_gives_every_key_a_description_and_default():
    from rftcore.config import _resolve, load_yaml

    schema = load_yaml(SCHEMA)

    def walk(node, path):
        for name, sub in node.get("properties", {}).items():
            sub = _resolve(sub, schema)
            assert sub.get("description"), f"{path}{name} has no description"
            assert "default" in sub, f"{path}{name} has no default"
            walk(sub, f"{path}{name}.")

    walk(schema, "")


def test_matlab_style_grid_includes_stop_only_when_it_lands():
    assert grid({"start": 3.0, "stop": 7.5, "step": 0.2}).size == 23  # MATLAB 3:0.2:7.5 ends at 7.4
    np.testing.assert_allclose(grid({"start": 45, "stop": 315, "step": 5}), np.arange(45, 316, 5))
    assert grid({"start": 3.0, "stop": 7.5, "step": 0.3})[-1] == 7.5  # 16 values, as Table 2.1's 0.5 m row
    assert grid(0.25).tolist() == [0.25]


@pytest.mark.parametrize(
    "edit, named, allowed",
    [
        (lambda c: c["mass_study"].update(mass=[68.0, -5.0]), "mass_study.mass[1] = -5.0", "(0, inf)"),
        (lambda c: c["four_spoke"].update(length=-0.25), "four_spoke.length = -0.25", "(0, inf)"),
        (lambda c: c["solver"].update(rtol="tight"), "solver.rtol = 'tight'", "a number"),
        (
            lambda c: c["four_spoke"].update(omga=3.0),
            "four_spoke.omga: unknown key (did you mean 'omega'?)",
            "allowed keys",
        ),
        (lambda c: c.update(superbal={}), "superbal: unknown key (did you mean 'superball'?)", "allowed keys"),
        (lambda c: c["four_spoke"].update(bend_angle_deg=[90, 400]), "four_spoke.bend_angle_deg[1] = 400", "(0, 360)"),
        (
            lambda c: c["four_spoke"].update(bend_angle_deg={"start": -10, "stop": 90, "step": 5}),
            "four_spoke.bend_angle_deg.start = -10",
            "(0, 360)",
        ),
        (
            lambda c: c["superball"].update(omega={"start": 3, "stop": 7}),
            "superball.omega.step",
            "missing required key",
        ),
        (lambda c: c["superball"].update(chi=[0.0, 1.0]), "superball.chi[0] = 0.0", "(0, inf)"),
        (lambda c: c["solver"].update(rtol=1.5), "solver.rtol = 1.5", "(0, 1)"),
        (lambda c: c.update(gravity=float("nan")), "gravity = nan", "finite"),
        (
            lambda c: c["mass_study"].update(mass=[100.0, 68.0]),
            "mass_study.mass = [100.0, 68.0]",
            "strictly increasing",
        ),
        (lambda c: c["length_study"].update(length=[]), "length_study.length = []", "at least 1"),
        (lambda c: c["solver"].update(crossings=[6, 3]), "solver.crossings = [6, 3]", "U < V"),
        (
            lambda c: c["wheel_sweeps"]["sweeps"].append(dict(c["wheel_sweeps"]["sweeps"][0])),
            "wheel_sweeps.sweeps: names ['grousered_rim'] repeat",
            "files' stem",
        ),
        (
            lambda c: c["wheel_sweeps"]["sweeps"][0].update(periods="sometimes"),
            "wheel_sweeps.sweeps[0].periods = 'sometimes'",
            "auto",
        ),
        (
            lambda c: c["wheel_sweeps"]["sweeps"][0].update(slip_angle_deg=10.0),
            "wheel_sweeps.sweeps[0].slip_angle_deg = 10.0",
            "applies to model rft3d only",
        ),
        (
            lambda c: c["wheel_sweeps"]["sweeps"][1].update(periods=6),
            "wheel_sweeps.sweeps[1].periods = 6",
            "applies to model rft2d only",
        ),
        (
            lambda c: c["wheel_sweeps"]["sweeps"][0].update(periods=5000),
            "wheel_sweeps.sweeps[0].periods = 5000",
            "1000",
        ),
        (
            lambda c: c["wheel_sweeps"]["sweeps"][1].update(slip_angle_deg=[0.0, 90.0]),
            "wheel_sweeps.sweeps[1].slip_angle_deg[1] = 90.0",
            "must be in (-90, 90)",
        ),
        (
            lambda c: c["slip_curves"]["designs"].append(dict(c["slip_curves"]["designs"][0])),
            "slip_curves.designs: names ['cylinder'] repeat",
            "files' stem",
        ),
        (lambda c: c["superball"].update(n_segments=202), "superball.n_segments = 202", "multiple of 4"),
        (lambda c: c["solver"].update(averaging="mean"), "solver.averaging = 'mean'", "one of ['thesis', 'exact']"),
    ],
)
def test_invalid_values_are_named_with_their_range(default, edit, named, allowed):
    bad = copy.deepcopy(default)
    edit(bad)
    with pytest.raises(ConfigError) as info:
        validate_config(bad, SCHEMA)
    message = str(info.value)
    assert named in message and allowed in message, message


def test_every_problem_is_reported_at_once(default):
    bad = copy.deepcopy(default)
    bad["mass_study"]["mass"] = [-1.0]
    bad["four_spoke"]["tread_width"] = 0
    message = str(pytest.raises(ConfigError, validate_config, bad, SCHEMA).value)
    assert "mass_study.mass[0]" in message and "four_spoke.tread_width" in message


def test_triangle_width_in_the_config_is_the_variational_optimum(default):
    """The config states the pulled-triangle width; it must be the dz Euler-Lagrange result it claims to be."""
    from rftcore.analysis.variational import variational_width

    height = default["triangle_pulled"]["height"]
    assert default["triangle_pulled"]["width"] == pytest.approx(variational_width(height, "dz"), abs=5e-4 * height)
    assert default["triangle_wheel"]["width"] == default["triangle_pulled"]["width"]


def test_named_files_are_found_and_their_contents_digested(tmp_path):
    from rftcore.config import file_digests, input_files

    wheel = tmp_path / "wheel.csv"
    wheel.write_text("x,z\n0.1,0\n0,0.1\n-0.1,0\n0,-0.1\n")
    medium = tmp_path / "sand.toml"
    medium.write_text("name = 'sand'\n")
    section = {
        "designs": [{"name": "mine", "design": "outline", "file": str(wheel)}, {"name": "c", "design": "cylinder"}],
        "wheels": [{"name": "w", "wheel": {"design": "outline", "file": str(wheel)}}],
        "note": {"design": "polar", "file": "not-an-outline.csv"},  # only outline designs read a file
    }
    assert input_files(section) == [str(wheel)]
    assert input_files(str(medium)) == [str(medium)] and input_files("generic") == []
    before = file_digests(section)
    wheel.write_text("x,z\n0.2,0\n0,0.2\n-0.2,0\n0,-0.2\n")
    after = file_digests(section)
    assert before.keys() == after.keys() and before != after  # an edited file changes the rules' params
    assert file_digests({"design": "outline", "file": str(tmp_path / "gone.csv")}) == {
        str(tmp_path / "gone.csv"): "missing"
    }


SHIPPED_YAML = sorted(
    str(p.relative_to(ROOT)) for p in [*ROOT.glob("config/*.yaml"), SCHEMA, *ROOT.glob("profiles/*/*.yaml")]
)


@pytest.mark.parametrize("path", SHIPPED_YAML)
def test_load_yaml_gives_what_pyyamls_pure_python_safe_loader_gives(path):
    # load_yaml takes libyaml's parser where PyYAML has it; the objects must be those of yaml.safe_load's own
    import yaml

    from rftcore.config import load_yaml

    with open(ROOT / path) as fh:
        expected = yaml.load(fh, Loader=yaml.SafeLoader)
    got = load_yaml(ROOT / path)
    assert got == expected and repr(got) == repr(expected)  # repr: key order and int/float types too
