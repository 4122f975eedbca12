# Chapter 2 studies: one named target rule each (`snakemake -c2 <study>`).


rule stress_maps:
    """Figs. 1-3 and 1-5: the RFT stress fits over beta and gamma."""
    output:
        study_outputs("stress_maps"),
    params:
        section=lambda w: json.dumps(config["stress_maps"], sort_keys=True),
        version=ENGINE_VERSION,
        git=GIT_REVISION,
    log:
        "results/logs/stress_maps.log",
    run:
        from rftcore.studies import write_stress_maps

        write_stress_maps(config["stress_maps"], "results/stress_maps", config["medium"], log=log[0])


rule four_spoke:
    """Section 2.1.1: Figs. 2-2, 2-3 and the tangency optima."""
    input:
        "results/four_spoke/cube.nc",
    output:
        study_outputs("four_spoke"),
    params:
        version=ENGINE_VERSION,
    log:
        "results/logs/four_spoke/study.log",
    run:
        from rftcore.studies import write_four_spoke_study

        write_four_spoke_study(input[0], "results/four_spoke", config["four_spoke"], log=log[0])


rule length_study:
    """Section 2.1.2: Figs. 2-4, 2-5 and Table 2.1."""
    input:
        "results/length_study/cube.nc",
    output:
        study_outputs("length_study"),
    params:
        version=ENGINE_VERSION,
    log:
        "results/logs/length_study/study.log",
    run:
        from rftcore.studies import write_group_study

        write_group_study(input[0], "results/length_study", config["length_study"], "length", log=log[0])


rule mass_study:
    """Section 2.1.3: Figs. 2-6, 2-7 and Table 2.2."""
    input:
        "results/mass_study/cube.nc",
    output:
        study_outputs("mass_study"),
    params:
        version=ENGINE_VERSION,
    log:
        "results/logs/mass_study/study.log",
    run:
        from rftcore.studies import write_group_study

        write_group_study(input[0], "results/mass_study", config["mass_study"], "mass", log=log[0])


rule superball:
    """Section 2.2.1: Figs. 2-10 to 2-12 and the chi optima per omega."""
    input:
        "results/superball/cube.nc",
    output:
        study_outputs("superball"),
    params:
        version=ENGINE_VERSION,
    log:
        "results/logs/superball/study.log",
    run:
        from rftcore.studies import write_superball_study

        write_superball_study(input[0], "results/superball", log=log[0])


rule scaling:
    """Section 2.3: Tables 2.3/2.4 at thesis and tight tolerance, Figs. 2-14/2-15, collapse test, stiff-bed cylinder."""
    input:
        rules.warm_numba_cache.output,
    output:
        study_outputs("scaling"),
    params:
        section=lambda w: json.dumps(config["scaling"], sort_keys=True),
        version=ENGINE_VERSION,
        git=GIT_REVISION,
    threads: workflow.cores
    log:
        "results/logs/scaling.log",
    run:
        from rftcore.scaling_study import write_scaling_study

        write_scaling_study("results/scaling", config["scaling"], threads=threads, log=log[0])


rule triangle_pulled:
    """Sections 2.4.1-2.4.2: the optimum pulled curve (Fig. 2-17) and the pulled triangle (Figs. 2-19, 2-20)."""
    output:
        study_outputs("triangle_pulled"),
    params:
        section=lambda w: json.dumps(config["triangle_pulled"], sort_keys=True),
        medium=config["medium"],
        version=ENGINE_VERSION,
        git=GIT_REVISION,
    log:
        "results/logs/triangle_pulled.log",
    run:
        from rftcore.variational import write_triangle_pulled_study

        write_triangle_pulled_study("results/triangle_pulled", config["triangle_pulled"], config["medium"], log=log[0])


rule triangle_wheel:
    """Section 2.4.3: the triangle wheel, Figs. 2-22 to 2-24."""
    input:
        "results/triangle_wheel/cube.nc",
    output:
        study_outputs("triangle_wheel"),
    params:
        version=ENGINE_VERSION,
    log:
        "results/logs/triangle_wheel/study.log",
    run:
        from rftcore.studies import write_triangle_wheel_study

        write_triangle_wheel_study(input[0], "results/triangle_wheel", log=log[0])


rule experiments:
    """Chapter 3: the sand-bed measurements against RFT predictions (Figs. 3-2, 3-3, 3-5, 3-6)."""
    input:
        rules.warm_numba_cache.output,
    output:
        study_outputs("experiments"),
    params:
        section=lambda w: json.dumps(config["experiments"], sort_keys=True),
        version=ENGINE_VERSION,
        git=GIT_REVISION,
    threads: workflow.cores
    log:
        "results/logs/experiments.log",
    run:
        from rftcore.experiments import write_experiments_study

        write_experiments_study("results/experiments", config["experiments"], threads=threads, log=log[0])



rule animations:
    """A.1 and A.3: the thesis' two animated cases as GIFs (MP4 too where ffmpeg exists)."""
    input:
        rules.warm_numba_cache.output,
    output:
        "results/animations/four_spoke_a1.gif",
        "results/animations/superball_a3.gif",
    params:
        section=lambda w: json.dumps(config["animations"], sort_keys=True),
        version=ENGINE_VERSION,
        git=GIT_REVISION,
    log:
        "results/logs/animations.log",
    run:
        from rftcore.animate import write_thesis_animations

        a = config["animations"]
        write_thesis_animations("results/animations", frames=a["frames"], fps=a["fps"], dpi=a["dpi"], log=log[0])
