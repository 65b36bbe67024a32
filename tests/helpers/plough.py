"""A box hull ploughing through a field of circles and squares between two walls: the DEM
scene on which the force kernel's variants (staged, kept mesh queries) are checked against
its plain form, bit for bit."""

import numpy as np

from solver.dem import ContactSettings, FloeDEM

from helpers.dem import RHO_I
from helpers.meshes import box_mesh

STIFF = ContactSettings(stiffness_from="modulus", youngs_modulus_pa=203.335e6)
HULL_SPEED_M_S = 0.3


def ploughed_field(device, staged, **kwargs):
    """Circles and squares of 5 cm radius on a 0.12 m lattice ahead of a 1 m by 0.6 m box
    moving into them at HULL_SPEED_M_S, between walls at y = +-0.6 m; `staged`: the force
    kernel's stages one launch each."""
    rng = np.random.default_rng(11)
    gx, gy = np.meshgrid(np.arange(0.56, 1.6, 0.12), np.arange(-0.48, 0.49, 0.12))
    xy = np.column_stack([gx.ravel(), gy.ravel()]) + rng.uniform(-0.01, 0.01, (gx.size, 2))
    n = len(xy)
    sides = np.where(np.arange(n) % 2 == 0, 0, 4)
    dem = FloeDEM(xy, rng.uniform(-0.4, 0.4, n), sides, np.full(n, 0.05), 0.03, RHO_I,
                  device=device, mesh_moving=True, **kwargs)
    dem.stepper.set_staged_forces(staged)
    dem.bodies.set_mesh(*box_mesh((-0.5, -0.3, -0.1), (0.5, 0.3, 0.1)))
    dem.bodies.set_mesh_pose((0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0), (HULL_SPEED_M_S, 0.0, 0.0))
    for y in (-0.6, 0.6):
        dem.bodies.add_plane((0.0, y, 0.0), (0.0, -np.sign(y), 0.0))
    return dem


def same_motion(a, b):
    for key, value in a.state.arrays().items():
        np.testing.assert_array_equal(value, b.state.arrays()[key], err_msg=key)
    np.testing.assert_array_equal(a.bodies.mesh_wrench_sum.numpy(), b.bodies.mesh_wrench_sum.numpy())
