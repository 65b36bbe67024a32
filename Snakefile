# Brash-ice turning study: config -> ice.nc -> run.nc -> metrics.nc -> summary -> report.
# The default study is configs/paper.yaml; another one replaces it whole:
#   snakemake --cores 2 --configfile configs/quick.yaml
import os

from snakemake.utils import min_version

min_version("9.27")  # callable job priorities (workflow/rules/common.smk)


# Snakemake merges a --configfile into the `configfile:` one; a study must replace the
# default whole, so the default is read only when none was given. --config KEY=VALUE
# (e.g. realizations=2) is merged over whichever study is read.
if not workflow.overwrite_configfiles:

    configfile: os.path.join(workflow.basedir, "configs", "paper.yaml")


include: "workflow/rules/common.smk"
include: "workflow/rules/inject.smk"
include: "workflow/rules/simulate.smk"


rule all:
    default_target: True
    input:
        f"reports/{STUDY_NAME}.html",
