"""The ``rft`` command line: results as JSON, NetCDF trajectories, and exit code 2 on bad flags."""

import json
import subprocess
import sys

import pytest
import xarray as xr

from rftcore.cli import main

MARS = [
    "simulate",
    "four-spoke",
    "--bend-angle-deg",
    "150",
    "--length",
    "0.1",
    "--width",
    "0.2",
    "--mass",
    "50",
    "--omega-deg-per-s",
    "25",
    "--gravity",
    "3.71",
    "--drawbar",
    "0.5",
]


def test_json_output_has_the_table_2_4_numbers(capsys):
    assert main(MARS + ["--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["status"] == "ok" and out["status_code"] == 0
    assert round(out["v_avg"], 5) == 0.07331 and round(out["power_avg"], 2) == 7.91
    for key in ("slip", "cost_of_transport", "axle_height_avg", "n_markers"):
        assert key in out


def test_trajectory_file(tmp_path, capsys):
    path = tmp_path / "mars.nc"
    assert main(MARS + ["--duration", "25", "--trajectory", str(path)]) == 0
    ds = xr.load_dataset(path)
    assert ds["v_x"].attrs["units"] == "m s-1" and ds.sizes["time"] > 1000
    assert ds.attrs["Conventions"] == "CF-1.10"
    assert float(ds["time"][-1]) == pytest.approx(25.0)  # the whole --duration, whatever the averaging needs
    # read alone, the file says how it was made and in which sand
    assert json.loads(ds.attrs["medium_json"])["name"] == ds.attrs["medium"] == "generic"
    assert json.loads(ds.attrs["config_json"])["command"][:2] == ["rft", "simulate"]
    assert ds.attrs["rftcore_version"] and ds.attrs["git_revision"]


@pytest.mark.parametrize(
    "flags, named",
    [
        (["--mass", "-50"], "--mass"),
        (["--mass", "nan"], "--mass"),
        (["--width", "0"], "--width"),
        (["--bend-angle-deg", "400"], "--bend-angle-deg"),
        (["--rtol", "2"], "--rtol"),
        (["--crossings", "6,3"], "--crossings"),
        (["--crossings", "x"], "--crossings"),
        (["--zeta-hat", "-1"], "--zeta-hat"),
        (["--averaging", "median"], "--averaging"),
    ],
)
def test_bad_flags_exit_2_naming_the_flag(flags, named, capsys):
    with pytest.raises(SystemExit) as exc:
        main(MARS + flags)
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip()
    assert named in err and len(err.splitlines()) == 1


@pytest.mark.parametrize(
    "argv, named",
    [
        (
            ["simulate", "superball", "--chi", "0", "--radius", "0.1", "--width", "0.1", "--mass", "1", "--omega", "1"],
            "--chi",
        ),
        (["simulate", "superball", "--radius", "0.1", "--width", "0.1", "--mass", "1", "--omega", "1"], "--chi"),
        (["simulate", "hexagon", "--width", "0.1", "--mass", "1", "--omega", "1"], "design"),
    ],
)
def test_bad_design_exits_2(argv, named, capsys):
    with pytest.raises(SystemExit) as exc:
        main(argv)
    assert exc.value.code == 2
    assert named in capsys.readouterr().err


def test_console_script_runs():
    out = subprocess.run([sys.executable, "-m", "rftcore.cli", "simulate", "cylinder"], capture_output=True, text=True)
    assert out.returncode == 2 and "--tread-width" in out.stderr
