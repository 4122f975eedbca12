# Chapter 2 and 3 studies and the animations: one named target rule each (`snakemake -c2 <study>`).
# Each rule calls its study module, rftcore.studies.<study>.run; the module states its outputs.


rule stress_maps:
    """Figs. 1-3 and 1-5: the RFT stress fits over beta and gamma."""
    output:
        study_outputs("stress_maps"),
    params:
        section=lambda w: section_params("stress_maps"),
        medium=MEDIUM,
        version=ENGINE_VERSION,
        code=CODE_DIGEST,
    benchmark:
        "results/benchmarks/stress_maps.tsv",
    log:
        "results/logs/stress_maps.log",
    run:
        run_study("stress_maps", input, output, threads, log)


rule four_spoke:
    """Section 2.1.1: Figs. 2-2, 2-3 and the tangency optima."""
    input:
        "results/four_spoke/cube.nc",
    output:
        study_outputs("four_spoke"),
    params:
        section=lambda w: section_params("four_spoke"),
        version=ENGINE_VERSION,
    benchmark:
        "results/benchmarks/four_spoke/study.tsv",
    log:
        "results/logs/four_spoke/study.log",
    run:
        run_study("four_spoke", input, output, threads, log)


rule length_study:
    """Section 2.1.2: Figs. 2-4, 2-5 and Table 2.1."""
    input:
        "results/length_study/cube.nc",
    output:
        study_outputs("length_study"),
    params:
        section=lambda w: section_params("length_study"),
        version=ENGINE_VERSION,
    benchmark:
        "results/benchmarks/length_study/study.tsv",
    log:
        "results/logs/length_study/study.log",
    run:
        run_study("length_study", input, output, threads, log)


rule mass_study:
    """Section 2.1.3: Figs. 2-6, 2-7 and Table 2.2."""
    input:
        "results/mass_study/cube.nc",
    output:
        study_outputs("mass_study"),
    params:
        section=lambda w: section_params("mass_study"),
        version=ENGINE_VERSION,
    benchmark:
        "results/benchmarks/mass_study/study.tsv",
    log:
        "results/logs/mass_study/study.log",
    run:
        run_study("mass_study", input, output, threads, log)


rule superball:
    """Section 2.2.1: Figs. 2-10 to 2-12 and the chi optima per omega."""
    input:
        "results/superball/cube.nc",
    output:
        study_outputs("superball"),
    params:
        version=ENGINE_VERSION,
    benchmark:
        "results/benchmarks/superball/study.tsv",
    log:
        "results/logs/superball/study.log",
    run:
        run_study("superball", input, output, threads, log)


rule scaling:
    """Section 2.3: Tables 2.3/2.4 at thesis and tight tolerance, Figs. 2-14/2-15, collapse test, stiff-bed cylinder."""
    input:
        rules.warm_numba_cache.output,
    output:
        study_outputs("scaling"),
    params:
        section=lambda w: section_params("scaling"),
        version=ENGINE_VERSION,
        code=CODE_DIGEST,
    threads: workflow.cores
    benchmark:
        "results/benchmarks/scaling.tsv",
    log:
        "results/logs/scaling.log",
    run:
        run_study("scaling", input, output, threads, log)


rule triangle_pulled:
    """Sections 2.4.1-2.4.2: the optimum pulled curve (Fig. 2-17) and the pulled triangle (Figs. 2-19, 2-20)."""
    output:
        study_outputs("triangle_pulled"),
    params:
        section=lambda w: section_params("triangle_pulled"),
        medium=MEDIUM,
        version=ENGINE_VERSION,
        code=CODE_DIGEST,
    benchmark:
        "results/benchmarks/triangle_pulled.tsv",
    log:
        "results/logs/triangle_pulled.log",
    run:
        run_study("triangle_pulled", input, output, threads, log)


rule triangle_wheel:
    """Section 2.4.3: the triangle wheel, Figs. 2-22 to 2-24."""
    input:
        "results/triangle_wheel/cube.nc",
    output:
        study_outputs("triangle_wheel"),
    params:
        version=ENGINE_VERSION,
    benchmark:
        "results/benchmarks/triangle_wheel/study.tsv",
    log:
        "results/logs/triangle_wheel/study.log",
    run:
        run_study("triangle_wheel", input, output, threads, log)


rule experiments:
    """Chapter 3: the sand-bed measurements against RFT predictions (Figs. 3-2, 3-3, 3-5, 3-6)."""
    input:
        rules.warm_numba_cache.output,
    output:
        study_outputs("experiments"),
    params:
        section=lambda w: section_params("experiments"),
        version=ENGINE_VERSION,
        code=CODE_DIGEST,
    threads: workflow.cores
    benchmark:
        "results/benchmarks/experiments.tsv",
    log:
        "results/logs/experiments.log",
    run:
        run_study("experiments", input, output, threads, log)


rule animations:
    """A.1 and A.3: the thesis' two animated cases as GIFs (MP4 too where ffmpeg exists)."""
    input:
        rules.warm_numba_cache.output,
    output:
        study_outputs("animations"),
    params:
        section=lambda w: section_params("animations"),
        version=ENGINE_VERSION,
        code=CODE_DIGEST,
    benchmark:
        "results/benchmarks/animations.tsv",
    log:
        "results/logs/animations.log",
    run:
        run_study("animations", input, output, threads, log)


rule slip_curves:
    """Wheel-terrain interaction: drawbar pull, torque and sinkage against slip, with free-wheel runs overlaid."""
    input:
        rules.warm_numba_cache.output,
    output:
        study_outputs("slip_curves"),
    params:
        section=lambda w: section_params("slip_curves"),
        medium=MEDIUM,
        gravity=config["gravity"],
        version=ENGINE_VERSION,
        code=CODE_DIGEST,
    threads: workflow.cores
    benchmark:
        "results/benchmarks/slip_curves.tsv",
    log:
        "results/logs/slip_curves.log",
    run:
        run_study("slip_curves", input, output, threads, log)


rule rft3d:
    """The 3D law (Agarwal et al. 2023) on wheel meshes beside the 2D law: side slip, the four-spoke, the fits."""
    input:
        rules.warm_numba_cache.output,
    output:
        study_outputs("rft3d"),
    params:
        section=lambda w: section_params("rft3d"),
        medium=MEDIUM,
        gravity=config["gravity"],
        version=ENGINE_VERSION,
        code=CODE_DIGEST,
    threads: 1
    benchmark:
        "results/benchmarks/rft3d.tsv",
    log:
        "results/logs/rft3d.log",
    run:
        run_study("rft3d", input, output, threads, log)


rule convergence:
    """Thesis section 2.5: v and P against segments and rtol; Table 2.1's L = 0.25 m row with 2x, 4x segments."""
    input:
        "results/length_study/cube.nc",
    output:
        study_outputs("convergence"),
    params:
        section=lambda w: section_params("convergence"),
        medium=MEDIUM,
        gravity=config["gravity"],
        version=ENGINE_VERSION,
        code=CODE_DIGEST,
    threads: workflow.cores
    benchmark:
        "results/benchmarks/convergence.tsv",
    log:
        "results/logs/convergence.log",
    run:
        run_study("convergence", input, output, threads, log)


rule optimise:
    """Design optimisation against the four_spoke and length_study grids, and Pareto fronts (docs/design.md)."""
    input:
        "results/four_spoke/cube.nc",
        "results/length_study/cube.nc",
    output:
        study_outputs("optimise"),
    params:
        section=lambda w: section_params("optimise"),
        version=ENGINE_VERSION,
        code=CODE_DIGEST,
    benchmark:
        "results/benchmarks/optimise.tsv",
    log:
        "results/logs/optimise.log",
    run:
        run_study("optimise", input, output, threads, log)


rule design_map:
    """The four-spoke's best angle per condition and the regret of the fixed design (docs/design.md)."""
    input:
        rules.warm_numba_cache.output,
    output:
        study_outputs("design_map"),
    params:
        section=lambda w: section_params("design_map"),
        solver=lambda w: section_params("solver"),
        medium=MEDIUM,
        version=ENGINE_VERSION,
        code=CODE_DIGEST,
    threads: workflow.cores
    benchmark:
        "results/benchmarks/design_map.tsv",
    log:
        "results/logs/design_map.log",
    run:
        run_study("design_map", input, output, threads, log)


rule uncertainty:
    """Bands from chi = 1.26 +- 0.14 (eq. 1.5) beside the thesis' numbers (docs/design.md)."""
    input:
        rules.warm_numba_cache.output,
    output:
        study_outputs("uncertainty"),
    params:
        section=lambda w: section_params("uncertainty"),
        solver=lambda w: section_params("solver"),
        length_study=lambda w: section_params("length_study"),
        mass_study=lambda w: section_params("mass_study"),
        version=ENGINE_VERSION,
        code=CODE_DIGEST,
    threads: workflow.cores
    benchmark:
        "results/benchmarks/uncertainty.tsv",
    log:
        "results/logs/uncertainty.log",
    run:
        run_study("uncertainty", input, output, threads, log)


rule media:
    """Issue 18: the four-spoke theta x omega optima in each medium of the catalogue (docs/media.md)."""
    input:
        rules.warm_numba_cache.output,
    output:
        study_outputs("media"),
    params:
        section=lambda w: section_params("media"),
        solver=config["solver"],
        gravity=config["gravity"],
        version=ENGINE_VERSION,
        code=CODE_DIGEST,
    threads: workflow.cores
    benchmark:
        "results/benchmarks/media.tsv",
    log:
        "results/logs/media.log",
    run:
        run_study("media", input, output, threads, log)


rule rate_effects:
    """Issue 18: a cylinder and the four-spoke with RFT and dynamic RFT from omega / omega_0 = 0.1 to 2."""
    input:
        rules.warm_numba_cache.output,
    output:
        study_outputs("rate_effects"),
    params:
        section=lambda w: section_params("rate_effects"),
        solver=config["solver"],
        medium=MEDIUM,
        gravity=config["gravity"],
        version=ENGINE_VERSION,
        code=CODE_DIGEST,
    threads: workflow.cores
    benchmark:
        "results/benchmarks/rate_effects.tsv",
    log:
        "results/logs/rate_effects.log",
    run:
        run_study("rate_effects", input, output, threads, log)


rule wheel_sweeps:
    """Your own wheels (outline files, formulas, grousers) over grids of omega and mass, as rft sweep's cubes."""
    input:
        rules.warm_numba_cache.output,
    output:
        study_outputs("wheel_sweeps"),
    params:
        section=lambda w: section_params("wheel_sweeps"),
        solver=lambda w: section_params("solver"),
        medium3d=lambda w: rft3d_medium_params("wheel_sweeps", "sweeps"),
        medium=MEDIUM,
        gravity=config["gravity"],
        version=ENGINE_VERSION,
        code=CODE_DIGEST,
    threads: workflow.cores
    benchmark:
        "results/benchmarks/wheel_sweeps.tsv",
    log:
        "results/logs/wheel_sweeps.log",
    run:
        run_study("wheel_sweeps", input, output, threads, log)
