"""Sum the job-seconds of a workflow run from the rules' ``benchmark:`` files.

Every rule writes ``results/benchmarks/<job>.tsv`` (Snakemake's benchmark directive: wall seconds of the job in
column ``s``).  This prints the total and the share of each group (sweep chunks per study, then each other job),
largest first; given two runs, both side by side with their ratio, over the groups the first run has (a before
and an after run of issue 22's comparison, where the after run may hold targets the before run lacks)::

    python benchmarks/job_seconds.py [RESULTS_DIR]
    python benchmarks/job_seconds.py BEFORE_RESULTS AFTER_RESULTS
"""

from __future__ import annotations

import csv
import math
import signal
import sys
from collections import defaultdict
from pathlib import Path


def job_seconds(results: Path) -> dict[str, float]:
    """Seconds per job, keyed by the benchmark file's path below ``results/benchmarks``."""
    root = results / "benchmarks"
    seconds = {}
    for path in sorted(root.rglob("*.tsv")):
        with path.open() as handle:
            rows = list(csv.DictReader(handle, delimiter="\t"))
        seconds[str(path.relative_to(root).with_suffix(""))] = sum(float(row["s"]) for row in rows)
    return seconds


def grouped(seconds: dict[str, float]) -> dict[str, float]:
    """Chunks of one study summed into ``<study>/chunks``; other jobs as they are."""
    groups = defaultdict(float)
    for job, value in seconds.items():
        parts = job.split("/")
        key = f"{parts[0]}/chunks" if len(parts) > 1 and parts[1].startswith("chunk_") else job
        groups[key] += value
    return dict(groups)


def compare(before: Path, after: Path) -> int:
    """Both runs' groups side by side, the after/before ratio of each and of the totals over the before run's groups."""
    old, new = grouped(job_seconds(before)), grouped(job_seconds(after))
    if not old or not new:
        print(f"no benchmark files under {before / 'benchmarks'} or {after / 'benchmarks'}: run the workflow first")
        return 1
    shared = sum(new.get(key, 0.0) for key in old)
    print(f"{'before':>9} {'after':>9} {'ratio':>7}  group")
    for key, value in sorted(old.items(), key=lambda kv: -kv[1]):
        after_value = new.get(key, math.nan)
        print(f"{value:9.1f} {after_value:9.1f} {after_value / value if value else math.nan:7.3f}  {key}")
    total = sum(old.values())
    print(f"{total:9.1f} {shared:9.1f} {shared / total:7.3f}  total over the before run's groups")
    extra = {key: value for key, value in new.items() if key not in old}
    if extra:
        print(f"{'':9} {sum(extra.values()):9.1f} {'':7}  after run only: {', '.join(sorted(extra))}")
    return 0


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) == 2:
        return compare(Path(argv[0]), Path(argv[1]))
    results = Path(argv[0]) if argv else Path("results")
    seconds = job_seconds(results)
    if not seconds:
        print(f"no benchmark files under {results / 'benchmarks'}: run the workflow first")
        return 1
    groups = grouped(seconds)
    total = sum(groups.values())
    print(f"{len(seconds)} jobs, {total:.1f} job-seconds")
    for key, value in sorted(groups.items(), key=lambda kv: -kv[1]):
        print(f"  {value:8.1f} s  {100 * value / total:5.1f} %  {key}")
    return 0


if __name__ == "__main__":
    signal.signal(signal.SIGPIPE, signal.SIG_DFL)  # piped into head: stop quietly
    raise SystemExit(main())
