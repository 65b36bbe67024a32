"""A floe's mesh queries kept for its next steps (body_contact.kept_answer): where a kept
query settles the answer at a point moved since, that answer is the one a new query gives;
and a run that keeps them moves bit for bit as one that queries anew at every step."""

import numpy as np
import pytest
import warp as wp

from solver.dem import FloeDEM
from solver.dem.body_contact import Bodies, SurfaceGap, kept_answer, mesh_within, signed_gap
from solver.dem.constants import KERNEL_OPTIONS
from solver.ship.hull import HullForm

from helpers.dem import DEVICES, RHO_I
from helpers.plough import STIFF, ploughed_field, same_motion

wp.set_module_options(KERNEL_OPTIONS)

DIST_M, SEARCH_M = 0.05, 0.12     # a floe's r_corner + slack and 2 r + h, roughly


@wp.kernel
def answers(bodies: Bodies, p0: wp.array(dtype=wp.vec3d), p: wp.array(dtype=wp.vec3d),
            dist: wp.float64, search: wp.float64, out: wp.array2d(dtype=wp.int32)):
    """At each pair: the kept query's answer at p (-1: unsettled), a new query's at p, and
    whether a new query at p finds p inside the mesh; for `dist` and for 0 (a point's hold)."""
    t = wp.tid()
    cl, kept = signed_gap(bodies.mesh, p0[t], search, bodies.revision)
    rev = bodies.revision
    out[t, 0] = kept_answer(kept, p[t], dist, rev, bodies.mesh_sides_sound)
    fresh, unused = mesh_within(bodies, p[t], dist, search, SurfaceGap())
    out[t, 1] = fresh
    out[t, 2] = kept_answer(kept, p[t], wp.float64(0.0), rev, bodies.mesh_sides_sound)
    cl_p, now = signed_gap(bodies.mesh, p[t], search, bodies.revision)
    inside = int(0)
    if now.revision > 0 and now.distance < wp.float64(0.0):
        inside = 1
    out[t, 3] = inside


def hull_bodies(device):
    """The study's parametric hull as the DEM's mesh (a field of one floe beside it)."""
    dem = FloeDEM(np.array([[10.0, 0.0]]), np.zeros(1), np.zeros(1, int), np.full(1, 0.05), 0.03,
                  RHO_I, device=device)
    vertices, triangles = HullForm().solve_displacement().mesh()
    dem.bodies.set_mesh(vertices, triangles)
    return dem, vertices


@pytest.mark.parametrize("device", DEVICES)
def test_a_kept_query_gives_a_new_querys_answer(device):
    """200 000 points about the hull's surface (its vertices pushed up to 0.15 m along a
    random direction), each moved 10 um to 0.2 m: wherever the kept query settles the
    answer, it is the new query's, and it settles most of them."""
    dem, vertices = hull_bodies(device)
    rng = np.random.default_rng(5)
    n = 200_000

    def directions():
        d = rng.normal(size=(n, 3))
        return d / np.linalg.norm(d, axis=1, keepdims=True)

    p0 = vertices[rng.integers(0, len(vertices), n)] + directions() * rng.uniform(0.0, 0.15, (n, 1))
    p = p0 + directions() * 10.0 ** rng.uniform(-5.0, np.log10(0.2), (n, 1))
    out = wp.zeros((n, 4), dtype=wp.int32, device=device)
    wp.launch(answers, dim=n, device=device, inputs=[
        dem.bodies.arrays, wp.array(p0, dtype=wp.vec3d, device=device),
        wp.array(p, dtype=wp.vec3d, device=device), DIST_M, SEARCH_M, out])
    kept, fresh, kept_hold, inside = out.numpy().T
    settled = kept >= 0
    np.testing.assert_array_equal(kept[settled], fresh[settled])
    assert settled.mean() > 0.6 and (kept == 0).sum() > 1000 and (kept == 1).sum() > 1000
    # a point kept outside holds nothing of the mesh: a new query finds it outside
    assert not inside[kept_hold == 0].any()
    assert (kept_hold == 0).mean() > 0.3 and inside.sum() > 1000


@pytest.mark.parametrize("device", DEVICES)
@pytest.mark.parametrize("multirate", [False, True])
def test_kept_queries_move_the_field_as_new_ones(device, multirate):
    """A box hull ploughing through circles and squares (as in test_staged_forces), one rate
    or multirate: the same motion bit for bit with the queries kept or made anew."""
    kwargs = dict(contact=STIFF, interval_s=0.01, cull=True, dt_safety=0.2) if multirate else {}
    kept, anew = ploughed_field(device, False, **kwargs), ploughed_field(device, False, **kwargs)
    anew.stepper.set_kept_mesh_queries(False)
    for dem in (kept, anew):
        if multirate:
            for _ in range(12):
                dem.stepper.run(dem.stepper.steps_per_interval,
                                graph_steps=dem.stepper.steps_per_interval)
        else:
            dem.stepper.run(int(0.3 / dem.stepper.dt), graph_steps=50)
    assert int(kept.bodies.mesh_contacts.numpy().sum()) > 100     # the hull met the floes
    same_motion(kept, anew)
    for gaps in ("centre_gap", "point_gap"):                       # queries were kept
        assert (getattr(kept.stepper._holds, gaps).numpy()["revision"] > 0).sum() > 3
        assert not (getattr(anew.stepper._holds, gaps).numpy()["revision"] > 0).any()
