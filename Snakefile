# Reproduction of Slonaker (2015), "Wheel Design Optimization for Locomotion in
# Granular Beds using RFT", as one workflow.  Rules live in workflow/rules/.
configfile: "config/config.yaml"


include: "workflow/rules/common.smk"
include: "workflow/rules/engine.smk"


rule all:
    """Everything the default config reproduces."""
    default_target: True
    input:
        rules.engine_check.output,
