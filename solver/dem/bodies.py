"""The rigid bodies the floes meet: walls (half-spaces) and at most one triangle mesh (the
hull), with the mesh's pose, its sharp-edge points, the bodies' reactions and the mesh's
load sums."""

from __future__ import annotations

import math

import numpy as np
import warp as wp

from .body_contact import Bodies as BodyArrays
from .body_contact import Reactions, body_arrays
from .edge_contact import sharp_edges
from .floe_arrays import struct_from
from .mesh_sides import queried_mesh


def sharp_edge_points(vertices: np.ndarray, triangles: np.ndarray, angle_deg: float,
                      spacing: float) -> np.ndarray:
    """Points every `spacing` along mesh edges whose faces meet at more than `angle_deg`."""
    v = vertices[triangles]
    normals = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])
    length = np.linalg.norm(normals, axis=1, keepdims=True)
    normals /= np.where(length > 0, length, 1.0)            # degenerate faces: zero normal
    edges: dict[tuple[int, int], list[int]] = {}
    for t, tri in enumerate(triangles):
        for a, b in ((tri[0], tri[1]), (tri[1], tri[2]), (tri[2], tri[0])):
            edges.setdefault((min(a, b), max(a, b)), []).append(t)
    cos_limit = math.cos(math.radians(angle_deg))
    points = []
    for (a, b), faces in edges.items():
        if len(faces) == 2 and np.dot(normals[faces[0]], normals[faces[1]]) > cos_limit:
            continue
        pa, pb = vertices[a], vertices[b]
        k = max(int(math.ceil(np.linalg.norm(pb - pa) / spacing)), 1)
        for s in np.linspace(0.0, 1.0, k + 1):
            points.append(pa + s * (pb - pa))
    if not points:
        return np.zeros((0, 3))
    return np.unique(np.round(np.array(points), 12), axis=0)


def mesh_volume(vertices: np.ndarray, triangles: np.ndarray) -> float:
    """Signed volume of a closed triangle mesh (positive when its faces point outward)."""
    v = vertices[triangles]
    return float(np.einsum("ij,ij->i", v[:, 0], np.cross(v[:, 1], v[:, 2])).sum() / 6.0)


def per_field(values, width: int, n_fields: int, what: str) -> np.ndarray:
    """(n_fields, width) rows from one row a field, or one row for every field."""
    rows = np.asarray(values, float).reshape(-1, width)
    if len(rows) == 1:
        rows = np.repeat(rows, n_fields, 0)
    if len(rows) != n_fields:
        raise ValueError(f"{what}: one per field ({n_fields}) or one for all")
    return rows


class Bodies:
    """Walls and the mesh body that the floes of `model` meet, on its device.

    Body ids: the planes in the order added, then the mesh (`mesh_body_id`). `body_force`
    and `body_torque` hold each body's reaction of the last step (N, N m); the mesh's
    wrench (`mesh_wrench_sum`: force, torque about its origin), its force by hull zone
    (`zone_force`: bow, midship and stern, port and starboard, split at +-zone_x_m of its
    local x) and its contact count are summed over steps until `take_mesh_load`.

    Where the model batches several ice fields (`FloeModel.field`), each field has the mesh
    at its own pose (`set_mesh_poses`) and its own reactions: field f's body b sums at
    f * (bodies) + b of `body_force` and `body_torque`, and `take_mesh_loads` gives each
    field's mesh load. The walls stand in every field alike.
    `mesh_moving`: each step moves the mesh on with its velocity (its owner sets the pose
    and velocity every coupling interval); False: it stays where it was put. `revision`
    counts the changes that allocate new body arrays (a captured graph holds the arrays of
    its capture, and a kept mesh query is of one revision's mesh); `arrays` and `reactions`
    are the kernels' views of them (see body_contact.Bodies and Reactions), made anew at
    each such change.
    """

    def __init__(self, model, mesh_moving: bool = False, zone_x_m: float = 0.0):
        self.device = d = model.device
        self.model = model
        self.n_fields = nf = model.n_fields
        self.mesh_moving = mesh_moving
        self.zone_x_m = zone_x_m
        self.revision = 0
        self.mesh_sides_sound = False      # see mesh_sides
        self.planes: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
        self.mesh = None
        self.mesh_points = None            # the mesh's vertices (float32) and triangle indices,
        self.mesh_triangles = None         # held while the wp.Mesh uses them
        # position, velocity, angular velocity; orientation (x, y, z, w): device arrays, so
        # a captured graph sees the pose the coupled ship model writes between launches
        self.mesh_motion = wp.zeros(3 * nf, dtype=wp.vec3d, device=d)     # per field
        self.mesh_orientation = wp.array([[0.0, 0.0, 0.0, 1.0]] * nf, dtype=wp.quatd, device=d)
        self.mesh_box = wp.zeros(2, dtype=wp.vec3d, device=d)  # body-frame bounding box
        self.feature_grid = wp.HashGrid(16, 16, 16, device=d)
        self.feature_points = wp.zeros(1, dtype=wp.vec3, device=d)
        self.feature_grid.build(self.feature_points, 1.0)
        self.n_features = 0
        self.n_edges = 0
        self.edge_grid = wp.HashGrid(16, 16, 16, device=d)
        self.edges = self._edge_arrays(np.zeros((0, 3)), np.zeros((0, 3)), np.zeros((0, 3)),
                                       np.zeros((0, 3)))
        self.zone_force = wp.zeros(6 * nf, dtype=wp.vec3d, device=d)
        self.mesh_contacts = wp.zeros(nf, dtype=wp.int32, device=d)
        self.mesh_wrench_sum = wp.zeros(2 * nf, dtype=wp.vec3d, device=d)
        self.load_from_step = 0            # the step count of the last take_mesh_load
        self.plane_point, self.plane_normal, self.plane_velocity = self._plane_arrays()
        self.body_force, self.body_torque = self._body_wrench_arrays()
        self.arrays, self.reactions = self._kernel_views()

    @property
    def mesh_body_id(self) -> int:
        return len(self.planes)

    @property
    def planes_moving(self) -> bool:
        return any(np.any(v) for _, _, v in self.planes)

    def add_plane(self, point, normal, velocity=(0.0, 0.0, 0.0)) -> int:
        """A rigid half-space; floes stay on the side `normal` points to. Returns its id."""
        normal = np.asarray(normal, float)
        self.planes.append((np.asarray(point, float), normal / np.linalg.norm(normal),
                            np.asarray(velocity, float)))
        self.plane_point, self.plane_normal, self.plane_velocity = self._plane_arrays()
        self.revision += 1
        self.body_force, self.body_torque = self._body_wrench_arrays()
        self.arrays, self.reactions = self._kernel_views()
        return len(self.planes) - 1

    def move_planes(self, dt: float) -> None:
        """Advance moving walls by their velocity (in place: the step's reactions stay)."""
        self.planes = [(p + v * dt, nrm, v) for p, nrm, v in self.planes]
        self.plane_point.assign(np.array([p for p, _, _ in self.planes]))

    def _plane_arrays(self) -> tuple[wp.array, wp.array, wp.array]:
        """The planes' points, normals and velocities on the device (one unused plane where
        there are none: the kernels take an array)."""
        d = self.device
        pts = np.array([p for p, _, _ in self.planes] or [[0.0, 0.0, 0.0]])
        nrm = np.array([n for _, n, _ in self.planes] or [[0.0, 0.0, 1.0]])
        vel = np.array([v for _, _, v in self.planes] or [[0.0, 0.0, 0.0]])
        return (wp.array(pts, dtype=wp.vec3d, device=d), wp.array(nrm, dtype=wp.vec3d, device=d),
                wp.array(vel, dtype=wp.vec3d, device=d))

    def _body_wrench_arrays(self) -> tuple[wp.array, wp.array]:
        """Zeroed reactions (force, torque) of every body in every field."""
        n = self.n_fields * (len(self.planes) + (1 if self.mesh is not None else 0))
        return (wp.zeros(max(n, 1), dtype=wp.vec3d, device=self.device),
                wp.zeros(max(n, 1), dtype=wp.vec3d, device=self.device))

    def _kernel_views(self) -> tuple[BodyArrays, Reactions]:
        """The bodies and their reaction sums as the kernels take them."""
        arrays = body_arrays(len(self.planes), self.plane_point, self.plane_normal,
                             self.plane_velocity, self.mesh, self.revision,
                             self.mesh_sides_sound, self.mesh_motion,
                             self.mesh_orientation, self.mesh_box, self.feature_grid,
                             self.feature_points, self.edges)
        reactions = struct_from(Reactions, self, zone_x=self.zone_x_m)
        return arrays, reactions

    def _edge_arrays(self, a, b, n1, n2) -> dict:
        """The edge fields of the kernels' `Bodies` for sharp edges a -> b with face normals
        n1, n2 (body frame), the hash grid built over their midpoints; none: n_edges 0 (the
        arrays then hold one unused edge far away)."""
        d = self.device
        n_edges = len(a)
        if n_edges == 0:
            a = b = np.full((1, 3), 1e9)
            n1 = n2 = np.array([[0.0, 0.0, 1.0]])
        half = 0.5 * np.linalg.norm(b - a, axis=1)
        mid = 0.5 * (a + b)
        self.edge_midpoints = wp.array(mid.astype(np.float32), dtype=wp.vec3, device=d)
        self.edge_grid.build(self.edge_midpoints, float(max(2 * self.model.radius_max, 2 * half.max(), 1e-3)))
        return dict(n_edges=n_edges, edge_grid=self.edge_grid.id,
                    edge_a=wp.array(a, dtype=wp.vec3d, device=d),
                    edge_b=wp.array(b, dtype=wp.vec3d, device=d),
                    edge_n1=wp.array(n1, dtype=wp.vec3d, device=d),
                    edge_n2=wp.array(n2, dtype=wp.vec3d, device=d),
                    edge_half_length=float(half.max()) if n_edges else 0.0)

    def set_mesh(self, vertices, triangles, feature_angle_deg: float = 30.0,
                 feature_spacing_m: float | None = None) -> int:
        """A rigid body given as a closed, outward-oriented triangle mesh (body frame, m).

        Its sharp edges (dihedral angle above `feature_angle_deg`) are sampled every
        `feature_spacing_m` (a quarter of the smallest floe's inradius by default) for
        the edge-against-floe contacts that vertex queries miss; with the model's
        `contact.hull_edge_contact`, they are also kept as segments for edge-edge contact
        with the floes' edges (`n_edges` of them). Returns the body id.
        """
        vertices = np.asarray(vertices, float)
        triangles = np.asarray(triangles, np.int32)
        if mesh_volume(vertices, triangles) < 0.0:  # inside-out: turn every face
            triangles = triangles[:, ::-1].copy()
        self.mesh_points = wp.array(vertices.astype(np.float32), dtype=wp.vec3, device=self.device)
        queried, self.mesh_sides_sound = queried_mesh(vertices, triangles)
        self.mesh_triangles = wp.array(queried.ravel(), dtype=wp.int32, device=self.device)
        self.mesh = wp.Mesh(points=self.mesh_points, indices=self.mesh_triangles)
        spacing = feature_spacing_m or 0.25 * float(self.model.host["inradius"].min())
        feats = sharp_edge_points(vertices, triangles, feature_angle_deg, spacing)
        self.feature_points = wp.array(feats.astype(np.float32) if len(feats) else
                                       np.zeros((1, 3), np.float32) + 1e9, dtype=wp.vec3,
                                       device=self.device)
        self.feature_grid.build(self.feature_points, float(max(2 * self.model.radius_max, spacing)))
        self.n_features = len(feats)
        if self.model.contact.hull_edge_contact:
            self.edges = self._edge_arrays(*sharp_edges(vertices, triangles, feature_angle_deg))
        self.n_edges = self.edges["n_edges"]
        self.mesh_box = wp.array(np.array([vertices.min(0), vertices.max(0)]), dtype=wp.vec3d,
                                 device=self.device)
        self.revision += 1
        self.body_force, self.body_torque = self._body_wrench_arrays()
        self.arrays, self.reactions = self._kernel_views()
        return self.mesh_body_id

    def set_mesh_pose(self, position, quat_xyzw, velocity=(0.0, 0.0, 0.0), omega=(0.0, 0.0, 0.0)):
        """Pose and motion of the mesh body (world frame, m, m/s, rad/s), the same in every
        field; the DEM does not move it: its owner (the ship model) sets it every step."""
        self.set_mesh_poses([position], [quat_xyzw], [velocity], [omega])

    def set_mesh_poses(self, positions, quats_xyzw, velocities, omegas):
        """Each field's mesh pose and motion, one row a field (as `set_mesh_pose`; one row:
        every field's)."""
        rows = [per_field(a, width, self.n_fields, "mesh poses")
                for a, width in ((positions, 3), (velocities, 3), (omegas, 3), (quats_xyzw, 4))]
        self.mesh_motion.assign(np.stack(rows[:3], 1).reshape(-1, 3))
        self.mesh_orientation.assign(rows[3])

    def take_mesh_loads(self, steps: int) -> dict:
        """Each field's mesh load averaged over the steps since the last call, `steps` being
        the state's step count now (world frame, one row a field: force (F, 3) N, torque
        (F, 3) N m about the mesh origin, zone forces (F, 6, 3) N, contacts per step (F,)),
        and the sums cleared."""
        since = steps - self.load_from_step
        n = max(since, 1)
        wrench = self.mesh_wrench_sum.numpy().reshape(self.n_fields, 2, 3) / n
        out = {"force": wrench[:, 0], "torque": wrench[:, 1],
               "zone_force": self.zone_force.numpy().reshape(self.n_fields, 6, 3) / n,
               "contacts": self.mesh_contacts.numpy().astype(float) / n, "steps": since}
        self.mesh_wrench_sum.zero_()
        self.zone_force.zero_()
        self.mesh_contacts.zero_()
        self.load_from_step = steps
        return out

    def take_mesh_load(self, steps: int) -> dict:
        """`take_mesh_loads` of a model of one field: its rows (force (3,), zone forces (6,
        3), contacts a float)."""
        if self.n_fields != 1:
            raise ValueError(f"take_mesh_load: the model has {self.n_fields} fields (take_mesh_loads)")
        loads = self.take_mesh_loads(steps)
        return {k: (v if k == "steps" else v[0].item() if k == "contacts" else v[0])
                for k, v in loads.items()}
