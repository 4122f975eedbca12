"""Results archives: deterministic packing, checksums that catch one flipped byte, missing and extra members;
the host record of provenance (numpy kept off its AVX-512 code)."""

import hashlib
import io
import json
import os
import re
import subprocess
import sys
import tarfile

import numpy as np
import pytest
import xarray as xr
import yaml
from PIL import Image

from rftcore import __version__
from rftcore.cli import main
from rftcore.output.archive import MANIFEST, archive_name, config_hash, open_archive, verify_archive, write_archive
from rftcore.output.netcdf import host_numerics, provenance, write_netcdf

CONFIG = {
    "medium": "generic",
    "gravity": 9.81,
    "superball": {"chi": {"start": 0.3, "stop": 3.0, "step": 0.1}},
    "mass": [68.0, 100.0],
}


@pytest.fixture
def results(tmp_path):
    root = tmp_path / "results"
    study = root / "study"
    (study / "chunks").mkdir(parents=True)
    (root / "logs").mkdir()
    cube = xr.Dataset(
        {"v_avg": (("chi", "omega"), np.arange(6.0).reshape(2, 3), {"units": "m s-1"})},
        coords={"chi": [0.5, 1.0], "omega": [3.0, 3.2, 3.4]},
    )
    write_netcdf(cube, study / "cube.nc")
    write_netcdf(cube, study / "chunks" / "chunk_000.nc")  # merged into the cube: not archived
    (study / "table.csv").write_text("chi,v_avg\n0.5,0.1\n1.0,0.2\n")
    Image.new("RGB", (8, 8), (200, 100, 50)).save(study / "fig.png")
    (root / "logs" / "study.log").write_text("log\n")
    (study / "run.log").write_text("log\n")
    (study / ".fig.png.abc.part").write_bytes(b"half-written")
    (study / "notes.txt").write_text("not a result type\n")
    return root


def build(results, tmp_path):
    return write_archive(results, tmp_path / "out" / "results.tar.gz", CONFIG)


def members(path):
    with tarfile.open(path, "r:gz") as tar:
        return [(m, tar.extractfile(m).read() if m.isfile() else None) for m in tar.getmembers()]


def retar(src, dst, edit=lambda rel, data: data, extra=()):
    """Rewrite an archive member by member: edit(rel, bytes) returns new bytes, or None to drop the member."""
    with tarfile.open(dst, "w:gz") as tar:
        top = None
        for info, data in members(src):
            top = info.name.split("/")[0]
            new = edit(info.name.split("/", 1)[1], data)
            if new is not None:
                info.size = len(new)
                tar.addfile(info, io.BytesIO(new))
        for rel, data in extra:
            info = tarfile.TarInfo(f"{top}/{rel}")
            info.size = len(data)
            tar.addfile(info, io.BytesIO(data))
    return dst


def flip(target, offset=-2):
    def edit(rel, data):
        if rel != target:
            return data
        b = bytearray(data)
        b[offset] ^= 0x01
        return bytes(b)

    return edit


def test_round_trip(results, tmp_path):
    path = build(results, tmp_path)
    assert verify_archive(path) == []
    names = [m.name.split("/", 1)[1] for m, _ in members(path)]
    assert names == [
        MANIFEST,
        "config.yaml",
        "versions.txt",
        "medium.json",  # the config's medium in full (issue 18)
        "results/study/cube.nc",
        "results/study/fig.png",
        "results/study/table.csv",
    ]
    assert all(m.name.startswith("results/") for m, _ in members(path))  # one top folder, named like the archive
    content = {m.name.split("/", 1)[1]: d for m, d in members(path)}
    assert yaml.safe_load(content["config.yaml"]) == CONFIG
    versions = content["versions.txt"].decode().splitlines()
    assert f"numpy=={np.__version__}" in versions
    (host,) = [line for line in versions if line.startswith("# host numerics ")]  # what decides the last bits
    assert json.loads(host.removeprefix("# host numerics ")) == host_numerics()
    manifest = content[MANIFEST].decode().splitlines()
    assert len(manifest) == len(names) - 1
    for line in manifest:  # sha256sum format
        digest, rel = line.split("  ")
        assert hashlib.sha256(content[rel]).hexdigest() == digest
    datasets = open_archive(path)
    assert list(datasets) == ["results/study/cube.nc"]
    cube = datasets["results/study/cube.nc"]
    np.testing.assert_array_equal(cube["v_avg"].values, np.arange(6.0).reshape(2, 3))
    assert cube["v_avg"].attrs["units"] == "m s-1"


def test_only_the_listed_products_are_packed(results, tmp_path):
    # the workflow passes its inputs: a file left over from an earlier config is not this run's result
    (results / "study" / "renamed_away.png").write_bytes((results / "study" / "fig.png").read_bytes())
    listed = [results / "study" / n for n in ("cube.nc", "fig.png", "table.csv")]
    path = write_archive(results, tmp_path / "out" / "a.tar.gz", CONFIG, only=listed)
    names = [m.name.split("/", 1)[1] for m, _ in members(path)]
    assert "results/study/renamed_away.png" not in names and "results/study/fig.png" in names
    assert "results/study/renamed_away.png" in [m.name.split("/", 1)[1] for m, _ in members(build(results, tmp_path))]
    assert verify_archive(path) == []


def test_archives_are_deterministic_and_named_by_config(results, tmp_path):
    a = build(results, tmp_path).read_bytes()
    b = build(results, tmp_path).read_bytes()
    assert a == b
    name = archive_name(CONFIG, __version__)
    assert re.fullmatch(rf"rft-wheels-{re.escape(__version__)}-[0-9a-f]{{12}}\.tar\.gz", name)
    assert config_hash(dict(reversed(list(CONFIG.items())))) == config_hash(CONFIG)  # key order is not content
    assert config_hash({**CONFIG, "gravity": 3.71}) != config_hash(CONFIG)
    (tmp_path / "dir").mkdir()
    assert write_archive(results, tmp_path / "dir", CONFIG).name == name


@pytest.mark.parametrize("target", ["results/study/table.csv", "results/study/cube.nc", "config.yaml"])
def test_one_flipped_byte_is_found(results, tmp_path, target):
    bad = retar(build(results, tmp_path), tmp_path / "bad.tar.gz", flip(target))
    problems = verify_archive(bad)
    assert problems and problems[0].startswith(f"{target}: sha256 mismatch")
    if target.endswith(".nc"):
        with pytest.raises(ValueError, match="cube.nc"):
            open_archive(bad)


def test_missing_and_extra_members(results, tmp_path):
    good = build(results, tmp_path)
    missing = retar(good, tmp_path / "missing.tar.gz", lambda rel, d: None if rel.endswith("fig.png") else d)
    assert verify_archive(missing) == ["results/study/fig.png: listed in MANIFEST.sha256 but not in the archive"]
    extra = retar(good, tmp_path / "extra.tar.gz", extra=[("results/study/sneaked.csv", b"x\n")])
    assert verify_archive(extra) == ["results/study/sneaked.csv: in the archive but not listed in MANIFEST.sha256"]
    no_manifest = retar(good, tmp_path / "nomanifest.tar.gz", lambda rel, d: None if rel == MANIFEST else d)
    assert verify_archive(no_manifest)[0] == f"{MANIFEST}: missing"


def test_a_netcdf_that_does_not_open_is_found(results, tmp_path):
    garbage = b"not a netcdf file"

    def edit(rel, data):
        if rel == "results/study/cube.nc":
            return garbage
        if rel == MANIFEST:  # a consistent manifest: only the open check can object
            return re.sub(
                rb"[0-9a-f]{64}(?=  results/study/cube.nc)", hashlib.sha256(garbage).hexdigest().encode(), data
            )
        return data

    bad = retar(build(results, tmp_path), tmp_path / "bad.tar.gz", edit)
    problems = verify_archive(bad)
    assert len(problems) == 1 and problems[0].startswith("results/study/cube.nc: does not open with xarray")


def test_not_an_archive(tmp_path):
    junk = tmp_path / "junk.tar.gz"
    junk.write_bytes(b"\x1f\x8b garbage")
    assert "junk.tar.gz" in verify_archive(junk)[0]
    assert "nope.tar.gz" in verify_archive(tmp_path / "nope.tar.gz")[0]


def test_bad_arguments(results, tmp_path):
    with pytest.raises(ValueError, match="results_dir"):
        write_archive(tmp_path / "absent", tmp_path / "a.tar.gz", CONFIG)
    with pytest.raises(ValueError, match="out_path"):
        write_archive(results, tmp_path / "a.zip", CONFIG)
    with pytest.raises(ValueError, match="no files"):
        write_archive(results, tmp_path / "a.tar.gz", CONFIG, include=("*.xyz",))


def test_cli(results, tmp_path, capsys):
    good = build(results, tmp_path)
    assert main(["verify-archive", str(good)]) == 0
    out = capsys.readouterr().out.strip().splitlines()
    assert len(out) == 1 and "OK" in out[0] and "6 files" in out[0]  # with medium.json
    bad = retar(good, tmp_path / "bad.tar.gz", flip("results/study/table.csv"))
    assert main(["verify-archive", str(bad)]) == 1
    err = capsys.readouterr().err
    assert "results/study/table.csv" in err and len(err.strip().splitlines()) == 1
    assert main(["open-archive", str(good)]) == 0
    out = capsys.readouterr().out
    assert "results/study/cube.nc" in out and "chi=2" in out and "omega=3" in out
    assert main(["open-archive", str(bad)]) == 1  # verified first: a tampered archive is not opened
    assert "results/study/table.csv" in capsys.readouterr().err
    assert main(["open-archive", "--no-verify", str(bad)]) == 0  # then only the cubes' own checksums matter
    capsys.readouterr()
    assert main(["open-archive", str(tmp_path / "absent.tar.gz")]) == 1
    with pytest.raises(SystemExit) as exc:
        main(["verify-archive"])
    assert exc.value.code == 2


_PROBE = (
    "import os, rftcore, numpy; from numpy._core._multiarray_umath import __cpu_features__ as f; "
    "print(os.environ['NPY_DISABLE_CPU_FEATURES'], f['X86_V4'], f['AVX512_ICL'])"
)


def test_rftcore_keeps_numpy_off_avx512_unless_told_otherwise():
    # numpy's AVX-512 float64 arctan2/exp/log/power round differently from other hosts' code: imported first,
    # rftcore switches them off (a no-op on hosts without AVX-512) and leaves a user's own choice alone
    env = {k: v for k, v in os.environ.items() if k != "NPY_DISABLE_CPU_FEATURES"}
    out = subprocess.run([sys.executable, "-c", _PROBE], env=env, capture_output=True, text=True, check=True).stdout
    assert out.split() == ["X86_V4", "AVX512_ICL", "AVX512_SPR", "False", "False"]
    env["NPY_DISABLE_CPU_FEATURES"] = "AVX512_SPR"
    out = subprocess.run([sys.executable, "-c", _PROBE], env=env, capture_output=True, text=True, check=True).stdout
    assert out.split()[0] == "AVX512_SPR"


def test_provenance_records_the_host_numerics():
    host = json.loads(provenance()["host_numerics"])
    assert host["machine"] and host["numba_target_cpu"]
    assert "X86_V4" not in host["numpy_simd_dispatch"]  # under make and rftcore's default: the common code
    assert host["NPY_DISABLE_CPU_FEATURES"] == os.environ["NPY_DISABLE_CPU_FEATURES"]
