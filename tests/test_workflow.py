"""The Snakemake workflow end to end on a tiny config, in temporary directories (subprocess).

The session's one run of the tiny config (-c2, ``tiny_run`` in conftest.py) builds every target; these tests
reuse it: the cubes' dimensions and attributes, a rerun that does nothing, -c1 giving identical cubes, which jobs
a config change reruns, the full default DAG as a dry run, the linter, and invalid configs rejected before any
job.
"""

import json
import shutil
import tomllib
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml
from workflow_runs import ROOT, SWEEP_STUDIES, TINY, planned_jobs, snakemake, workdir

from rftcore import studies
from rftcore.config import validate_config
from rftcore.studies.sweep_cubes import chunk_count


def test_every_study_output_exists(tiny_run):
    config = validate_config(
        yaml.safe_load((tiny_run / "tiny.yaml").read_text()), ROOT / "workflow/schemas/config.schema.yaml"
    )
    for study in studies.STUDIES:
        for path in studies.products(study, config, root=str(tiny_run / "results")):
            assert Path(path).stat().st_size > 0, path
    assert (tiny_run / "results/engine/table_2_4.md").exists()


def test_archive_verifies_and_gives_the_cubes_back(tiny_run):
    from rftcore.output.archive import open_archive, verify_archive

    (archive,) = (tiny_run / "results/archive").glob("rft-wheels-*.tar.gz")
    assert verify_archive(archive) == []
    cubes = open_archive(archive)
    with xr.open_dataset(tiny_run / "results/superball/cube.nc") as cube:
        xr.testing.assert_identical(cubes["results/superball/cube.nc"], cube.load())
    assert (tiny_run / "results/animations/four_spoke_a1.gif").stat().st_size > 0
    import tarfile

    with tarfile.open(archive) as tar:
        packed = {m.name.split("/", 1)[1] for m in tar.getmembers()}
    # every sweep cube and the report (the archive packs the rule's inputs: tests/test_archive.py)
    assert {f"results/{s}/cube.nc" for s in SWEEP_STUDIES} | {"results/report/report.html"} <= packed


def test_report_embeds_every_figure_and_the_scorecard(tiny_run):
    text = (tiny_run / "results/report/report.html").read_text()
    n_png = sum(1 for p in (tiny_run / "results").rglob("*.png") if "report" not in p.parts)
    assert text.count("<img src='data:image/png;base64,") == n_png
    assert "id='scorecard'" in text and "Table 2.4" in text and "Fig. 2-3" in text
    rows = (tiny_run / "results/report/scorecard.csv").read_text().splitlines()
    assert rows[0].startswith("quantity,source,thesis,ours") and len(rows) > 20


@pytest.mark.parametrize(
    "study, dims",
    [
        ("four_spoke", ("bend_angle", "omega")),
        ("length_study", ("length", "bend_angle", "omega")),
        ("mass_study", ("mass", "bend_angle", "omega")),
        ("superball", ("chi", "omega")),
        ("triangle_wheel", ("vertex_depth_fraction", "omega")),
    ],
)
def test_cubes_have_dimensions_attributes_and_finite_ok_values(tiny_run, study, dims):
    with xr.open_dataset(tiny_run / f"results/{study}/cube.nc") as cube:
        assert cube["v_avg"].dims == dims
        for dim in dims:
            assert cube[dim].attrs["units"] and cube[dim].attrs["long_name"]
        for attr in ("Conventions", "config_json", "rftcore_version", "git_revision", "solver_json", "date_created"):
            assert cube.attrs[attr]
        for name in ("v_avg", "power_avg", "status", "n_markers", "sinkage_avg", "slip", "cost_of_transport"):
            assert name in cube and "long_name" in cube[name].attrs
        ok = (cube["status"] == 0).values
        assert ok.any()
        for name in ("v_avg", "power_avg", "slip", "n_markers"):
            assert np.isfinite(cube[name].values[ok]).all()
        assert np.isnan(cube["v_avg"].values[~ok]).all()


def test_every_result_file_names_the_units_of_every_number(tiny_run):
    """Each NetCDF product (not the chunks, which the cubes merge): every variable and coordinate has a long name,
    and every numeric one units or CF flags (a status), so that a file read alone says N from N m."""
    missing = []
    for path in sorted((tiny_run / "results").rglob("*.nc")):
        if "chunks" in path.parts:
            continue
        with xr.open_dataset(path, decode_timedelta=False) as ds:
            for name, var in {**ds.coords, **ds.data_vars}.items():
                attrs = var.attrs
                if "long_name" not in attrs:
                    missing.append(f"{path.relative_to(tiny_run)}:{name} long_name")
                if var.dtype.kind in "fiu" and "units" not in attrs and "flag_meanings" not in attrs:
                    missing.append(f"{path.relative_to(tiny_run)}:{name} units")
    assert not missing, missing
    # products that read the run's medium and gravity beside their section record both
    for name in ("slip_curves/cube.nc", "slip_curves/dynamic.nc", "rft3d/grousered_slip.nc"):
        with xr.open_dataset(tiny_run / "results" / name) as ds:
            record = json.loads(ds.attrs["config_json"])
            assert ds.attrs["medium"] == record["medium"] == "generic" and "gravity" in record, name


def test_wheel_sweeps_writes_your_wheels_cube(tiny_run):
    from rftcore.api.cubes import condition_cube
    from rftcore.api.settings import Conditions, solver_from_config
    from rftcore.model.outlines import polar

    config = validate_config(dict(TINY), ROOT / "workflow/schemas/config.schema.yaml")
    cube = xr.load_dataset(tiny_run / "results/wheel_sweeps/lobes.nc")
    assert cube["v_avg"].dims == ("omega",) and float(cube["mass"]) == 3.0  # one dimension per swept condition
    assert cube.attrs["Conventions"] == "CF-1.10" and "config_json" in cube.attrs
    wheel = polar("0.1*(1 + 0.1*cos(6*phi))", 48)
    solver = replace(solver_from_config(config["solver"]), contact_smoothing=1e-4)  # a solid wheel's default ramp
    base = Conditions(omega=2.0, mass=3.0, width=0.05, gravity=config["gravity"])
    want = condition_cube(wheel, base, solver, {"omega": [2.0, 3.0]})
    for name in ("v_avg", "power_avg", "status", "thesis_v_avg"):
        np.testing.assert_array_equal(cube[name].values, want[name].values, err_msg=name)
    summary = (tiny_run / "results/wheel_sweeps/summary.csv").read_text().splitlines()
    assert summary[1].startswith("lobes,polar,rft2d,omega 2,2,")
    assert summary[2].startswith("lobes_3d,polar,rft3d,slip_angle 2,2,")


def test_wheel_sweeps_under_the_3d_law_sweep_the_side_slip(tiny_run):
    from rftcore.api.cubes import condition_cube
    from rftcore.api.settings import Conditions, solver_from_config
    from rftcore.model.media3d import Medium3D
    from rftcore.model.mesh import extruded
    from rftcore.model.outlines import polar

    config = validate_config(dict(TINY), ROOT / "workflow/schemas/config.schema.yaml")
    cube = xr.load_dataset(tiny_run / "results/wheel_sweeps/lobes_3d.nc")
    assert cube["v_avg"].dims == ("slip_angle",) and cube.attrs["force_law"] == "rft3d"
    np.testing.assert_allclose(cube["slip_angle_deg"].values, [0.0, 15.0], rtol=1e-14)
    wheel = polar("0.1*(1 + 0.1*cos(6*phi))", 24)
    s = config["rft3d"]
    law = {"mesh": extruded(wheel, 0.05), "medium3d": Medium3D.from_settings(s["mu_int"], s["mu_surf"], s["density"])}
    solver = replace(solver_from_config(config["solver"]), contact_smoothing=1e-4)
    base = Conditions(omega=2.0, mass=3.0, width=0.05, gravity=config["gravity"])
    want = condition_cube(wheel, base, solver, {"slip_angle": np.array([0.0, 15.0]) * np.pi / 180}, **law)
    for name in ("v_avg", "power_avg", "fy_avg", "mz_avg", "status"):
        np.testing.assert_array_equal(cube[name].values, want[name].values, err_msg=name)
    ok = cube["status"].values == 0  # the tiny run's 5 turns do not settle this wheel: NaN with the status
    for name in ("v_avg", "power_avg", "fy_avg"):
        assert np.isfinite(cube[name].values[ok]).all() and np.isnan(cube[name].values[~ok]).all(), name
    assert (tiny_run / "results/wheel_sweeps/lobes_3d.png").stat().st_size > 0


def test_rerun_with_no_change_runs_nothing(tiny_run):
    out = snakemake(tiny_run, "-n", "-c1")
    assert "Nothing to be done" in out.stdout + out.stderr


def test_a_new_git_revision_alone_reruns_nothing(tiny_run, tmp_path, monkeypatch):
    # editing the config file (or the docs) in a checkout makes its revision -dirty; only the code decides what
    # reruns (studies.code_digest), the revision is provenance. GIT_DIR at an empty folder: revision "unknown".
    monkeypatch.setenv("GIT_DIR", str(tmp_path))
    out = snakemake(tiny_run, "-n", "-c1")
    assert "Nothing to be done" in out.stdout + out.stderr, planned_jobs(out.stdout)


def test_one_and_two_cores_give_identical_cubes(tiny_run, tmp_path):
    """-c1 runs the chunks one after the other, -c2 two at a time, finishing in any order: the cubes of the
    studies swept in more than one chunk (the others' single chunk is the same job either way) are identical."""
    config = validate_config(dict(TINY), ROOT / "workflow/schemas/config.schema.yaml")
    multi = [s for s in SWEEP_STUDIES if chunk_count(s, config) > 1]
    assert multi == ["four_spoke", "length_study"]
    path = workdir(tmp_path, TINY)
    snakemake(path, "-c1", *[f"results/{s}/cube.nc" for s in multi])
    for study in multi:
        with (
            xr.open_dataset(tiny_run / f"results/{study}/cube.nc") as a,
            xr.open_dataset(path / f"results/{study}/cube.nc") as b,
        ):
            xr.testing.assert_identical(a.drop_attrs(), b.drop_attrs())  # data and variable attributes


def test_a_config_change_reruns_only_its_study(tiny_run, tmp_path):
    changed = {**TINY, "mass_study": {**TINY["mass_study"], "mass": [30.0, 45.0]}}
    shutil.copytree(tiny_run, tmp_path / "run", symlinks=True)
    path = workdir(tmp_path / "run", changed)
    out = snakemake(path, "-n", "-c1")
    jobs = planned_jobs(out.stdout + out.stderr)
    n_chunks = len(list((tiny_run / "results/mass_study/chunks").glob("*.nc")))
    # uncertainty recomputes Table 2.2's optimum angles in the sand's bands: the mass study's section is its input
    expected = {"sweep_chunk": n_chunks, "sweep_cube": 1, "mass_study": 1, "uncertainty": 1, "report": 1, "archive": 1}
    assert jobs == expected | {"all": 1}, out.stdout


def test_a_key_read_after_the_sweep_reruns_the_study_not_its_chunks(tiny_run, tmp_path):
    changed = {**TINY, "four_spoke": {**TINY["four_spoke"], "tangency_threshold": 0.2}}
    shutil.copytree(tiny_run, tmp_path / "run", symlinks=True)
    path = workdir(tmp_path / "run", changed)
    out = snakemake(path, "-n", "-c1")
    jobs = planned_jobs(out.stdout + out.stderr)
    assert "sweep_chunk" not in jobs and jobs["sweep_cube"] == 1 and jobs["four_spoke"] == 1, out.stdout


def test_a_medium_file_reaches_every_target_that_reads_the_medium(tiny_run, tmp_path):
    # The config's medium may be a .toml file, not only a catalogue name. This one is the thesis' sand written
    # another way: every coefficient doubled, the scale factor halved (both exact in binary), so the stress fits
    # (zeta = 1) double while every simulated force, hence every number downstream, is the generic sand's.
    text = (ROOT / "data/media/generic.toml").read_text()
    doubled = ", ".join(repr(2 * c) for c in tomllib.loads(text)["coefficients"])
    lines = []
    for line in text.splitlines():
        key = line.split("=")[0].strip()
        if key == "coefficients":
            line = f"coefficients = [{doubled}]"
        elif key == "scale_factor":
            line = f"scale_factor = {2.576 / 2!r}"
        elif key == "name":
            line = 'name = "rewritten"'
        lines.append(line)
    path = workdir(tmp_path, {**TINY, "medium": "rewritten.toml"})
    (path / "rewritten.toml").write_text("\n".join(lines) + "\n")
    targets = ["stress_maps", "slip_curves", "triangle_pulled", "triangle_wheel", "design_map", "rft3d", "convergence"]
    snakemake(path, "-c2", *targets, "optimise")
    with (
        xr.open_dataset(tiny_run / "results/stress_maps/stress_maps.nc") as a,
        xr.open_dataset(path / "results/stress_maps/stress_maps.nc") as b,
    ):
        for name in a.data_vars:
            np.testing.assert_array_equal(b[name].values, 2.0 * a[name].values)
    for target, product in (
        ("triangle_wheel", "cube.nc"),
        ("slip_curves", "cube.nc"),
        ("triangle_pulled", "pulled.nc"),
        ("design_map", "cube.nc"),
        ("rft3d", "grousered_slip.nc"),
        ("convergence", "convergence.nc"),
    ):
        with (
            xr.open_dataset(tiny_run / f"results/{target}/{product}") as a,
            xr.open_dataset(path / f"results/{target}/{product}") as b,
        ):
            for name in a.data_vars:
                np.testing.assert_array_equal(b[name].values, a[name].values, err_msg=f"{target}: {name}")
    for target, table in (("triangle_pulled", "readings.csv"), ("optimise", "must_show.csv")):
        assert (path / f"results/{target}/{table}").read_text() == (tiny_run / f"results/{target}/{table}").read_text()
    with xr.open_dataset(path / "results/triangle_wheel/cube.nc") as cube:
        assert cube.attrs["medium"] == "rewritten.toml" and '"name": "rewritten"' in cube.attrs["medium_json"]


def test_full_default_dag_dry_run(tmp_path):
    path = workdir(tmp_path, {})
    out = snakemake(path, "-n", "-c2")
    text = out.stdout + out.stderr
    jobs = planned_jobs(text)
    assert jobs["sweep_chunk"] == 2 + 2 + 1 + 1 + 1  # length, mass, four-spoke, superball, triangle: 4000-point chunks
    for rule in (
        "engine_check",
        "stress_maps",
        "four_spoke",
        "length_study",
        "mass_study",
        "superball",
        "sweep_chunk",
        "sweep_cube",
        "warm_numba_cache",
        "triangle_pulled",
        "triangle_wheel",
        "experiments",
        "animations",
        "scaling",
        "report",
        "archive",
        "optimise",
        "design_map",
        "uncertainty",
        "wheel_sweeps",
    ):
        assert rule in text


def test_lint_has_no_warning_but_the_environment_one(tmp_path):
    path = workdir(tmp_path, {})
    out = snakemake(path, "--lint", check=False)
    text = out.stdout + out.stderr
    headings = [line for line in text.splitlines() if line.startswith("    * ")]
    others = [h for h in headings if "conda" not in h and "container" not in h]
    assert not others, text


def test_config_problems_name_a_wheel_size_typed_in_millimetres():
    """A radius of 130 (mm typed as m) or a 160 m tread is refused with the entry named; the shipped wheels pass."""
    config = validate_config(
        yaml.safe_load((ROOT / "config" / "config.yaml").read_text()), ROOT / "workflow/schemas/config.schema.yaml"
    )
    assert studies.config_problems(config) == []
    designs = config["slip_curves"]["designs"]
    designs[0] = {**designs[0], "radius": 130.0}
    designs[1] = {**designs[1], "tread_width": 160.0}
    problems = studies.config_problems(config)
    assert len(problems) == 2
    assert problems[0].startswith("slip_curves.designs[0]: the wheel's outer radius = 130 m: must be at most")
    assert problems[1].startswith("slip_curves.designs[1].tread_width = 160 m: must be at most 10 m")
    assert all("mm" in p for p in problems)


@pytest.mark.parametrize(
    "overrides, named",
    [
        ({"mass_study": {"mass": [68.0, -100.0]}}, "mass_study.mass[1] = -100.0"),
        ({"solver": {"rtol": "tight"}}, "solver.rtol = 'tight'"),
        ({"superbal": {"chi": [1.0]}}, "superbal: unknown key"),
        # what only building the wheel finds (studies.config_problems), still before any job
        (
            {
                "slip_curves": {
                    "designs": [{"name": "bad", "design": "polar", "r": "0.1*(1+cos(phi", "tread_width": 0.1}]
                }
            },
            "slip_curves.designs[0].r: expected ')'",
        ),
        (
            {
                "wheel_sweeps": {
                    "sweeps": [
                        {
                            "name": "gone",
                            "wheel": {"design": "outline", "file": "missing.csv"},
                            "tread_width": 0.1,
                            "omega": 1.0,
                            "mass": 3.0,
                        }
                    ]
                }
            },
            "missing.csv",
        ),  # fmt: skip
    ],
)
def test_invalid_config_is_rejected_before_any_job(tmp_path, overrides, named):
    path = workdir(tmp_path, overrides)
    out = snakemake(path, "-c1", check=False)
    assert out.returncode != 0
    assert named in out.stdout + out.stderr
    assert not (path / "results").exists()
