rule warm_kernels:
    """Compile Warp's kernels once, so parallel simulate jobs share a filled cache."""
    output:
        touch("results/{study}/.warp-kernels-warm"),
    log:
        "results/{study}/logs/warm_kernels.log",
    priority: 100  # above every case's (0-100 by work), so it compiles beside the injects
    script:
        "../scripts/warm_kernels.py"


rule simulate:
    """Run the case's manoeuvre with the coupled solver (run.nc)."""
    wildcard_constraints:
        # the cases not run in a batch (below); a pattern that matches nothing where all are
        case="|".join(map(re.escape, SIMULATED_ALONE)) or "(?!)",
    input:
        ice="results/{study}/{case}/ice.nc",
        warm="results/{study}/.warp-kernels-warm",
    output:
        "results/{study}/{case}/run.nc",
    log:
        "results/{study}/logs/simulate/{case}.log",
    benchmark:
        "results/{study}/benchmarks/simulate/{case}.tsv"
    priority: work_priority
    resources:
        gpu=GPU_PER_SIMULATE,
        runtime=60,
        mem_mb=4000,
    params:
        case=run_params,
    script:
        "../scripts/simulate.py"


# The realizations of a case as one job (batch_realizations): one process steps their
# fields together (solver.simulate.simulate_batch) and writes each one's run.nc.
for base_id, members in BATCHES.items():

    rule:
        name:
            BATCH_RULE_NAMES[base_id]
        input:
            ice=[f"{case_dir(m)}/ice.nc" for m in members],
            warm=f"results/{STUDY_NAME}/.warp-kernels-warm",
        output:
            [f"{case_dir(m)}/run.nc" for m in members],
        log:
            f"results/{STUDY_NAME}/logs/simulate/{base_id}.batch.log",
        benchmark:
            f"results/{STUDY_NAME}/benchmarks/simulate/{base_id}.batch.tsv"
        priority: batch_priority(members)
        resources:
            gpu=GPU_PER_SIMULATE,
            runtime=60 * len(members),  # a single job's limits for each field
            mem_mb=4000 * len(members),
        params:
            cases=[run_params_of(m) for m in members],
        script:
            "../scripts/simulate_batch.py"


rule metrics:
    """Manoeuvring metrics of one run (metrics.nc)."""
    input:
        unpack(openwater_run),
        run="results/{study}/{case}/run.nc",
        ice="results/{study}/{case}/ice.nc",
    output:
        "results/{study}/{case}/metrics.nc",
    log:
        "results/{study}/logs/metrics/{case}.log",
    script:
        "../scripts/metrics.py"


rule collect:
    """All cases' metrics in one dataset and table (summary.nc, summary.csv), and the
    sweeps' neighbouring differences (in summary.nc and summary-differences.csv)."""
    input:
        expand("results/{{study}}/{case}/metrics.nc", case=CASES),
    output:
        nc="results/{study}/summary.nc",
        csv="results/{study}/summary.csv",
        differences="results/{study}/summary-differences.csv",
    log:
        "results/{study}/logs/collect.log",
    params:
        swept=SWEPT,
        study=config,  # the summary carries the study's parts, text and config for the report
    script:
        "../scripts/collect.py"


rule report:
    """The study's self-contained HTML report."""
    input:
        summary="results/{study}/summary.nc",
        runs=expand("results/{{study}}/{case}/run.nc", case=CASES),
        ice=expand("results/{{study}}/{case}/ice.nc", case=CASES),
        metrics=expand("results/{{study}}/{case}/metrics.nc", case=CASES),
        published=PUBLISHED_FIGURES,
    output:
        "reports/{study}.html",
    log:
        "results/{study}/logs/report.log",
    script:
        "../scripts/report.py"
