"""``rft simulate|forces|slip-curve|animate`` with the user's own wheels: outline files, polar formulas, grousers."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import rftcore.cli as cli
from rftcore.api import interaction
from rftcore.cli import main
from rftcore.model.outlines import grousered, load_outline, polar

WHEELS = Path(__file__).parent.parent / "data" / "wheels"
RUN = ["--tread-width", "0.1", "--mass", "10", "--omega", "2"]
LUGGED = "0.1*(1 + 0.05*cos(8*phi))"


@pytest.fixture
def calls(monkeypatch):
    """Record what would be simulated instead of simulating it."""
    seen = []

    def fake(geometry, conditions, solver, trajectory=False):
        seen.append((geometry, conditions, solver))
        raise SystemExit(0)

    monkeypatch.setattr(cli, "simulate", fake)
    return seen


def _exit(argv, capsys, code=2):
    with pytest.raises(SystemExit) as exc:
        main(argv)
    assert exc.value.code == code
    return capsys.readouterr().err


def test_simulate_takes_each_source_as_the_api_builds_it(calls, capsys, tmp_path):
    csv = WHEELS / "grousered_rim.csv"
    _exit(["simulate", "outline", "--file", str(csv), "--segment-length", "0.002", *RUN], capsys, 0)
    _exit(["simulate", "polar", "--r", LUGGED, "--segments", "240", *RUN], capsys, 0)
    _exit(["simulate", "outline", "--file", str(WHEELS / "crowned_lugged_wheel.stl"), "--section-y", "0.02", *RUN],
          capsys, 0)  # fmt: skip
    argv = ["grousered", "--radius", "0.1", "--grousers", "12", "--grouser-height", "0.01"]
    _exit(["simulate", *argv, "--grouser-thickness", "0.005", *RUN], capsys, 0)
    (g_csv, _, s_csv), (g_polar, _, _), (g_stl, _, _), (g_grousered, _, s_grousered) = calls
    np.testing.assert_array_equal(g_csv.x, load_outline(csv, segment_length=0.002).x)
    np.testing.assert_array_equal(g_polar.x, polar(LUGGED, 240).x)
    assert g_stl.parameters["section_y"] == 0.02
    np.testing.assert_array_equal(g_grousered.x, grousered(0.1, 12, 0.01, 0.005).x)
    # solid outlines get the solid designs' contact ramp by default
    assert s_csv.contact_smoothing == s_grousered.contact_smoothing == cli.SOLID_CONTACT_SMOOTHING


def test_an_open_outline_keeps_the_thesis_contact_rule(calls, capsys, tmp_path):
    spokes = tmp_path / "spokes.csv"
    ends = [(0.1 * math.cos(-2 * math.pi * j / 3), 0.1 * math.sin(-2 * math.pi * j / 3)) for j in range(3)]
    spokes.write_text("id,x,z\n" + "".join(f"{j},0,0\n{j},{x!r},{z!r}\n" for j, (x, z) in enumerate(ends)))
    _exit(["simulate", "outline", "--file", str(spokes), *RUN], capsys, 0)
    (g, _, s), = calls  # fmt: skip
    assert not g.solid and g.symmetry == 3 and s.contact_smoothing == 0.0


def test_millimetre_drawings_are_refused_with_the_scale_flag_and_taken_with_it(calls, capsys, tmp_path):
    rim = tmp_path / "rim_mm.csv"
    rim.write_text(
        "x,z\n" + "".join(f"{float(x)!r},{float(z)!r}\n" for x, z in 1000 * grousered(0.1, 8, 0.01, 0.005).outline[0])
    )
    err = _exit(["simulate", "outline", "--file", str(rim), *RUN], capsys)
    assert str(rim) in err and "look like millimetres" in err and "give --scale 0.001" in err
    _exit(["simulate", "outline", "--file", str(rim), "--scale", "0.001", *RUN], capsys, 0)
    assert calls[-1][0].outer_radius == pytest.approx(math.hypot(0.11, 0.0025))


@pytest.mark.parametrize(
    "argv, named",
    [
        (["polar", "--r", "0.1*(1 + cos(8*phi)"], "--r: expected ')' at column 20"),
        (["polar", "--r", "0.1*theta"], "--r: unknown name 'theta' at column 5"),
        (["polar"], "--r is required for design 'polar'"),
        (["outline"], "--file is required for design 'outline'"),
        (["outline", "--file", "nowhere.csv"], "nowhere.csv: no such file"),
        (["outline", "--file", str(WHEELS / "grousered_rim.csv"), "--segments", "9"], "--segments: applies to"),
        (["outline", "--file", str(WHEELS / "grousered_rim.csv"), "--scale", "-1"], "--scale: scale = -1.0"),
        (["four-spoke", "--bend-angle-deg", "150", "--length", "0.1", "--file", "w.csv"], "--file: applies to design"),
        (["polar", "--r", "0.1", "--file", "w.csv"], "--file: applies to design outline only"),
        (["cylinder", "--radius", "0.1", "--r", "0.1"], "--r: applies to design polar only"),
        (
            [
                "grousered",
                "--radius",
                "0.1",
                "--grousers",
                "8",
                "--grouser-height",
                "-1",
                "--grouser-thickness",
                "0.01",
            ],
            "--grouser-height: height = -1.0",
        ),  # fmt: skip
        (
            [
                "grousered",
                "--radius",
                "0.1",
                "--grousers",
                "8",
                "--grouser-height",
                "0.01",
                "--grouser-thickness",
                "0.1",
            ],
            "--grouser-thickness: thickness = 0.1 m",
        ),  # fmt: skip
    ],
)
def test_bad_user_wheels_exit_2_naming_flag_file_or_token(argv, named, capsys, calls):
    err = _exit(["simulate", *argv, *RUN], capsys)
    assert named in err
    assert not calls


def test_forces_and_slip_curve_on_a_polar_wheel(capsys):
    assert main(["forces", "polar", "--r", LUGGED, "--tread-width", "0.1", "--sinkage", "0.01", "--slip", "0.2",
                 "--omega", "1", "--json"]) == 0  # fmt: skip
    out = json.loads(capsys.readouterr().out)
    want = interaction.loads(polar(LUGGED), 0.01, slip=0.2, omega=1.0, width=0.1, contact_smoothing=1e-4)
    assert out["fx"] == pytest.approx(float(want["fx"]), rel=1e-12) and out["fz"] > 0
    argv = ["slip-curve", "outline", "--file", str(WHEELS / "grousered_rim.csv"), "--tread-width", "0.1"]
    main([*argv, "--mass", "5", "--slips", "0:0.4:0.2", "--json"])
    curves = json.loads(capsys.readouterr().out)["quasi_static"]
    assert curves["slip"] == [0.0, 0.2, 0.4] and all(s == "ok" for s in curves["status"])
    assert curves["drawbar_pull"][2] > curves["drawbar_pull"][0]  # more slip, more pull
    main([*argv, "--mass", "5", "--slips", "0,0.2,0.4", "--json"])  # a list, as rft sweep's grids take
    assert json.loads(capsys.readouterr().out)["quasi_static"] == curves
    main([*argv, "--mass", "5", "--json"])  # no --slips: the driving slips 0 to 0.9
    slips = json.loads(capsys.readouterr().out)["quasi_static"]["slip"]
    assert slips == [round(0.05 * i, 12) for i in range(19)] and cli.DEFAULT_SLIPS == "0:0.9:0.05"


def test_slip_curve_points_out_a_free_wheel_far_from_the_quasi_static_curve(capsys):
    # a six-lobed rim bobs over its lobes: under the quasi-static drawbar pull its free run settles elsewhere
    lobed = ["slip-curve", "polar", "--r", "0.1*(1 + 0.15*cos(6*phi))", "--segments", "64", "--tread-width", "0.05"]
    main([*lobed, "--mass", "3", "--gravity", "3.71", "--slips", "0.4:0.8:0.4", "--dynamic"])
    captured = capsys.readouterr()
    rows = [line.split() for line in captured.out.splitlines()[1:]]
    apart = max(abs(float(d[1]) - float(q[1])) for q, d in zip(rows[:2], rows[2:]))
    assert apart > cli.SLIP_CURVES_APART and f"differs from the quasi-static one by up to {apart:.3g}" in captured.err
    # a round rim with the ramp of docs/interaction.md follows its curve: no note
    round_rim = ["slip-curve", "cylinder", "--radius", "0.13", "--tread-width", "0.16", "--contact-smoothing", "0.01"]
    main([*round_rim, "--mass", "13.25", "--slips", "0.2:0.4:0.2", "--dynamic"])
    assert "note" not in capsys.readouterr().err


def test_animate_draws_a_user_outline(tmp_path, capsys):
    from PIL import Image

    out = tmp_path / "rim.gif"
    argv = ["animate", "outline", "--file", str(WHEELS / "grousered_rim.csv"), *RUN, "--duration", "0.5"]
    assert main([*argv, "--frames", "2", "--dpi", "30", "--output", str(out), "--quiet"]) in (0, 1)
    with Image.open(out) as gif:
        assert gif.n_frames == 2


def test_sweep_writes_the_cube_of_a_users_wheel(tmp_path, capsys):
    import xarray as xr

    from rftcore.api.cubes import condition_cube
    from rftcore.api.settings import Conditions, SolverSettings

    out = tmp_path / "rim.nc"
    argv = ["sweep", "polar", "--r", LUGGED, "--segments", "64", "--tread-width", "0.05", "--gravity", "3.71"]
    assert main([*argv, "--mass", "2:4:2", "--omega", "1,3", "--output", str(out), "--quiet"]) in (0, 1)
    printed = capsys.readouterr().out
    cube = xr.load_dataset(out)
    assert printed.startswith(f"wrote {out}: omega 2, mass 2; ")  # dims in the order omega, mass, drawbar, gravity
    record = json.loads(cube.attrs["config_json"])
    assert cube.attrs["Conventions"] == "CF-1.10" and record["command"][:3] == ["rft", "sweep", "polar"]
    solver = SolverSettings(averaging="exact", contact_smoothing=1e-4)  # the CLI's defaults for a solid wheel
    want = condition_cube(polar(LUGGED, 64), Conditions(omega=1.0, mass=2.0, width=0.05, gravity=3.71), solver,
                          {"omega": [1.0, 3.0], "mass": [2.0, 4.0]})  # fmt: skip
    for name in ("v_avg", "power_avg", "status", "thesis_v_avg"):
        np.testing.assert_array_equal(cube[name].values, want[name].values, err_msg=name)
    # a point that fails is NaN with its status, the cube is written, the exit code says so
    starved = tmp_path / "starved.nc"
    assert main([*argv, "--mass", "2", "--omega", "1,3", "--max-steps", "30", "--output", str(starved), "--quiet"]) == 1
    assert "step_budget 2" in capsys.readouterr().out and np.isnan(xr.load_dataset(starved)["v_avg"]).all()
    for extra, message in (
        (["--mass", "2,-1", "--omega", "1"], "--mass: mass = -1.0 kg"),
        (["--mass", "2", "--omega", "1:3:0"], "--omega: '1:3:0': STEP must be non-zero"),
        (["--mass", "2", "--omega", "1", "--output", str(tmp_path / "rim.txt")], "--output: path"),
    ):
        output = [] if "--output" in extra else ["--output", str(tmp_path / "x.nc")]
        assert message in _exit([*argv, *extra, *output], capsys)
        assert not (tmp_path / "x.nc").exists()


def uneven_six_lobed_rim(path: Path) -> Path:
    """A closed outline CSV of six lobes, one of them 30% deeper: the wheel repeats itself once a turn (symmetry 1),
    every 6 crossings, not every 4."""
    phi = 2 * math.pi * np.arange(120) / 120
    radius = 0.1 + 0.015 * np.cos(6 * phi) * np.where(phi < math.pi / 3, 1.3, 1.0)
    points = np.column_stack([radius * np.cos(phi), radius * np.sin(phi)])
    path.write_text("x,z\n" + "".join(f"{x:.17g},{z:.17g}\n" for x, z in np.vstack([points, points[:1]])))
    return path


def test_no_steady_state_over_windows_that_are_not_whole_periods_names_the_periods(tmp_path, capsys):
    rim = uneven_six_lobed_rim(tmp_path / "rim.csv")
    argv = ["simulate", "outline", "--file", str(rim), "--tread-width", "0.05", "--mass", "3"]
    argv += ["--omega", "2", "--gravity", "3.71", "--averaging", "exact"]
    assert main([*argv, "--periods", "4"]) == 1
    err = capsys.readouterr().err
    assert "no steady state over windows of --periods 4 crossings" in err and "try --periods 6" in err
    assert main([*argv, "--periods", "6", "--json"]) == 0  # the hint's window: whole turns, and the run settles
    out, err = capsys.readouterr()
    assert "note" not in err
    sweep = ["sweep", *argv[1:-2], "--output", str(tmp_path / "rim.nc"), "--quiet"]  # rft sweep says it too
    assert main([*sweep, "--periods", "4"]) == 1 and "try --periods 6" in capsys.readouterr().err
    # --periods auto, simulate's and sweep's default: the whole-period window where 4 crossings are not
    assert main([*argv, "--json"]) == 0
    auto, err = capsys.readouterr()
    assert json.loads(auto) == json.loads(out) and "averaged over windows of 6 (--periods auto)" in err
    assert main(sweep) == 0 and "1 of 1 points averaged over windows of 6 crossings" in capsys.readouterr().err
    with xr.open_dataset(tmp_path / "rim.nc") as cube:
        assert cube["periods"].values.tolist() == [6] and float(cube["v_avg"][0]) == json.loads(out)["v_avg"]
    with pytest.raises(SystemExit) as exc:  # a whole number where the retry is not made
        main(["animate", *argv[1:], "--periods", "auto", "--output", str(tmp_path / "a.gif")])
    assert exc.value.code == 2 and "--periods auto: applies to simulate and sweep" in capsys.readouterr().err


def test_sweep_grids_may_start_negative():
    # "-1,0,1" and "-2:2:2" are values, not flags (argparse alone takes only plain negative numbers)
    base = ["sweep", "cylinder", "--radius", "0.1", "--tread-width", "0.05", "--mass", "5", "--omega", "2"]
    base += ["-o", "c.nc"]
    parser = cli.build_parser()
    assert parser.parse_args([*base, "--drawbar", "-1,0,1"]).drawbar == [-1.0, 0.0, 1.0]
    assert parser.parse_args([*base, "--drawbar", "-2:2:2"]).drawbar == [-2.0, 0.0, 2.0]
    assert parser.parse_args([*base, "--drawbar", "-0.5"]).drawbar == [-0.5]
