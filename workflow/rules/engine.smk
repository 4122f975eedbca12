rule engine_check:
    """Thesis Table 2.4 from the Mars and Earth wheels of Table 2.3, in both averaging modes."""
    output:
        csv="results/engine/table_2_4.csv",
        md="results/engine/table_2_4.md",
    params:
        version=ENGINE_VERSION,
        git=GIT_REVISION,
    log:
        "results/logs/engine_check.log",
    threads: 1
    resources:
        runtime=5,
    run:
        from rftcore.checks import write_table_2_4

        write_table_2_4(output.csv, output.md, log=log[0])
