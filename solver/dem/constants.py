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

# Deterministic atomics (the body reactions) unless BRASH_TURN_DETERMINISTIC=0, which
# exists to measure what the guarantee costs.
DETERMINISTIC = os.environ.get("BRASH_TURN_DETERMINISTIC", "1") != "0"
# Warp keeps options per Python module: each module that defines kernels passes these to
# wp.set_module_options (the @wp.func stages compile into the module of the kernel calling them).
# fuse_fp False: no multiply-add contraction. CUDA's compiler fuses a * b + c wherever the
# code's shape lets it, so a change that only regroups the source changed CUDA results (the
# force kernel's stages, 3453aca: 1265 against 1274 fused multiply-adds in its PTX). Unfused,
# both devices compute the operations as written; the CPU never fused, and is unchanged.
KERNEL_OPTIONS = {"enable_backward": False, "fuse_fp": False,
                  "deterministic": wp.DeterministicMode.RUN_TO_RUN if DETERMINISTIC
                  else wp.DeterministicMode.NOT_GUARANTEED}
