# Reproduction of Slonaker (2015), "Wheel Design Optimization for Locomotion in
# Granular Beds using RFT", as one workflow.  Rules live in workflow/rules/;
# every key of config/config.yaml is described in workflow/schemas/.
configfile: "config/config.yaml"


include: "workflow/rules/common.smk"
include: "workflow/rules/engine.smk"
include: "workflow/rules/sweeps.smk"
include: "workflow/rules/studies.smk"


STUDY_TARGET_FILES = [
    *rules.engine_check.output,
    *rules.stress_maps.output,
    *rules.four_spoke.output,
    *rules.length_study.output,
    *rules.mass_study.output,
    *rules.superball.output,
    *rules.scaling.output,
    *rules.triangle_pulled.output,
    *rules.triangle_wheel.output,
    *rules.experiments.output,
    *rules.animations.output,
    *rules.slip_curves.output,
    *rules.rft3d.output,
    *rules.convergence.output,
    *rules.optimise.output,
    *rules.design_map.output,
    *rules.uncertainty.output,
    *rules.media.output,
    *rules.rate_effects.output,
    *rules.wheel_sweeps.output,
]


include: "workflow/rules/report.smk"


rule all:
    """Everything the default config reproduces: every study, the report and the archive."""
    default_target: True
    input:
        STUDY_TARGET_FILES,
        rules.report.output,
        rules.archive.output,
