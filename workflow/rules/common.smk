from snakemake.utils import min_version, validate

import rftcore

min_version("9.0")


validate(config, schema="../schemas/config.schema.yaml")

# Snakemake does not see edits to an imported package: the version and git
# revision go into params so that a code change reruns what it affects.
ENGINE_VERSION = rftcore.__version__
