rule inject:
    """Fill the case's region with floes to the target concentration (ice.nc)."""
    output:
        "results/{study}/{case}/ice.nc",
    log:
        "results/{study}/logs/inject/{case}.log",
    benchmark:
        "results/{study}/benchmarks/inject/{case}.tsv"
    priority: work_priority
    params:
        case=ice_params,
    script:
        "../scripts/inject.py"
