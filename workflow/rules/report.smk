# The HTML report and the scorecard of every number the thesis states.


rule report:
    """One self-contained HTML report of every study, with the scorecard of the thesis' numbers."""
    input:
        studies=STUDY_TARGET_FILES,
        front_page=REPORT_FRONT_PAGE,  # last: rftcore.studies.report reads it as such
    output:
        study_outputs("report"),
    params:
        code=CODE_DIGEST,
    benchmark:
        "results/benchmarks/report.tsv",
    log:
        "results/logs/report.log",
    run:
        run_study("report", input, output, threads, log)


rule archive:
    """Cubes, tables, figures, the resolved config, package versions and SHA-256 manifest in one tar.gz."""
    input:
        STUDY_TARGET_FILES,
        [f"results/{study}/cube.nc" for study in SWEEP_STUDIES],
        rules.report.output,
    output:
        study_outputs("archive"),
    benchmark:
        "results/benchmarks/archive.tsv",
    log:
        "results/logs/archive.log",
    run:
        run_study("archive", input, output, threads, log)
