rule engine_check:
    """Thesis Table 2.4 from the Mars and Earth wheels of Table 2.3, in both averaging modes."""
    output:
        study_outputs("engine_check"),
    params:
        version=ENGINE_VERSION,
        code=CODE_DIGEST,
    benchmark:
        "results/benchmarks/engine_check.tsv",
    log:
        "results/logs/engine_check.log",
    threads: 1
    resources:
        runtime=5,
    run:
        run_study("engine_check", input, output, threads, log)
