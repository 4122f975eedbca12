"""The layer contracts of docs/architecture.md hold, and `lint-imports` does catch a kernel that imports the API."""

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
LINT_IMPORTS = Path(sys.executable).with_name("lint-imports")

pytestmark = pytest.mark.skipif(not LINT_IMPORTS.exists(), reason="import-linter is not installed in this venv")


def lint_imports(root: Path) -> subprocess.CompletedProcess:
    # run from `root` so that the package found first on sys.path is that tree's rftcore
    return subprocess.run(
        [str(LINT_IMPORTS), "--config", str(root / "pyproject.toml")],
        cwd=root,
        env={"PYTHONPATH": str(root), "PATH": "/usr/bin:/bin"},
        capture_output=True,
        text=True,
        timeout=300,
    )


def test_the_package_keeps_every_contract():
    run = lint_imports(ROOT)
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-2000:]
    assert "0 broken" in run.stdout


@pytest.mark.parametrize(
    "module, line, contract",
    [
        ("kernels/forces.py", "from rftcore.api import settings  # noqa", "Kernels are Numba code"),
        ("model/geometry.py", "from rftcore.output import files  # noqa", "Layers"),
        ("studies/four_spoke.py", "from rftcore.studies import superball  # noqa", "A study never imports another"),
    ],
)
def test_a_forbidden_import_breaks_the_build(tmp_path, module, line, contract):
    """Copy the package, add one import that crosses a layer, and lint-imports fails naming the contract."""
    shutil.copytree(ROOT / "rftcore", tmp_path / "rftcore", ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copy(ROOT / "pyproject.toml", tmp_path / "pyproject.toml")
    path = tmp_path / "rftcore" / module
    path.write_text(path.read_text() + f"\n{line}\n")
    run = lint_imports(tmp_path)
    assert run.returncode != 0
    broken = [ln for ln in run.stdout.splitlines() if ln.rstrip().endswith("BROKEN")]
    assert any(contract in ln for ln in broken), run.stdout[-3000:]
