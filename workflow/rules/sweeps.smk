# Sweeps: each study's grid split into chunks, one batched engine call per chunk, merged into a cube
# (rftcore.studies.sweep_cubes serves every sweep study).


rule warm_numba_cache:
    """Compile the kernels once into the on-disk cache, so parallel jobs load them instead of compiling."""
    output:
        "results/engine/numba_cache_ready.txt",
    params:
        version=ENGINE_VERSION,
        code=CODE_DIGEST,
    benchmark:
        "results/benchmarks/warm_numba_cache.tsv",
    log:
        "results/logs/warm_numba_cache.log",
    run:
        studies.sweep_cubes.warm_numba_cache(output[0])


rule sweep_chunk:
    """One chunk of a study's points: a small NetCDF file over `point`."""
    input:
        rules.warm_numba_cache.output,
    output:
        "results/{study}/chunks/{chunk}.nc",
    wildcard_constraints:
        study="|".join(SWEEP_STUDIES),
        chunk=r"\d{4}",
    params:
        points=lambda w: chunk_params(w.study),
        chunk_size=config["chunk_size"],
        version=ENGINE_VERSION,
        code=CODE_DIGEST,
    threads: config["threads_per_job"]
    benchmark:
        "results/benchmarks/{study}/chunk_{chunk}.tsv",
    log:
        "results/logs/{study}/chunk_{chunk}.log",
    resources:
        runtime=30,
    run:
        studies.sweep_cubes.write_study_chunk(wildcards.study, config, int(wildcards.chunk), output[0], threads=threads,
                                         log=log[0])


rule sweep_cube:
    """A study's chunks merged into results/<study>/cube.nc, one dimension per swept parameter."""
    input:
        lambda w: chunk_files(w.study),
    output:
        "results/{study}/cube.nc",
    wildcard_constraints:
        study="|".join(SWEEP_STUDIES),
    params:
        study=lambda w: study_params(w.study),
        version=ENGINE_VERSION,
        code=CODE_DIGEST,
    benchmark:
        "results/benchmarks/{study}/cube.tsv",
    log:
        "results/logs/{study}/cube.log",
    run:
        studies.sweep_cubes.write_cube(wildcards.study, config, list(input), output[0], log=log[0], git_rev=GIT_REVISION)
