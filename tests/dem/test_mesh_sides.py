"""The mesh the DEM queries (dem.mesh_sides): fins left out, and whether its sides are sound
(a closed 2-manifold once coincident corners are merged and slivers left out)."""

import numpy as np

from solver.dem.bodies import mesh_volume
from solver.dem.mesh_sides import queried_mesh
from solver.ship.hull import HullForm

from helpers.meshes import box_mesh


def test_the_study_hull_loses_its_forefoot_fin_and_is_sound():
    """The grid hull's stem and keel seams meet in a fin at the forefoot: two faces back to
    back in the symmetry plane, the only faces left out; the rest is sound."""
    vertices, triangles = HullForm().solve_displacement().mesh()
    queried, sound = queried_mesh(vertices, triangles)
    assert sound
    kept = {tuple(face) for face in queried}
    dropped = [f for f, face in enumerate(triangles) if tuple(face) not in kept]
    assert len(dropped) == 2 and len(queried) == len(triangles) - 2
    fin = vertices[triangles[dropped]]
    assert np.all(fin[..., 1] == 0.0)                      # in the symmetry plane
    np.testing.assert_array_equal(np.sort(fin[0], axis=0), np.sort(fin[1], axis=0))


def test_defects_make_the_sides_unsound():
    v, t = box_mesh((0.0, 0.0, 0.0), (1.0, 1.0, 1.0))
    assert queried_mesh(v, t)[1]
    assert not queried_mesh(v, t[1:])[1]                                 # a hole
    assert not queried_mesh(v, np.vstack([t, t[:1]]))[1]                 # a face twice
    flipped = t.copy()
    flipped[0] = flipped[0, ::-1]
    assert not queried_mesh(v, flipped)[1]                               # a face turned over
    # a fin (a triangle's two faces back to back) on the top face: left out, the box sound
    n = len(v)
    with_fin = np.vstack([v, [[0.5, 0.5, 1.0], [0.5, 0.5, 1.5], [0.6, 0.5, 1.5]]])
    queried, sound = queried_mesh(with_fin, np.vstack([t, [[n, n + 1, n + 2], [n, n + 2, n + 1]]]))
    assert sound
    np.testing.assert_array_equal(queried, t)


def test_a_razor_edge_is_unsound():
    """A wedge of nearly zero angle: its two long faces back to back along an edge."""
    a, b = np.array([0.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0])
    c, d = np.array([1.0, 0.0, 1e-4]), np.array([1.0, 1.0, 1e-4])
    e, f = np.array([1.0, 0.0, -1e-4]), np.array([1.0, 1.0, -1e-4])
    v = np.array([a, b, c, d, e, f])
    t = np.array([[0, 2, 3], [0, 3, 1], [0, 1, 5], [0, 5, 4], [2, 4, 5], [2, 5, 3],
                  [0, 4, 2], [1, 3, 5]])
    if mesh_volume(v, t) < 0:
        t = t[:, ::-1]
    assert not queried_mesh(v, t)[1]
    v[2:, 2] *= 1e3                                        # opened to a wedge of 22 deg
    assert queried_mesh(v, t)[1]
