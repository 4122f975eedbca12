"""The tiny config and the helpers that run the Snakemake workflow on it in a temporary directory (subprocess).

``tests/conftest.py``'s session fixture ``tiny_run`` builds every target of ``TINY`` once (-c2) for all the
workflow tests (test_workflow, test_slurm): a Snakemake job costs about 3 s of start-up whatever it computes, so
every run of the tiny workflow saved is about a minute on two cores.
"""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = [sys.executable, "-m", "snakemake", "-s", str(ROOT / "Snakefile")]
SWEEP_STUDIES = ("four_spoke", "length_study", "mass_study", "superball", "triangle_wheel")
TINY = {
    "chunk_size": 5,
    "solver": {"exact_turns": 5},
    "stress_maps": {
        "beta_deg": {"start": -90, "stop": 90, "step": 30},
        "gamma_deg": {"start": -90, "stop": 90, "step": 30},
        "gamma_extended_deg": {"start": -90, "stop": 270, "step": 45},
    },
    "four_spoke": {"bend_angle_deg": [120, 160, 200, 240], "omega": [4.0, 6.0], "length": 0.2, "mass": 30.0},
    "length_study": {"bend_angle_deg": [150, 230], "omega": [4.0, 6.0], "length": [0.15, 0.2], "mass": 30.0},
    "mass_study": {"bend_angle_deg": [150, 230], "omega": [5.0], "length": 0.2, "mass": [30.0, 40.0]},
    "superball": {"chi": [0.7, 2.0], "omega": [4.0, 6.0], "radius": 0.15, "mass": 20.0, "n_segments": 40},
    "triangle_wheel": {"vertex_depth_fraction": [0.3, 0.6], "omega": [5.0], "height": 0.3, "width": 0.05, "mass": 30.0},
    "triangle_pulled": {"n_depths": 5, "segments_per_bar": 5},
    "animations": {"frames": 3, "dpi": 30},
    "scaling": {
        "tight_rtol": 1e-6,
        "tight_atol": 1e-9,
        "tight_turns": 3.0,
        "figure_points": 200,
        "n_random": 2,
        "collapse_tight_rtol_four_spoke": 1e-5,
        "collapse_tight_rtol_superball": 1e-6,
        "superball_segments": 40,
        "zeta_factors": [1.0, 10.0],
        "cylinder_segments": 200,
        "cylinder_turns": 2.0,
        "cylinder_rtol": 1e-4,
    },
    "slip_curves": {
        "loads_N": [130.0],
        "slip": {"start": -0.5, "stop": 0.9, "step": 0.35},
        "phase_average": 2,
        "dynamic_slips": [0.2],
    },
    "rft3d": {
        "slip": {"start": -0.2, "stop": 0.8, "step": 0.5},
        "slip_angles_deg": [0.0, 20.0],
        "phase_average": 2,
        "four_spoke": {"segments_per_bar": 5, "turns": 2.0},
        "alpha_map_points": 11,
    },
    "experiments": {"n_drawbar": 2, "n_drawbar_cylinder": 2, "fit_zeta": False, "cylinder_treatments": False},
    "convergence": {
        "segments_per_bar": [5, 10, 45],
        "rtol": [1e-3, 1e-4, 1e-5],
        "reference_rtol": 1e-5,
        "table_2_1_length": 0.2,
        "table_2_1_factors": [2],
        "table_2_1_bend_angle_deg": {"start": 150, "stop": 230, "step": 80},
        "wheels": [
            {"name": "tiny", "wheel": {"design": "four-spoke", "bend_angle_deg": 150.0, "length": 0.1}}
            | {"omega": 3.0, "mass": 10.0, "tread_width": 0.05}
        ],
    },
    "optimise": {"omegas": [4.0], "plane_omega": 6.0, "pareto_omega": 4.0, "population": 8, "generations": 2},
    "design_map": {"omega": [5.0], "mass": [30.0], "drawbar_fraction": [0.0], "gravity": [9.81, 1.62], "budget": 8},
    "uncertainty": {
        "probabilities": [0.16, 0.5, 0.84],
        "omegas": [4.0],
        "budget": 8,
        "tight_rtol": 1e-6,
        "tight_atol": 1e-9,
        "tight_turns": 3.0,
        "chapter_3_wheels": ["four_spoke_small"],
    },
    "media": {"media": ["generic", "poppy_lp"], "bend_angle_deg": [150, 230], "omega": [5.0], "segments_per_bar": 9},
    "rate_effects": {"omega_ratio": [0.2, 1.0], "segments_per_bar": 6},
    "wheel_sweeps": {
        "sweeps": [
            {
                "name": "lobes",
                "wheel": {"design": "polar", "r": "0.1*(1 + 0.1*cos(6*phi))", "n_segments": 48},
                "tread_width": 0.05,
                "omega": [2.0, 3.0],
                "mass": 3.0,
            },
            {
                "name": "lobes_3d",
                "wheel": {"design": "polar", "r": "0.1*(1 + 0.1*cos(6*phi))", "n_segments": 24},
                "tread_width": 0.05,
                "omega": 2.0,
                "mass": 3.0,
                "model": "rft3d",
                "slip_angle_deg": [0.0, 15.0],
            },
        ]
    },
}


def workdir(path: Path, overrides: dict) -> Path:
    (path / "config").mkdir(parents=True, exist_ok=True)
    shutil.copy(ROOT / "config/config.yaml", path / "config/config.yaml")
    if not (path / "data").exists():  # the default config's outline files, relative to the working directory
        (path / "data").symlink_to(ROOT / "data")
    (path / "tiny.yaml").write_text(yaml.safe_dump(overrides))
    return path


def snakemake(path: Path, *args, check=True):
    env = dict(os.environ, NUMBA_CACHE_DIR=os.environ.get("NUMBA_CACHE_DIR", str(ROOT / ".numba_cache")))
    proc = subprocess.run(
        [*SNAKEMAKE, "--directory", str(path), "--configfile", str(path / "tiny.yaml"), *args],
        capture_output=True,
        text=True,
        env=env,
        timeout=900,
    )
    if check and proc.returncode != 0:
        raise AssertionError(f"snakemake {' '.join(args)} failed:\n{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}")
    return proc


def planned_jobs(text: str) -> dict:
    """Rule -> job count from a dry run's job-stats table."""
    jobs, inside = {}, False
    for line in text.splitlines():
        words = line.split()
        if words[:2] == ["job", "count"]:
            inside = True
        elif inside and len(words) == 2 and words[1].isdigit():
            if words[0] == "total":
                break
            jobs[words[0]] = int(words[1])
    return jobs
