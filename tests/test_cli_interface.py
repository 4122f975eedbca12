"""The ``rft`` interface (issue 15): output paths checked before any run, strict JSON, ``--version`` and the bare
command, flags that do not apply to the design, the unit of ``*-deg`` errors, the solid designs' contact default,
the config's flag names beside their old spellings, archives verified before they open, and the API's type errors
and Dataset sweeps.

Most cases replace ``rftcore.cli.simulate`` by a stand-in: they test what the command line does around a run.
"""

from __future__ import annotations

import io
import json
import math
import re
import subprocess
import sys
import tarfile
import time

import numpy as np
import pytest
import xarray as xr

import rftcore.cli as cli
from rftcore import Conditions, SolverSettings, __version__, four_spoke, simulate, superball, sweep
from rftcore.api.cubes import DIMENSIONS, VARIABLES
from rftcore.api.packing import SWEEP_FIELDS
from rftcore.api.settings import Result
from rftcore.api.simulation import FIELD_ATTRS
from rftcore.cli import build_parser, main, status_text
from rftcore.model.status import Status, flag_meanings
from rftcore.output.archive import write_archive
from rftcore.output.netcdf import write_netcdf

FOUR_SPOKE = ["four-spoke", "--bend-angle-deg", "150", "--length", "0.1"]
SUPERBALL = ["superball", "--chi", "2", "--radius", "0.1"]
CYLINDER = ["cylinder", "--radius", "0.1"]
TRIANGLE = ["triangle", "--height", "0.3", "--vertex-depth", "0.1"]
DESIGNS = {"four-spoke": FOUR_SPOKE, "superball": SUPERBALL, "cylinder": CYLINDER, "triangle": TRIANGLE}
RUN = ["--tread-width", "0.2", "--mass", "5", "--omega", "1"]


def _whole_word(flag, text):
    return re.search(rf"(?<![\w-]){re.escape(flag)}(?![\w-])", text)


def _result(status=Status.OK, value=0.1, trajectory=None):
    fields = {k: (int(status) if k in ("status", "thesis_status") else value) for k in SWEEP_FIELDS}
    fields.update(status=status, n_markers=7, n_steps=10, n_rhs=60)
    return Result(averaging="thesis", trajectory=trajectory, **fields)


@pytest.fixture
def calls(monkeypatch):
    """Replace the simulation: record its inputs, return a fixed result (with a small trajectory)."""
    seen = []

    def fake(geometry, conditions, solver, trajectory=False):
        seen.append((geometry, conditions, solver))
        return _result(trajectory=xr.Dataset({"x": ("time", [0.0, 1.0])}) if trajectory else None)

    monkeypatch.setattr(cli, "simulate", fake)
    return seen


@pytest.fixture
def no_run(monkeypatch):
    """Fail the test if anything is simulated or animated."""

    def forbidden(*args, **kwargs):
        raise AssertionError("simulated before the flags were checked")

    monkeypatch.setattr(cli, "simulate", forbidden)
    monkeypatch.setattr(cli.animations, "animate", forbidden)


def _exit_2(argv, capsys):
    with pytest.raises(SystemExit) as exc:
        main(argv)
    assert exc.value.code == 2
    captured = capsys.readouterr()
    err = captured.err.strip()
    assert captured.out == "" and len(err.splitlines()) == 1, err
    return err


# --- the bare command and --version


def test_no_arguments_prints_the_usage_and_exits_2(capsys):
    with pytest.raises(SystemExit) as exc:
        main([])
    assert exc.value.code == 2
    captured = capsys.readouterr()
    assert captured.out == "" and captured.err.startswith("usage: rft")
    for command in ("simulate", "animate", "verify-archive", "open-archive", "--version"):
        assert command in captured.err


def test_console_script_without_arguments():
    out = subprocess.run([sys.executable, "-m", "rftcore.cli"], capture_output=True, text=True)
    assert out.returncode == 2 and out.stderr.startswith("usage: rft") and "Traceback" not in out.stderr


def test_version(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["--version"])
    assert exc.value.code == 0
    assert capsys.readouterr().out == f"rft (rftcore) {__version__}\n"


# --- output paths: checked before anything runs, nothing written


@pytest.mark.parametrize(
    "path, why",
    [
        ("/nonexistent/dir/t.nc", "does not exist"),
        ("t.csv", "must end in .nc"),
        ("t", "must end in .nc"),
        ("sub", "is a folder"),
    ],
)
def test_trajectory_path_is_checked_before_the_run(path, why, tmp_path, monkeypatch, capsys, no_run):
    monkeypatch.chdir(tmp_path)
    if path == "sub":
        (tmp_path / "sub.nc").mkdir()
        path = "sub.nc"
    t0 = time.perf_counter()
    err = _exit_2(["simulate", *FOUR_SPOKE, *RUN, "--trajectory", path], capsys)
    assert time.perf_counter() - t0 < 2.0
    assert _whole_word("--trajectory", err) and why in err and "Traceback" not in err
    assert [p.name for p in tmp_path.iterdir()] == (["sub.nc"] if path == "sub.nc" else [])


def test_trajectory_folder_must_be_writable(tmp_path, capsys, no_run, monkeypatch):
    monkeypatch.setattr(cli.os, "access", lambda path, mode: False)  # as a read-only folder is, even for root
    err = _exit_2(["simulate", *FOUR_SPOKE, *RUN, "--trajectory", str(tmp_path / "t.nc")], capsys)
    assert _whole_word("--trajectory", err) and "not writable" in err
    assert not list(tmp_path.iterdir())


@pytest.mark.parametrize("path, why", [("/nonexistent/dir/a.gif", "does not exist"), ("a.mp4", ".gif")])
def test_animate_output_is_checked_before_the_run(path, why, tmp_path, monkeypatch, capsys, no_run):
    monkeypatch.chdir(tmp_path)
    err = _exit_2(["animate", *SUPERBALL, *RUN, "--duration", "0.5", "--output", path], capsys)
    assert _whole_word("--output", err) and why in err
    assert not list(tmp_path.iterdir())


def test_trajectory_is_written(tmp_path, capsys, calls):
    path = tmp_path / "t.nc"
    assert main(["simulate", *FOUR_SPOKE, *RUN, "--trajectory", str(path)]) == 0
    assert xr.load_dataset(path)["x"].values.tolist() == [0.0, 1.0]
    assert capsys.readouterr().out.startswith("status")


def test_a_failed_trajectory_write_keeps_the_result(tmp_path, capsys, calls, monkeypatch):
    def full_disk(ds, path, attrs=None):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(cli, "write_netcdf", full_disk)
    assert main(["simulate", *FOUR_SPOKE, *RUN, "--json", "--trajectory", str(tmp_path / "t.nc")]) == 1
    captured = capsys.readouterr()
    assert json.loads(captured.out)["v_avg"] == 0.1  # the computed result is printed, not lost
    err = captured.err.strip()
    assert len(err.splitlines()) == 1 and _whole_word("--trajectory", err) and "No space left" in err


# --- strict JSON and the status line


def _strict(text):
    def refuse(name):
        raise ValueError(f"not JSON: {name}")

    return json.loads(text, parse_constant=refuse)


def test_json_is_strict_with_null_for_nan(capsys):
    """A run out of steps: its averages are NaN, printed as null (a real run, a few steps)."""
    assert main(["simulate", *FOUR_SPOKE, *RUN, "--max-steps", "10", "--json"]) == 1
    out = _strict(capsys.readouterr().out)
    assert out["status"] == "step_budget" and out["status_code"] == int(Status.STEP_BUDGET)
    assert out["v_avg"] is None and out["power_avg"] is None and out["n_steps"] >= 10


def test_json_maps_infinities_to_null(capsys, monkeypatch):
    monkeypatch.setattr(cli, "simulate", lambda *a, **k: _result(Status.SANK, value=math.inf))
    assert main(["simulate", *FOUR_SPOKE, *RUN, "--json"]) == 1
    out = _strict(capsys.readouterr().out)
    assert out["v_avg"] is None and out["n_markers"] == 7 and out["status"] == "sank"


@pytest.mark.parametrize("status", list(Status))
def test_status_is_printed_once(status):
    text = status_text(status)
    name = status.name.lower()
    assert text.startswith(name)
    for said in (name, name.replace("_", " ")):
        assert not text.startswith(f"{name} ({said})") and not text.startswith(f"{name} ({said}:"), text
    if status.description in (name, name.replace("_", " ")):
        assert text == name


class _Fake:
    def __init__(self, name, description):
        self.name, self.description = name, description


@pytest.mark.parametrize(
    "description, shown",
    [
        ("ok", "ok"),
        ("ok: the averages are settled", "ok (the averages are settled)"),
        ("the wheel sank", "ok (the wheel sank)"),
    ],
)
def test_status_text_drops_a_repeated_name(description, shown):
    assert status_text(_Fake("OK", description)) == shown


def test_ok_status_line(capsys, calls):
    assert main(["simulate", *FOUR_SPOKE, *RUN]) == 0
    line = capsys.readouterr().out.splitlines()[0]
    assert line.split()[:2] == ["status", "ok"] and len(re.findall(r"\bok\b", line)) == 1, line


# --- flags that do not apply to the design


FOREIGN = [
    ("superball", "--bend-angle-deg", "150", "four-spoke"),
    ("superball", "--bend-angle", "2.6", "four-spoke"),
    ("cylinder", "--length", "0.1", "four-spoke"),
    ("four-spoke", "--chi", "2", "superball"),
    ("cylinder", "--chi", "2", "superball"),
    ("four-spoke", "--radius", "0.1", "superball, cylinder"),
    ("triangle", "--radius", "0.1", "superball, cylinder"),
    ("superball", "--height", "0.3", "triangle"),
    ("four-spoke", "--vertex-depth", "0.1", "triangle"),
    ("cylinder", "--triangle-width", "0.05", "triangle"),
    ("four-spoke", "--vertex-offset", "0.05", "triangle"),
    ("four-spoke", "--contact-smoothing", "0", "superball, cylinder"),
    ("triangle", "--contact-smoothing", "1e-4", "superball, cylinder"),
]


@pytest.mark.parametrize("design, flag, value, designs", FOREIGN)
def test_a_flag_for_another_design_is_refused(design, flag, value, designs, capsys, no_run):
    err = _exit_2(["simulate", *DESIGNS[design], *RUN, flag, value], capsys)
    assert _whole_word(flag, err) and designs in err and repr(design) in err


def test_foreign_flags_are_refused_by_animate_too(tmp_path, capsys, no_run):
    err = _exit_2(["animate", *SUPERBALL, *RUN, "--length", "0.1", "--output", str(tmp_path / "a.gif")], capsys)
    assert _whole_word("--length", err) and "four-spoke" in err


# --- the unit of the message is the unit given


@pytest.mark.parametrize("value", ["400", "360", "0", "-10", "nan", "inf"])
def test_bend_angle_deg_errors_speak_degrees(value, capsys, no_run):
    argv = ["simulate", "four-spoke", "--length", "0.1", *RUN, "--bend-angle-deg", value]
    err = _exit_2(argv, capsys)
    assert _whole_word("--bend-angle-deg", err) and "deg" in err and "(0, 360)" in err
    assert "rad" not in err and "pi" not in err


def test_omega_deg_per_s_errors_speak_degrees(capsys, no_run):
    argv = ["simulate", *FOUR_SPOKE, "--tread-width", "0.2", "--mass", "5", "--omega-deg-per-s", "-25"]
    err = _exit_2(argv, capsys)
    assert _whole_word("--omega-deg-per-s", err) and "deg/s" in err and "rad" not in err


def test_omega_says_what_is_allowed(capsys, no_run):
    err = _exit_2(["simulate", *FOUR_SPOKE, "--tread-width", "0.2", "--mass", "5", "--omega", "-1"], capsys)
    assert _whole_word("--omega", err) and "> 0 rad/s" in err and "clockwise" in err and "+x" in err
    help_text = _help("--omega")
    assert "> 0" in help_text and "clockwise" in help_text and "+x" in help_text and "positive" not in help_text


# --- the contact rule's default


@pytest.mark.parametrize(
    "design, extra, expected",
    [
        ("superball", [], cli.SOLID_CONTACT_SMOOTHING),
        ("cylinder", [], cli.SOLID_CONTACT_SMOOTHING),
        ("superball", ["--contact-smoothing", "0"], 0.0),
        ("cylinder", ["--contact-smoothing", "1e-3"], 1e-3),
        ("four-spoke", [], 0.0),
        ("triangle", [], 0.0),
    ],
)
def test_contact_smoothing_default(design, extra, expected, calls, capsys):
    assert main(["simulate", *DESIGNS[design], *RUN, *extra]) == 0
    assert calls[-1][2].contact_smoothing == expected


def test_contact_smoothing_default_matches_the_superball_study():
    assert cli.SOLID_CONTACT_SMOOTHING == 1e-4
    text = _help("--contact-smoothing")
    assert "0 is the thesis' step rule" in text and "chatters" in text


# --- one name per quantity: the config's names, the old spellings still accepted


def _help(flag, command="simulate"):
    sub = build_parser()._subparsers._group_actions[0].choices[command]
    return next(a.help for a in sub._actions if flag in a.option_strings)


def test_old_flag_spellings_still_work(calls, capsys):
    base = ["simulate", *TRIANGLE, "--mass", "5", "--omega", "1"]
    assert main(base + ["--tread-width", "0.05", "--triangle-width", "0.02"]) == 0
    assert main(base + ["--width", "0.05", "--vertex-offset", "0.02"]) == 0
    (g_new, c_new, _), (g_old, c_old, _) = calls
    assert (c_new.width, c_new.mass, c_new.omega) == (c_old.width, c_old.mass, c_old.omega) == (0.05, 5.0, 1.0)
    assert g_new.parameters == g_old.parameters and g_new.parameters["width"] == 0.02


def test_old_spellings_are_hidden_from_the_help():
    for command in ("simulate", "animate"):
        sub = build_parser()._subparsers._group_actions[0].choices[command]
        text = sub.format_help()
        assert "--tread-width TREAD_WIDTH" in text and "--triangle-width TRIANGLE_WIDTH" in text
        assert not re.search(r"--width [A-Z]", text) and not re.search(r"--vertex-offset [A-Z]", text)
        assert "old name --width" in text and "old name --vertex-offset" in text


@pytest.mark.parametrize("flag, value", [("--width", "nan"), ("--tread-width", "nan")])
def test_errors_name_the_spelling_given(flag, value, capsys, no_run):
    err = _exit_2(["simulate", *FOUR_SPOKE, "--mass", "5", "--omega", "1", flag, value], capsys)
    assert _whole_word(flag, err)


@pytest.mark.parametrize(
    "flag, dimension",
    [
        ("--length", "length"),
        ("--radius", "radius"),
        ("--height", "height"),
        ("--chi", "chi"),
        ("--bend-angle-deg", "bend_angle"),
        ("--mass", "mass"),
        ("--omega", "omega"),
    ],
)
def test_help_uses_the_cube_long_names(flag, dimension):
    assert DIMENSIONS[dimension][3] in _help(flag)


# --- archives: verified before they open


@pytest.fixture
def archives(tmp_path):
    results = tmp_path / "results" / "study"
    results.mkdir(parents=True)
    cube = xr.Dataset({"v_avg": (("chi",), np.arange(2.0), {"units": "m s-1"})}, coords={"chi": [0.5, 1.0]})
    write_netcdf(cube, results / "cube.nc")
    (results / "table.csv").write_text("chi,v_avg\n0.5,0.0\n1.0,1.0\n")
    good = write_archive(tmp_path / "results", tmp_path / "out" / "good.tar.gz", {"gravity": 9.81})
    bad = tmp_path / "bad.tar.gz"
    with tarfile.open(good, "r:gz") as src, tarfile.open(bad, "w:gz") as dst:
        for info in src.getmembers():
            data = src.extractfile(info).read() if info.isfile() else None
            if info.name.endswith("table.csv"):
                data = data.replace(b"1.0,1.0", b"1.0,9.0")
            dst.addfile(info, io.BytesIO(data) if data is not None else None)
    return good, bad


def test_open_archive_refuses_a_tampered_archive(archives, capsys):
    good, bad = archives
    assert main(["open-archive", str(good)]) == 0
    captured = capsys.readouterr()
    assert "results/study/cube.nc" in captured.out and captured.err == ""
    assert main(["open-archive", str(bad)]) == 1
    captured = capsys.readouterr()
    assert captured.out == "" and "results/study/table.csv: sha256 mismatch" in captured.err
    assert "--no-verify" in captured.err


def test_open_archive_no_verify_warns(archives, capsys):
    _, bad = archives
    assert main(["open-archive", "--no-verify", str(bad)]) == 0
    captured = capsys.readouterr()
    assert "results/study/cube.nc" in captured.out
    assert "warning" in captured.err and "not verified" in captured.err and "--no-verify" in captured.err


# --- the API: type errors naming the argument, sweeps as Datasets


WHEEL = four_spoke(150 * math.pi / 180, 0.1)
CONDITIONS = Conditions(omega=1.0, mass=5.0, width=0.2)


@pytest.mark.parametrize(
    "call, pattern",
    [
        (lambda: simulate(WHEEL, dict(omega=1.0, mass=5.0, width=0.2)), r"^conditions = .*rftcore\.Conditions.*dict"),
        (lambda: simulate(None, CONDITIONS), r"^geometry = None: .*rftcore\.WheelGeometry.*NoneType"),
        (lambda: simulate("four-spoke", CONDITIONS), r"^geometry = 'four-spoke': .*WheelGeometry.*str"),
        (lambda: simulate(WHEEL, CONDITIONS, "thesis"), r"^solver = 'thesis': .*rftcore\.SolverSettings"),
        (lambda: simulate(WHEEL, CONDITIONS, {"rtol": 1e-4}), r"^solver = .*SolverSettings.*dict"),
        (lambda: sweep(None, CONDITIONS), r"^geometries = None: .*WheelGeometry"),
        (lambda: sweep([WHEEL, 3], CONDITIONS), r"^geometries\[1\] = 3: .*WheelGeometry.*int"),
        (lambda: sweep(WHEEL, dict(omega=1.0)), r"^conditions = .*Conditions\(\*\*mapping\)"),
        (lambda: sweep(WHEEL, [CONDITIONS, "x"]), r"^conditions\[1\] = 'x': .*rftcore\.Conditions"),
        (lambda: sweep(WHEEL, CONDITIONS, None), r"^solver = None: .*SolverSettings"),
    ],
)
def test_api_type_errors_name_the_argument(call, pattern):
    with pytest.raises(TypeError, match=pattern):
        call()


def test_field_attributes_are_stated_once():
    assert list(FIELD_ATTRS) == list(SWEEP_FIELDS)
    assert VARIABLES == FIELD_ATTRS, "api.cubes.VARIABLES should be api.simulation.FIELD_ATTRS"


def test_sweep_as_dataset():
    wheels = [WHEEL, superball(2.0, 0.1, n_segments=40)]
    solver = SolverSettings(duration=1.0, max_steps=20_000)
    ds = sweep(wheels, CONDITIONS, solver, as_dataset=True)
    plain = sweep(wheels, CONDITIONS, solver)
    assert isinstance(ds, xr.Dataset) and dict(ds.sizes) == {"point": 2}
    assert ds["point"].values.tolist() == [0, 1] and ds.attrs["averaging"] == "thesis"
    assert list(ds.data_vars) == list(SWEEP_FIELDS)
    for name in SWEEP_FIELDS:
        attrs = ds[name].attrs
        assert ds[name].dims == ("point",) and attrs["long_name"] == FIELD_ATTRS[name][1]
        np.testing.assert_array_equal(ds[name].values, plain[name])
        if name in ("status", "thesis_status"):
            assert "units" not in attrs and attrs["flag_meanings"] == flag_meanings()
            assert attrs["flag_values"].tolist() == list(range(len(Status)))
            assert ds[name].dtype == np.int64
        else:
            assert attrs["units"] == FIELD_ATTRS[name][0]
