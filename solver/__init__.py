"""brash-turn: a polar ship turning through brash ice, as a Warp DEM coupled to a ship model.

The library has no Snakemake inside; `python -m solver --help` runs its stages by hand.
"""

import os

# Same case, same result: numpy's threaded BLAS (OpenBLAS) rounds a large solve (the hull
# panels') differently with its thread count, and the DEM amplifies any difference; a
# study case once diverged under Snakemake, which gives a job one BLAS thread, and not when
# run by hand with two. So one thread always, set before numpy loads (Warp's CPU kernels
# are single-threaded anyway)
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"
# and where numpy had loaded first (a script or a test that imports it before `solver`),
# its BLAS is set to one thread now
from threadpoolctl import threadpool_limits  # noqa: E402

threadpool_limits(limits=1, user_api="blas")

__version__ = "0.1.0"
