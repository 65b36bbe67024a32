rule inject:
    """Fill the case's region with floes to the target concentration (ice.nc)."""
    output:
        "results/{study}/{case}/ice.nc",
    params:
        case=ice_params,
    priority: work_priority
    log:
        "results/{study}/logs/inject/{case}.log",
    benchmark:
        "results/{study}/benchmarks/inject/{case}.tsv"
    script:
        "../scripts/inject.py"
