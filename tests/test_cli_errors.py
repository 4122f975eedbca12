"""Bad command lines: every ``rft`` subcommand exits with code 2 and one message line naming the flag.

A table of bad flags for ``simulate`` (every design), ``animate``, ``forces``, ``slip-curve``, ``optimise``,
``verify-archive``,
``open-archive`` and the top-level parser; none repeats a case of ``test_cli.py``, ``test_animate.py`` or
``test_archive.py``.
A flag counts as named only as a whole word: ``--omega`` does not name ``--omega-deg-per-s``.
Nothing is simulated or written: every case fails while the flags are checked.
"""

from __future__ import annotations

import re

import pytest

from rftcore.cli import build_parser, main

FOUR_SPOKE = [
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
    "--omega",
    "0.4",
]
FOUR_SPOKE_RAD = ["simulate", "four-spoke", "--length", "0.1", "--width", "0.2", "--mass", "50"]
SUPERBALL = ["simulate", "superball", "--chi", "2", "--radius", "0.1", "--width", "0.15", "--mass", "5", "--omega", "1"]
CYLINDER = ["simulate", "cylinder", "--radius", "0.1", "--width", "0.15", "--mass", "5", "--omega", "1"]
TRIANGLE = [
    "simulate",
    "triangle",
    "--height",
    "0.3",
    "--vertex-depth",
    "0.1",
    "--width",
    "0.05",
    "--mass",
    "5",
    "--omega",
    "1",
]
ANIMATE = [
    "animate",
    "superball",
    "--chi",
    "1",
    "--radius",
    "0.1",
    "--width",
    "0.05",
    "--mass",
    "2",
    "--omega",
    "1",
    "--segments",
    "40",
    "--duration",
    "0.6",
]
FORCES = ["forces", "cylinder", "--radius", "0.13", "--width", "0.16", "--sinkage", "0.01", "--omega", "1"]
SLIP_CURVE = ["slip-curve", "cylinder", "--radius", "0.13", "--width", "0.16", "--mass", "13"]
OPTIMISE = ["optimise", "four-spoke", "--tread-width", "0.01", "--mass", "68", "--omega", "5"]
SWEEP = ["sweep", "cylinder", "--radius", "0.1", "--tread-width", "0.05", "--output", "cube.nc"]

CASES = [
    # simulate, four-spoke: design, conditions, solver
    ("simulate", FOUR_SPOKE + ["--length", "0"], "--length"),
    ("simulate", FOUR_SPOKE + ["--length", "inf"], "--length"),
    ("simulate", FOUR_SPOKE + ["--length", "abc"], "--length"),
    ("simulate", FOUR_SPOKE + ["--bend-angle-deg", "0"], "--bend-angle-deg"),
    ("simulate", FOUR_SPOKE + ["--bend-angle-deg", "360"], "--bend-angle-deg"),
    ("simulate", FOUR_SPOKE + ["--bend-angle", "2.6"], "--bend-angle"),  # both angle forms
    ("simulate", FOUR_SPOKE_RAD + ["--bend-angle", "7", "--omega", "1"], "--bend-angle"),
    ("simulate", FOUR_SPOKE + ["--omega-deg-per-s", "25"], "--omega-deg-per-s"),  # both rate forms
    ("simulate", FOUR_SPOKE + ["--omega", "0"], "--omega"),
    ("simulate", FOUR_SPOKE_RAD + ["--bend-angle-deg", "150", "--omega-deg-per-s", "0"], "--omega-deg-per-s"),
    ("simulate", FOUR_SPOKE + ["--mass", "0"], "--mass"),
    ("simulate", FOUR_SPOKE + ["--mass", "inf"], "--mass"),
    ("simulate", FOUR_SPOKE + ["--width", "nan"], "--width"),
    ("simulate", FOUR_SPOKE + ["--gravity", "0"], "--gravity"),
    ("simulate", FOUR_SPOKE + ["--drawbar", "nan"], "--drawbar"),
    ("simulate", FOUR_SPOKE + ["--drawbar", "inf"], "--drawbar"),
    ("simulate", FOUR_SPOKE + ["--spring-mass", "-1"], "--spring-mass"),
    ("simulate", FOUR_SPOKE + ["--spring-mass", "500"], "--spring-mass"),
    ("simulate", FOUR_SPOKE + ["--initial-height", "nan"], "--initial-height"),
    ("simulate", FOUR_SPOKE + ["--zeta-hat", "0"], "--zeta-hat"),
    ("simulate", FOUR_SPOKE + ["--duration", "-1"], "--duration"),
    ("simulate", FOUR_SPOKE + ["--duration", "nan"], "--duration"),
    ("simulate", FOUR_SPOKE + ["--rtol", "0"], "--rtol"),
    ("simulate", FOUR_SPOKE + ["--atol", "0"], "--atol"),
    ("simulate", FOUR_SPOKE + ["--max-step", "0"], "--max-step"),
    ("simulate", FOUR_SPOKE + ["--periods", "0"], "--periods"),
    ("simulate", FOUR_SPOKE + ["--periods", "1.5"], "--periods"),
    ("simulate", FOUR_SPOKE + ["--steady-rtol", "1"], "--steady-rtol"),
    ("simulate", FOUR_SPOKE + ["--contact-smoothing", "-1"], "--contact-smoothing"),
    ("simulate", FOUR_SPOKE + ["--direction-smoothing", "-1e-3"], "--direction-smoothing"),
    ("simulate", FOUR_SPOKE + ["--max-steps", "0"], "--max-steps"),
    ("simulate", FOUR_SPOKE + ["--max-steps", "2e6"], "--max-steps"),
    ("simulate", FOUR_SPOKE + ["--sink-limit", "0"], "--sink-limit"),
    ("simulate", FOUR_SPOKE + ["--segments", "0"], "--segments"),
    ("simulate", FOUR_SPOKE + ["--crossings", "0,3"], "--crossings"),
    ("simulate", FOUR_SPOKE + ["--crossings", "3,6,9"], "--crossings"),
    ("simulate", FOUR_SPOKE + ["--averaging"], "--averaging"),
    ("simulate", FOUR_SPOKE + ["--trajectory"], "--trajectory"),
    ("simulate", FOUR_SPOKE + ["--json=1"], "--json"),
    ("simulate", FOUR_SPOKE + ["--frobnicate"], "--frobnicate"),
    (
        "simulate",
        ["simulate", "four-spoke", "--bend-angle-deg", "150", "--width", "0.2", "--mass", "5", "--omega", "1"],
        "--length",
    ),
    (
        "simulate",
        ["simulate", "four-spoke", "--length", "0.1", "--width", "0.2", "--mass", "5", "--omega", "1"],
        "--bend-angle-deg",
    ),
    ("simulate", ["simulate", "cylinder", "--radius", "0.1", "--width", "0.1", "--omega", "1"], "--mass"),
    ("simulate", ["simulate", "cylinder", "--radius", "0.1", "--width", "0.1", "--mass", "1"], "--omega"),
    ("simulate", ["simulate"], "design"),
    # output paths, checked before anything is simulated
    ("simulate", FOUR_SPOKE + ["--trajectory", "/nonexistent/dir/t.nc"], "--trajectory"),
    ("simulate", FOUR_SPOKE + ["--trajectory", "t.csv"], "--trajectory"),
    ("simulate", FOUR_SPOKE + ["--trajectory", "."], "--trajectory"),
    # the rate and the *-deg flags, in the unit given
    ("simulate", FOUR_SPOKE + ["--omega", "-1"], "--omega"),
    ("simulate", FOUR_SPOKE_RAD + ["--bend-angle-deg", "150", "--omega-deg-per-s", "-25"], "--omega-deg-per-s"),
    # the config's names and their old spellings: the error names the one given
    ("simulate", FOUR_SPOKE + ["--tread-width", "0"], "--tread-width"),
    ("simulate", TRIANGLE + ["--triangle-width", "inf"], "--triangle-width"),
    # flags that do not apply to the design
    ("simulate", SUPERBALL + ["--bend-angle-deg", "150"], "--bend-angle-deg"),
    ("simulate", CYLINDER + ["--chi", "2"], "--chi"),
    ("simulate", FOUR_SPOKE + ["--radius", "0.1"], "--radius"),
    ("simulate", TRIANGLE + ["--length", "0.1"], "--length"),
    ("simulate", SUPERBALL + ["--vertex-offset", "0.05"], "--vertex-offset"),
    ("simulate", SUPERBALL + ["--triangle-width", "0.05"], "--triangle-width"),
    ("simulate", FOUR_SPOKE + ["--contact-smoothing", "1e-4"], "--contact-smoothing"),
    # simulate, the other designs
    ("simulate", SUPERBALL + ["--radius", "0"], "--radius"),
    ("simulate", SUPERBALL + ["--chi", "nan"], "--chi"),
    ("simulate", SUPERBALL + ["--chi", "inf"], "--chi"),
    ("simulate", SUPERBALL + ["--segments", "6"], "--segments"),
    ("simulate", SUPERBALL + ["--contact-smoothing", "nan"], "--contact-smoothing"),
    ("simulate", CYLINDER + ["--radius", "-1"], "--radius"),
    ("simulate", CYLINDER + ["--segments", "2"], "--segments"),
    ("simulate", ["simulate", "cylinder", "--width", "0.1", "--mass", "1", "--omega", "1"], "--radius"),
    ("simulate", TRIANGLE + ["--vertex-depth", "0.5"], "--vertex-depth"),  # deeper than the height
    ("simulate", TRIANGLE + ["--height", "0"], "--height"),
    ("simulate", TRIANGLE + ["--segments", "0"], "--segments"),
    ("simulate", TRIANGLE + ["--vertex-offset", "nan"], "--vertex-offset"),
    (
        "simulate",
        ["simulate", "triangle", "--vertex-depth", "0.1", "--width", "0.05", "--mass", "5", "--omega", "1"],
        "--height",
    ),
    (
        "simulate",
        ["simulate", "triangle", "--height", "0.3", "--width", "0.05", "--mass", "5", "--omega", "1"],
        "--vertex-depth",
    ),
    # animate: its own options, then the shared ones (checked before any simulation)
    ("animate", ANIMATE + ["--dpi", "1000"], "--dpi"),
    ("animate", ANIMATE + ["--dpi", "nan"], "--dpi"),
    ("animate", ANIMATE + ["--stride", "-1"], "--stride"),
    ("animate", ANIMATE + ["--stride", "1.5"], "--stride"),
    ("animate", ANIMATE + ["--frames", "0"], "--frames"),
    ("animate", ANIMATE + ["--frames", "100000000"], "--frames"),
    ("animate", ANIMATE + ["--fps", "-1"], "--fps"),
    ("animate", ANIMATE + ["--fps", "inf"], "--fps"),
    ("animate", ANIMATE + ["--quiet=1"], "--quiet"),
    ("animate", ANIMATE + ["--chi", "0"], "--chi"),
    ("animate", ANIMATE + ["--omega", "0"], "--omega"),
    ("animate", ANIMATE + ["--rtol", "0"], "--rtol"),
    ("animate", ANIMATE + ["--max-steps", "x"], "--max-steps"),
    ("animate", ANIMATE + ["--gif"], "--gif"),
    ("animate", ["animate"], "--output"),
    ("animate", ANIMATE + ["--output", "/nonexistent/dir/ball.gif"], "--output"),
    ("animate", ANIMATE + ["--output", "ball.png"], "--output"),
    ("animate", ANIMATE + ["--length", "0.1"], "--length"),
    # forces, slip-curve (issue 16)
    ("forces", FORCES + ["--slip", "0.2", "--sinkage", "nan"], "--sinkage"),
    ("forces", FORCES + ["--slip", "0.2", "--width", "-0.1"], "--width"),
    ("forces", FORCES + ["--slip", "0.2", "--tread-width", "0"], "--tread-width"),
    ("forces", FORCES + ["--vx", "nan"], "--vx"),
    ("forces", FORCES + ["--slip", "inf"], "--slip"),
    ("forces", FORCES + ["--slip", "0.2", "--omega", "0"], "--slip"),
    ("forces", FORCES + ["--vx", "0.1", "--omega", "-1"], "--omega"),
    ("forces", FORCES + ["--vx", "0.1", "--vz", "nan"], "--vz"),
    ("forces", FORCES + ["--vx", "0.1", "--phase-deg", "inf"], "--phase-deg"),
    ("forces", FORCES + ["--vx", "0.1", "--phase-average", "0"], "--phase-average"),
    ("forces", FORCES + ["--vx", "0.1", "--gravity", "0"], "--gravity"),
    ("forces", FORCES + ["--vx", "0.1", "--zeta-hat", "-1"], "--zeta-hat"),
    ("forces", FORCES + ["--vx", "0.1", "--segments", "10"], "--segments"),
    ("forces", FORCES + ["--vx", "0.1", "--chi", "2"], "--chi"),
    ("forces", ["forces", "wheel", "--width", "0.1", "--sinkage", "0", "--vx", "0", "--omega", "1"], "design"),
    ("slip-curve", SLIP_CURVE + ["--slips", "0:0.9:0"], "--slips"),
    ("slip-curve", SLIP_CURVE + ["--slips", "0:nan:0.1"], "--slips"),
    ("slip-curve", SLIP_CURVE + ["--slips", "0.9:0:0.1"], "--slips"),
    ("slip-curve", SLIP_CURVE + ["--slips", "0:1"], "--slips"),
    ("slip-curve", SLIP_CURVE + ["--slips", "0,x,0.2"], "--slips"),
    ("slip-curve", SLIP_CURVE + ["--slips", "0,inf"], "--slips"),
    ("slip-curve", SLIP_CURVE + ["--slips", "0:0.9:0.1", "--mass", "nan"], "--mass"),
    ("slip-curve", SLIP_CURVE + ["--slips", "0:0.9:0.1", "--width", "-1"], "--width"),
    ("slip-curve", SLIP_CURVE + ["--slips", "0:0.9:0.1", "--omega", "0"], "--omega"),
    ("slip-curve", SLIP_CURVE + ["--slips", "0:0.9:0.1", "--spring-mass", "20"], "--spring-mass"),
    ("slip-curve", SLIP_CURVE + ["--slips", "0:0.9:0.1", "--csv", "out.txt"], "--csv"),
    # a size typed in mm (lengths are metres; at most model.validation.MAX_WHEEL_SIZE)
    ("slip-curve", ["slip-curve", "cylinder", "--radius", "130", "--width", "0.16", "--mass", "13"], "--radius"),
    ("slip-curve", ["slip-curve", "cylinder", "--radius", "0.13", "--width", "160", "--mass", "13"], "--width"),
    (
        "forces",
        ["forces", "four-spoke", "--bend-angle-deg", "150", "--length", "66", *FORCES[4:], "--vx", "0"],
        "--length",
    ),
    ("slip-curve", SLIP_CURVE + ["--slips", "0:0.9:0.1", "--csv", "a.csv", "--json"], "--json"),
    # archives
    ("verify-archive", ["verify-archive", "a.tar.gz", "b.tar.gz"], "b.tar.gz"),
    ("verify-archive", ["verify-archive", "--fast", "a.tar.gz"], "--fast"),
    ("open-archive", ["open-archive"], "FILE"),
    ("open-archive", ["open-archive", "a.tar.gz", "b.tar.gz"], "b.tar.gz"),
    ("open-archive", ["open-archive", "--list", "a.tar.gz"], "--list"),
    ("open-archive", ["open-archive", "--no-verify"], "FILE"),
    # optimise (issue 20)
    ("optimise", OPTIMISE + ["--bounds", "bend_angle_deg=45:315", "--omega", "0"], "--omega"),
    ("optimise", OPTIMISE + ["--bounds", "bend_angle_deg=45:315", "--mass", "-1"], "--mass"),
    ("optimise", OPTIMISE + ["--bounds", "radius=0.1:0.2"], "--bounds"),
    ("optimise", OPTIMISE + ["--bounds", "length=0.5:0.1"], "--bounds"),
    ("optimise", OPTIMISE + ["--bounds", "length=a:b"], "--bounds"),
    ("optimise", OPTIMISE + ["--bounds", "length=0.1:0.5", "--budget", "1"], "--budget"),
    ("optimise", OPTIMISE + ["--bounds", "length=0.1:0.5", "--budget", "5"], "--budget"),
    ("optimise", OPTIMISE + ["--bounds", "length=0.1:0.5", "--pareto", "v"], "--pareto"),
    ("optimise", OPTIMISE + ["--bounds", "length=0.1:0.5", "--slip-bounds", "0.5:0.1"], "--slip-bounds"),
    ("optimise", OPTIMISE + ["--bounds", "length=0.1:0.5", "--objective", "speed"], "--objective"),
    ("optimise", OPTIMISE[:1] + ["cylinder", "--radius", "0.1", *OPTIMISE[2:], "--bounds", "radius=0.1:0.2"], "design"),
    # sweep: the grids are checked value by value before anything runs
    ("sweep", SWEEP + ["--mass", "2,-1", "--omega", "1"], "--mass"),
    ("sweep", SWEEP + ["--mass", "2", "--omega", "1:3:0"], "--omega"),
    ("sweep", SWEEP + ["--mass", "2", "--omega", "1,0"], "--omega"),
    ("sweep", SWEEP + ["--mass", "2", "--omega-deg-per-s", "30,-30"], "--omega-deg-per-s"),
    ("sweep", SWEEP + ["--mass", "2", "--omega", "1", "--gravity", "9.81,nan"], "--gravity"),
    ("sweep", SWEEP + ["--mass", "2", "--omega", "1", "--drawbar", "a,b"], "--drawbar"),
    ("sweep", SWEEP + ["--mass", "2", "--omega", "1", "--threads", "0"], "--threads"),
    ("sweep", SWEEP[:-1] + ["cube.txt", "--mass", "2", "--omega", "1"], "--output"),
    ("sweep", SWEEP + ["--mass", "2", "--omega", "1", "--chi", "2"], "--chi"),
    # the top-level parser (no arguments at all prints the whole help: tests/test_cli_interface.py)
    ("rft", ["simulat"], "simulat"),
]


def _fields(case):
    return case.values if hasattr(case, "values") else case


def _id(case):
    sub, argv, named = _fields(case)
    return f"{sub}:{named}:{' '.join(argv[-2:]) if argv else '-'}"


def test_every_subcommand_has_cases():
    parser = build_parser()
    commands = set(parser._subparsers._group_actions[0].choices)
    expected = {"simulate", "animate", "forces", "slip-curve", "optimise", "sweep", "verify-archive", "open-archive"}
    assert commands == expected, "new subcommand: add its bad flags"
    assert {_fields(c)[0] for c in CASES} == commands | {"rft"}
    assert len(CASES) >= 60


@pytest.mark.parametrize("sub, argv, named", CASES, ids=[_id(c) for c in CASES])
def test_bad_flag_exits_2_naming_it(sub, argv, named, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    if sub == "animate" and "--output" not in argv[1:] and argv != ["animate"]:
        argv = argv + ["--output", str(tmp_path / "ball.gif")]
    with pytest.raises(SystemExit) as exc:
        main(argv)
    assert exc.value.code == 2
    captured = capsys.readouterr()
    err = captured.err.strip()
    assert len(err.splitlines()) == 1 and captured.out == "", err
    assert err.startswith("rft") and "error:" in err
    assert re.search(rf"(?<![\w-]){re.escape(named)}(?![\w-])", err), err
    assert not list(tmp_path.iterdir())  # nothing simulated, nothing written
