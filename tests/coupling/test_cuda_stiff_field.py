"""The stiffest E field on CUDA: modulus-203.335MPa-r0's first 15 s, the stretch in which the
GPU run at 491468b threw a floe at 12.2 m/s (t = 12.4 s), runs valid on both devices.

Needs a CUDA device (skipped without one, so in CI). Tolerances, from two realizations of the
same case on the CPU over the same 15 s (r0 against r1): the ship's speed at 15 s differed by
1.1e-4 of itself and the floes' peak kinetic energy by a factor 1.24 (1.73 J against 1.39 J).
A device is at most another realization, so the devices must agree on the speed within 1e-3
and on the energy peak within a factor 3; one floe thrown at 12 m/s alone carries 55 J.
"""

import copy

import numpy as np
import pytest
import warp as wp

from solver.config import load_study
from solver.ice import inject_case
from solver.simulate import simulate_case


@pytest.mark.slow
@pytest.mark.skipif(not wp.is_cuda_available(), reason="needs a CUDA device")
def test_the_stiff_modulus_field_runs_its_first_15_s_on_cuda(tmp_path):
    case = load_study("configs/paper.yaml").cases["modulus-203.335MPa-r0"]
    case["manoeuvre"]["duration_s"] = 15.0
    ice = inject_case(copy.deepcopy(case), tmp_path / "ice.nc")
    # simulate_case checks every sample for runaway energy and deep overlaps (a CaseError)
    runs = {device: simulate_case(copy.deepcopy(case), ice, device=device)
            for device in ("cpu", "cuda:0")}
    cpu, gpu = runs["cpu"], runs["cuda:0"]
    assert float(gpu.time[-1]) == pytest.approx(15.0)
    assert float(gpu.speed[-1]) == pytest.approx(float(cpu.speed[-1]), rel=1e-3)
    peak_cpu, peak_gpu = (float(r.floe_kinetic_energy.max()) for r in (cpu, gpu))
    print(f"speed at 15 s: cpu {float(cpu.speed[-1]):.6f}, cuda {float(gpu.speed[-1]):.6f} m/s; "
          f"floe kinetic energy peak: cpu {peak_cpu:.3f}, cuda {peak_gpu:.3f} J")
    assert peak_cpu / 3 < peak_gpu < 3 * peak_cpu
    assert np.isfinite(gpu.max_overlap).all()
