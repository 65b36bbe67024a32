"""The kernel modules' atomics (solver.dem.constants.choose_atomics): Warp's deterministic
mode where the process can run CUDA, none on a CPU-only machine (whose kernels run their
threads in order: the same sums, and a cached module loads without regenerating its code),
and the same choice for every kernel module."""

import numpy as np
import warp as wp

from solver.dem import FloeDEM, constants
from solver.dem.constants import KERNEL_MODULES, choose_atomics

from helpers.dem import RHO_I


def modes():
    return {name: wp.get_module_options(name)["deterministic"] for name in KERNEL_MODULES}


def test_a_model_chooses_for_every_kernel_module():
    FloeDEM(np.zeros((1, 2)), [0.0], [4], 0.1, 0.05, RHO_I, device="cpu")
    want = (wp.DeterministicMode.RUN_TO_RUN if constants.DETERMINISTIC and wp.is_cuda_available()
            else wp.DeterministicMode.NOT_GUARANTEED)
    assert set(modes().values()) == {want}


def test_cuda_gets_the_deterministic_mode_and_a_cpu_only_machine_none(monkeypatch):
    FloeDEM(np.zeros((1, 2)), [0.0], [4], 0.1, 0.05, RHO_I, device="cpu")
    before = modes()
    try:
        for cuda, want in ((True, wp.DeterministicMode.RUN_TO_RUN),
                           (False, wp.DeterministicMode.NOT_GUARANTEED)):
            monkeypatch.setattr(wp, "is_cuda_available", lambda cuda=cuda: cuda)
            monkeypatch.setitem(constants._atomics, "chosen", False)
            choose_atomics()
            assert set(modes().values()) == {want}
            choose_atomics()           # once chosen, it stays
            assert set(modes().values()) == {want}
    finally:
        for name, mode in before.items():   # as the other tests of this process load them
            wp.set_module_options({"deterministic": mode}, module=name)
