"""Constants the DEM's device code shares: float64 literals, the sizes of the per-floe contact
tables, two contact margins, and the build options of every kernel module.

It sits at the bottom of the DEM's imports (beside `geometry`), so a stage module takes its
constants from here and never from the kernel that calls it.
"""

import os

import warp as wp

from .geometry import MAX_OUTLINE

F0 = wp.constant(wp.float64(0.0))
F1 = wp.constant(wp.float64(1.0))
HALF = wp.constant(wp.float64(0.5))
QUARTER = wp.constant(wp.float64(0.25))

MAX_NEIGHBOURS = 16        # floe-floe contacts remembered per floe (tangential springs)
PAIR_SLOTS = 8             # a step's pair loads a floe keeps for its higher neighbours (floe_contact)
SAMPLES = 2 * MAX_OUTLINE  # body-contact samples per floe: outline points, top and bottom

MESH_SLACK_M = wp.constant(wp.float64(1.0e-3))  # single-precision mesh queries: a safe margin
# How fast a contact that started too deep is eased apart (see floe_contact), m/s
OVERLAP_RECOVERY_M_S = wp.constant(wp.float64(0.05))

# Deterministic atomics (the body reactions) in the kernel modules of a process that can run
# CUDA, unless BRASH_TURN_DETERMINISTIC=0, which exists to measure what the guarantee costs
# (see `choose_atomics`).
DETERMINISTIC = os.environ.get("BRASH_TURN_DETERMINISTIC", "1") != "0"
# Warp keeps options per Python module: each module that defines kernels passes these to
# wp.set_module_options (the @wp.func stages compile into the module of the kernel calling them).
# fuse_fp False: no multiply-add contraction. CUDA's compiler fuses a * b + c wherever the
# code's shape lets it, so a change that only regroups the source changed CUDA results (the
# force kernel's stages, 3453aca: 1265 against 1274 fused multiply-adds in its PTX). Unfused,
# both devices compute the operations as written; the CPU never fused, and is unchanged.
KERNEL_OPTIONS = {"enable_backward": False, "fuse_fp": False}
KERNEL_MODULES = ("solver.dem.forces", "solver.dem.integrate", "solver.dem.culling",
                  "solver.dem.far_field", "solver.dem.energy", "solver.flow.model",
                  "solver.flow.treecode", "solver.flow.surface")
_atomics = {"chosen": False}


def choose_atomics() -> None:
    """Set the kernel modules' atomics once, before their first load (FloeModel, FlowModel
    and SurfaceModel call it): Warp's deterministic mode where this process can run CUDA,
    whose threads' atomics land in any order. The CPU runs a kernel's threads one after
    another, so its atomics are summed in thread order either way (benchmarks/
    bitwise_check.py: identical with and without), and without the mode a cached module
    loads in a millisecond; with it Warp regenerates the module's code at every load
    (1.2 s for the force kernels', in each simulate job)."""
    if _atomics["chosen"]:
        return
    _atomics["chosen"] = True
    mode = (wp.DeterministicMode.RUN_TO_RUN if DETERMINISTIC and wp.is_cuda_available()
            else wp.DeterministicMode.NOT_GUARANTEED)
    for name in KERNEL_MODULES:
        wp.set_module_options({"deterministic": mode}, module=name)
