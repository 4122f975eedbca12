"""Config fuzzing: invalid configurations made by a hand-written generator, each rejected with its key and rule.

Every case starts from ``config/config.yaml`` as written, changes one value
(or adds a key, or drops one from a ``{start, stop, step}`` grid) and must be
rejected by :func:`rftcore.config.validate_config` with one message line that
names the key path and the allowed range or rule.  A handful go through
Snakemake to show the rejection comes before any job (no ``results/``).
The per-category counts are printed as a table (``pytest -s`` shows it) and
quoted in ``docs/reliability.md``.
"""

from __future__ import annotations

import collections
import copy
import math
from pathlib import Path

import pytest
from workflow_runs import snakemake, workdir

from rftcore.config import ConfigError, load_yaml, validate_config

ROOT = Path(__file__).resolve().parents[1]
SCHEMA = ROOT / "workflow/schemas/config.schema.yaml"
NAN, INF = math.nan, math.inf
FOUR_SPOKE_SECTIONS = ("four_spoke", "length_study", "mass_study")


class Case(collections.namedtuple("Case", "category path value key rule")):
    """Set ``path`` (a tuple of keys) to ``value``; the message must name ``key`` and ``rule`` on one line."""

    @property
    def id(self) -> str:
        return f"{self.category}:{'.'.join(map(str, self.path))}={self.value!r}"


def grid(start, stop, step):
    return {"start": start, "stop": stop, "step": step}


def wrong_types():
    yield ("gravity",), "9.81", "gravity = '9.81'", "must be a number"
    yield ("solver", "rtol"), "1e-4", "solver.rtol = '1e-4'", "must be a number"  # YAML 1.1 reads 1e-4 as a string
    yield ("solver", "exact_turns"), [8], "solver.exact_turns = [8]", "must be a number"
    yield ("chunk_size",), 2.5, "chunk_size = 2.5", "must be an integer"
    yield ("chunk_size",), 5.0, "chunk_size = 5.0", "must be an integer"
    yield ("chunk_size",), "1000", "chunk_size = '1000'", "must be an integer"
    yield ("threads_per_job",), True, "threads_per_job = True", "must be an integer"
    yield ("solver", "max_steps"), 2e6, "solver.max_steps = 2000000.0", "must be an integer"
    yield ("solver", "periods"), 4.0, "solver.periods = 4.0", "must be an integer"
    yield ("solver", "crossings"), [3.0, 6.0], "solver.crossings[0] = 3.0", "must be an integer"
    yield ("solver", "crossings"), "3,6", "solver.crossings = '3,6'", "must be a list"
    yield ("solver", "averaging"), 1, "solver.averaging = 1", "must be a string"
    yield ("four_spoke", "omega"), 5.0, "four_spoke.omega = 5.0", "must be a list or a mapping {start, stop, step}"
    yield ("four_spoke", "omega"), "3:0.2:7.5", "four_spoke.omega = '3:0.2:7.5'", "must be a list or a mapping"
    yield ("four_spoke", "length"), "0.25", "four_spoke.length = '0.25'", "must be a number or a list or a mapping"
    yield ("four_spoke", "mass"), None, "four_spoke.mass = None", "must be a number"
    yield ("four_spoke", "segments_per_bar"), 45.5, "four_spoke.segments_per_bar = 45.5", "must be an integer"
    yield ("superball", "n_segments"), "200", "superball.n_segments = '200'", "must be an integer"
    yield ("stress_maps", "beta_deg"), [-90, "0", 90], "stress_maps.beta_deg[1] = '0'", "must be a number"
    yield ("experiments", "fit_zeta"), "yes", "experiments.fit_zeta = 'yes'", "must be true/false"
    yield ("experiments", "fit_zeta"), 1, "experiments.fit_zeta = 1", "must be true/false"
    yield ("medium",), 1, "medium = 1", "must be a string"
    yield ("solver",), None, "solver = None", "must be a mapping of keys"
    yield ("four_spoke",), [], "four_spoke = []", "must be a mapping of keys"


def nonpositive_quantities():
    yield ("four_spoke", "mass"), 0, "four_spoke.mass = 0", "(0, inf)"
    yield ("four_spoke", "mass"), -68.0, "four_spoke.mass = -68.0", "(0, inf)"
    yield ("four_spoke", "length"), 0.0, "four_spoke.length = 0.0", "(0, inf)"
    yield ("four_spoke", "length"), -0.25, "four_spoke.length = -0.25", "(0, inf)"
    yield ("length_study", "length"), [0.25, -0.35], "length_study.length[1] = -0.35", "(0, inf)"
    yield ("length_study", "length"), grid(0.0, 1.0, 0.25), "length_study.length.start = 0.0", "(0, inf)"
    yield ("mass_study", "mass"), [0.0, 100.0], "mass_study.mass[0] = 0.0", "(0, inf)"
    yield ("mass_study", "mass"), grid(-10, 100, 10), "mass_study.mass.start = -10", "(0, inf)"
    yield ("superball", "radius"), 0, "superball.radius = 0", "(0, inf)"
    yield ("superball", "mass"), -1.0, "superball.mass = -1.0", "(0, inf)"
    yield ("four_spoke", "tread_width"), 0.0, "four_spoke.tread_width = 0.0", "(0, inf)"
    yield ("superball", "tread_width"), -0.01, "superball.tread_width = -0.01", "(0, inf)"
    yield ("triangle_pulled", "height"), 0.0, "triangle_pulled.height = 0.0", "(0, inf)"
    yield ("triangle_pulled", "width"), -0.1, "triangle_pulled.width = -0.1", "(0, inf)"
    yield ("triangle_wheel", "height"), -1.0, "triangle_wheel.height = -1.0", "(0, inf)"
    yield ("triangle_wheel", "mass"), [68.0, 0.0], "triangle_wheel.mass[1] = 0.0", "(0, inf)"
    yield ("gravity",), 0, "gravity = 0", "(0, 1000]"
    yield ("gravity",), -9.81, "gravity = -9.81", "(0, 1000]"
    yield ("four_spoke", "omega"), [0.0, 3.0], "four_spoke.omega[0] = 0.0", "(0, inf)"
    yield ("superball", "omega"), grid(-1.0, 7.5, 0.5), "superball.omega.start = -1.0", "(0, inf)"
    yield ("four_spoke", "omega"), grid(3.0, 7.5, 0.0), "four_spoke.omega.step = 0.0", "(0, inf)"
    yield ("four_spoke", "omega"), grid(7.5, 3.0, -0.2), "four_spoke.omega.step = -0.2", "(0, inf)"


def angles_out_of_range():
    yield ("four_spoke", "bend_angle_deg"), [0, 90], "four_spoke.bend_angle_deg[0] = 0", "(0, 360)"
    yield ("four_spoke", "bend_angle_deg"), [90, 360], "four_spoke.bend_angle_deg[1] = 360", "(0, 360)"
    yield ("four_spoke", "bend_angle_deg"), [-45], "four_spoke.bend_angle_deg[0] = -45", "(0, 360)"
    yield ("four_spoke", "bend_angle_deg"), grid(-10, 90, 5), "four_spoke.bend_angle_deg.start = -10", "(0, 360)"
    yield ("length_study", "bend_angle_deg"), grid(45, 400, 5), "length_study.bend_angle_deg.stop = 400", "(0, 360)"
    yield ("mass_study", "bend_angle_deg"), [90, 720], "mass_study.bend_angle_deg[1] = 720", "(0, 360)"
    yield ("four_spoke", "validity_deg"), [-10, 270], "four_spoke.validity_deg[0] = -10", "[0, 360]"
    yield ("length_study", "validity_deg"), [90, 400], "length_study.validity_deg[1] = 400", "[0, 360]"
    yield ("mass_study", "validity_deg"), [270, 90], "mass_study.validity_deg = [270, 90]", "low < high"
    yield ("four_spoke", "validity_deg"), [90], "four_spoke.validity_deg = [90]", "at least 2 item(s)"
    yield ("stress_maps", "beta_deg"), [-100, 0], "stress_maps.beta_deg[0] = -100", "[-90, 90]"
    yield ("stress_maps", "beta_deg"), grid(-90, 120, 2), "stress_maps.beta_deg.stop = 120", "[-90, 90]"
    yield ("stress_maps", "gamma_deg"), [0, 95], "stress_maps.gamma_deg[1] = 95", "[-90, 90]"
    yield ("stress_maps", "gamma_extended_deg"), [-90, 300], "stress_maps.gamma_extended_deg[1] = 300", "[-90, 270]"
    yield (
        ("stress_maps", "gamma_extended_deg"),
        grid(-180, 270, 2),
        "stress_maps.gamma_extended_deg.start = -180",
        "[-90, 270]",
    )


def non_finite():
    yield ("gravity",), NAN, "gravity = nan", "(0, 1000]"
    yield ("gravity",), INF, "gravity = inf", "(0, 1000]"
    yield ("four_spoke", "mass"), NAN, "four_spoke.mass = nan", "(0, inf)"
    yield ("four_spoke", "mass"), INF, "four_spoke.mass = inf", "must be a finite number"
    yield ("four_spoke", "drawbar"), NAN, "four_spoke.drawbar = nan", "must be a finite number"
    yield ("mass_study", "drawbar"), -INF, "mass_study.drawbar = -inf", "must be a finite number"
    yield ("superball", "drawbar"), INF, "superball.drawbar = inf", "must be a finite number"
    yield ("four_spoke", "omega"), [3.0, NAN], "four_spoke.omega[1] = nan", "(0, inf)"
    yield ("four_spoke", "omega"), grid(3.0, INF, 0.2), "four_spoke.omega.stop = inf", "must be a finite number"
    yield ("four_spoke", "omega"), grid(3.0, 7.5, NAN), "four_spoke.omega.step = nan", "(0, inf)"
    yield ("solver", "rtol"), NAN, "solver.rtol = nan", "(0, 1)"
    yield ("solver", "exact_turns"), INF, "solver.exact_turns = inf", "(0, 1000]"
    yield ("superball", "contact_smoothing"), NAN, "superball.contact_smoothing = nan", "[0, 10]"
    yield ("triangle_wheel", "width"), NAN, "triangle_wheel.width = nan", "[-100, 100]"
    yield ("length_study", "length"), [0.25, INF], "length_study.length[1] = inf", "must be a finite number"
    yield ("stress_maps", "beta_deg"), [-90, NAN, 90], "stress_maps.beta_deg[1] = nan", "[-90, 90]"
    yield ("animations", "dpi"), NAN, "animations.dpi = nan", "must be a finite number in [20, 600]"


def empty_or_unsorted_grids():
    yield ("four_spoke", "omega"), [], "four_spoke.omega = []", "at least 1 item(s)"
    yield ("four_spoke", "bend_angle_deg"), [], "four_spoke.bend_angle_deg = []", "at least 1 item(s)"
    yield ("superball", "chi"), [], "superball.chi = []", "at least 1 item(s)"
    yield ("stress_maps", "beta_deg"), [0], "stress_maps.beta_deg = [0]", "at least 2 item(s)"
    yield ("four_spoke", "omega"), grid(7.5, 3.0, 0.2), "four_spoke.omega = {'start': 7.5", "stop must be >= start"
    yield ("superball", "chi"), grid(3.0, 0.3, 0.1), "superball.chi = {'start': 3.0", "stop must be >= start"
    yield ("four_spoke", "omega"), [6.0, 4.0], "four_spoke.omega = [6.0, 4.0]", "strictly increasing"
    yield ("four_spoke", "omega"), [4.0, 4.0], "four_spoke.omega = [4.0, 4.0]", "strictly increasing"
    yield (
        ("four_spoke", "bend_angle_deg"),
        [200, 150, 250],
        "four_spoke.bend_angle_deg = [200, 150, 250]",
        "strictly increasing",
    )
    yield ("mass_study", "mass"), [100.0, 68.0], "mass_study.mass = [100.0, 68.0]", "strictly increasing"
    yield ("length_study", "length"), [0.5, 0.25], "length_study.length = [0.5, 0.25]", "strictly increasing"
    yield ("superball", "chi"), [2.0, 1.0], "superball.chi = [2.0, 1.0]", "strictly increasing"
    yield ("superball", "radius"), [0.25, 0.2], "superball.radius = [0.25, 0.2]", "strictly increasing"
    yield (
        ("triangle_wheel", "vertex_depth_fraction"),
        [0.6, 0.3],
        "triangle_wheel.vertex_depth_fraction = [0.6, 0.3]",
        "strictly increasing",
    )
    yield ("triangle_wheel", "height"), [1.0, 0.5], "triangle_wheel.height = [1.0, 0.5]", "strictly increasing"
    yield ("stress_maps", "gamma_deg"), [90, -90], "stress_maps.gamma_deg = [90, -90]", "strictly increasing"


def oversized_grids():
    # a tiny step would make the workflow allocate billions of values while parsing the Snakefile
    yield ("four_spoke", "omega"), grid(3.0, 7.5, 1e-9), "four_spoke.omega = {'start': 3.0", "at most 1000000 values"
    yield (
        ("stress_maps", "beta_deg"),
        grid(-90, 90, 1e-6),
        "stress_maps.beta_deg = {'start': -90",
        "at most 1000000 values",
    )
    yield (
        ("length_study", "bend_angle_deg"),
        grid(45, 315, 0.001),
        "length_study: ",
        "at most 10000000 points",
    )  # 270001 x 23 x 6 points


def chi_not_positive():
    yield ("superball", "chi"), [0.0, 1.0], "superball.chi[0] = 0.0", "(0, inf)"
    yield ("superball", "chi"), [-1.0], "superball.chi[0] = -1.0", "(0, inf)"
    yield ("superball", "chi"), [0.5, -0.0], "superball.chi[1] = -0.0", "(0, inf)"
    yield ("superball", "chi"), grid(0, 3, 0.1), "superball.chi.start = 0", "(0, inf)"
    yield ("superball", "chi"), grid(-0.5, 3.0, 0.1), "superball.chi.start = -0.5", "(0, inf)"
    yield ("superball", "chi"), grid(0.3, 0.0, 0.1), "superball.chi.stop = 0.0", "(0, inf)"


def bad_tolerances():
    for key in ("rtol", "atol", "steady_rtol", "transient_flag"):
        yield ("solver", key), 0.0, f"solver.{key} = 0.0", "(0, 1)"
        yield ("solver", key), 1.0, f"solver.{key} = 1.0", "(0, 1)"
    yield ("solver", "rtol"), -1e-4, "solver.rtol = -0.0001", "(0, 1)"
    yield ("solver", "atol"), 1.5, "solver.atol = 1.5", "(0, 1)"
    for section in FOUR_SPOKE_SECTIONS:
        yield (section, "tangency_threshold"), 0, f"{section}.tangency_threshold = 0", "(0, 1)"
    yield ("four_spoke", "tangency_threshold"), 1.2, "four_spoke.tangency_threshold = 1.2", "(0, 1)"


def other_ranges():
    yield ("solver", "crossings"), [0, 6], "solver.crossings[0] = 0", "[1, 1000]"
    yield ("solver", "crossings"), [6, 3], "solver.crossings = [6, 3]", "U < V"
    yield ("solver", "crossings"), [3, 6, 9], "solver.crossings = [3, 6, 9]", "at most 2 item(s)"
    yield ("solver", "periods"), 0, "solver.periods = 0", "[1, 1000]"
    yield ("solver", "exact_turns"), 0, "solver.exact_turns = 0", "(0, 1000]"
    yield ("solver", "max_steps"), 0, "solver.max_steps = 0", "[1, 1000000000]"
    yield ("chunk_size",), 0, "chunk_size = 0", "[1, 1000000]"
    yield ("threads_per_job",), 0, "threads_per_job = 0", "[1, 256]"
    yield ("superball", "n_segments"), 202, "superball.n_segments = 202", "multiple of 4"
    yield ("superball", "n_segments"), 4, "superball.n_segments = 4", "[8, 100000]"
    yield ("four_spoke", "segments_per_bar"), 0, "four_spoke.segments_per_bar = 0", "[1, 10000]"
    yield ("superball", "contact_smoothing"), -1e-4, "superball.contact_smoothing = -0.0001", "[0, 10]"
    yield (
        ("triangle_wheel", "vertex_depth_fraction"),
        [0.0, 0.5],
        "triangle_wheel.vertex_depth_fraction[0] = 0.0",
        "(0, 1)",
    )
    yield (
        ("triangle_wheel", "vertex_depth_fraction"),
        grid(0.05, 1.0, 0.05),
        "triangle_wheel.vertex_depth_fraction.stop = 1.0",
        "(0, 1)",
    )
    yield ("experiments", "n_drawbar"), 1, "experiments.n_drawbar = 1", "[2, 1000]"
    yield ("animations", "frames"), 1, "animations.frames = 1", "[2, 2000]"
    yield ("animations", "frames"), 80.0, "animations.frames = 80.0", "must be an integer"
    yield ("animations", "fps"), 0, "animations.fps = 0", "(0, 100]"
    yield ("medium",), "mars", "medium = 'mars'", "must match '^(generic|quikrete_ms|mars_mms"
    yield ("solver", "averaging"), "mean", "solver.averaging = 'mean'", "must be one of ['thesis', 'exact']"


def unknown_keys():
    yield ("chunksize",), 10, "chunksize: unknown key (did you mean 'chunk_size'?)", "allowed keys: "
    yield ("solver", "tolerance"), 1e-4, "solver.tolerance: unknown key", "allowed keys: atol, averaging"
    yield ("solver", "rtoll"), 1e-4, "solver.rtoll: unknown key (did you mean 'rtol'?)", "allowed keys"
    yield ("four_spoke", "omga"), [3.0], "four_spoke.omga: unknown key (did you mean 'omega'?)", "allowed keys"
    yield ("superball", "bend_angle_deg"), [90], "superball.bend_angle_deg: unknown key", "allowed keys: chi"
    yield ("stress_maps", "alpha_deg"), [0, 1], "stress_maps.alpha_deg: unknown key", "allowed keys: beta_deg"
    yield (
        ("experiments", "fit_zetas"),
        True,
        "experiments.fit_zetas: unknown key (did you mean 'fit_zeta'?)",
        "allowed keys",
    )
    yield ("triangle_pulled", "depths"), 9, "triangle_pulled.depths: unknown key", "allowed keys: height"
    yield (
        ("four_spoke", "omega"),
        {"start": 3.0, "stop": 7.5, "step": 0.2, "num": 23},
        "four_spoke.omega.num: unknown key",
        "allowed keys: start, step, stop",
    )
    yield ("mass_study", "Mass"), [68.0], "mass_study.Mass: unknown key (did you mean 'mass'?)", "allowed keys"


def misspelt_studies():
    for wrong, right in (
        ("superbal", "superball"),
        ("four_spokes", "four_spoke"),
        ("fourspoke", "four_spoke"),
        ("lenght_study", "length_study"),
        ("mass-study", "mass_study"),
        ("triangle_whel", "triangle_wheel"),
        ("Superball", "superball"),
        ("stressmaps", "stress_maps"),
        ("experiment", "experiments"),
        ("triangle_puled", "triangle_pulled"),
    ):
        yield (wrong,), {}, f"{wrong}: unknown key (did you mean {right!r}?)", "allowed keys: "


def missing_grid_keys():
    yield ("four_spoke", "omega"), {"start": 3.0, "stop": 7.5}, "four_spoke.omega.step", "missing required key"
    yield (
        ("four_spoke", "bend_angle_deg"),
        {"start": 45, "step": 5},
        "four_spoke.bend_angle_deg.stop",
        "missing required key",
    )
    yield ("superball", "chi"), {"stop": 3.0, "step": 0.1}, "superball.chi.start", "missing required key"
    yield ("length_study", "length"), {"start": 0.25, "stop": 1.0}, "length_study.length.step", "missing required key"
    yield ("stress_maps", "beta_deg"), {}, "stress_maps.beta_deg.start", "missing required key"
    yield (
        ("triangle_wheel", "vertex_depth_fraction"),
        {"start": 0.1, "step": 0.1},
        "triangle_wheel.vertex_depth_fraction.stop",
        "missing required key",
    )


CATEGORIES = {
    "wrong types": wrong_types,
    "negative or zero masses, lengths, rates": nonpositive_quantities,
    "angles outside their range": angles_out_of_range,
    "NaN and infinity": non_finite,
    "empty or unsorted grids": empty_or_unsorted_grids,
    "oversized grids": oversized_grids,
    "chi <= 0": chi_not_positive,
    "tolerances <= 0 or >= 1": bad_tolerances,
    "other ranges and choices": other_ranges,
    "unknown keys": unknown_keys,
    "misspelt study names": misspelt_studies,
    "missing key in {start, stop, step}": missing_grid_keys,
}
CASES = [Case(category, *row) for category, generate in CATEGORIES.items() for row in generate()]


def mutate(base: dict, case: Case) -> dict:
    config = copy.deepcopy(base)
    node = config
    for part in case.path[:-1]:
        node = node[part]
    node[case.path[-1]] = copy.deepcopy(case.value)
    return config


@pytest.fixture(scope="module")
def base():
    return load_yaml(ROOT / "config/config.yaml")


@pytest.fixture(scope="module")
def tally(request):
    counts = collections.OrderedDict((c, [0, 0]) for c in CATEGORIES)  # category -> [generated, rejected and named]
    yield counts
    width = max(map(len, counts))
    lines = [
        f"{'category':<{width}}  generated  rejected with key and rule",
        *(f"{c:<{width}}  {n:>9}  {ok:>9}" for c, (n, ok) in counts.items()),
        f"{'total':<{width}}  {sum(n for n, _ in counts.values()):>9}  {sum(ok for _, ok in counts.values()):>9}",
    ]
    capture = request.config.pluginmanager.get_plugin("capturemanager")
    with capture.global_and_fixture_disabled():  # shown without -s
        print("\n\nconfig fuzzing summary\n" + "\n".join(lines))


def test_generator_covers_every_category_with_60_or_more_distinct_configs(base):
    assert len(CASES) >= 60
    assert all(sum(c.category == name for c in CASES) >= 3 for name in CATEGORIES)
    assert len({repr(mutate(base, c)) for c in CASES}) == len(CASES)  # no two cases make the same config


@pytest.mark.parametrize("case", CASES, ids=[c.id for c in CASES])
def test_fuzzed_config_is_rejected_naming_key_and_rule(base, case, tally):
    tally[case.category][0] += 1
    bad = mutate(base, case)
    with pytest.raises(ConfigError) as info:
        validate_config(bad, SCHEMA)
    lines = str(info.value).splitlines()
    assert lines[0] == "invalid configuration:"
    assert any(case.key in line and case.rule in line for line in lines[1:]), "\n".join(lines)
    tally[case.category][1] += 1


def test_validation_does_not_touch_its_input(base):
    """A rejected config is left as it was (the workflow reports the user's values, not defaults)."""
    for case in CASES[::7]:
        bad = mutate(base, case)
        before = repr(bad)
        with pytest.raises(ConfigError):
            validate_config(bad, SCHEMA)
        assert repr(bad) == before


# Through Snakemake: overrides merge into config/config.yaml (mappings merge key by key, so a missing grid key
# is shown by replacing a list with a mapping). The rejection must come while parsing: no results/ at all.
SNAKEMAKE_CASES = [
    ({"four_spoke": {"mass": float("nan")}}, "four_spoke.mass = nan", "(0, inf)"),
    ({"superball": {"chi": [2.0, 1.0]}}, "superball.chi = [2.0, 1.0]", "strictly increasing"),
    ({"length_study": {"length": {"start": 0.25, "stop": 1.0}}}, "length_study.length.step", "missing required key"),
    ({"lenght_study": {"length": [0.25]}}, "lenght_study: unknown key (did you mean 'length_study'?)", "allowed keys"),
    ({"solver": {"steady_rtol": 1.0}, "chunk_size": 5.0}, "solver.steady_rtol = 1.0", "(0, 1)"),
]


@pytest.mark.parametrize("overrides, key, rule", SNAKEMAKE_CASES, ids=[c[1].split(" ")[0] for c in SNAKEMAKE_CASES])
def test_snakemake_rejects_before_any_job(tmp_path, overrides, key, rule):
    path = workdir(tmp_path, overrides)
    out = snakemake(path, "-c1", check=False)
    text = out.stdout + out.stderr
    assert out.returncode != 0
    assert "invalid configuration:" in text
    assert any(key in line and rule in line for line in text.splitlines()), text[-3000:]
    assert not (path / "results").exists()
    assert "Select jobs to execute" not in text and "localrule" not in text
