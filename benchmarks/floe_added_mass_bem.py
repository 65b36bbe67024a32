"""The floes' heave added mass a33 = (4/3) rho_w a_eq^3 (solver/dem/model.py
`heave_added_mass`) against a BEM solution (capytaine, linear potential flow, deep water) of
the floating floe at its draught: at the heave natural frequency and at infinite frequency,
with the radiation damping the DEM leaves out, as a fraction of critical.

capytaine is not one of the project's dependencies:

    pip install capytaine          # or: pip install --target /tmp/capy capytaine
    PYTHONPATH=/tmp/capy:$PWD python benchmarks/floe_added_mass_bem.py

Floes (configs/paper.yaml): E, discs of 0.2314 m, 0.02 m thick; S, squares of 0.042 m2,
0.02 m thick; R, squares of 0.4 m, 0.0492 m thick; ice 900 kg/m3 in water of 997 kg/m3,
draught h rho_i / rho_w. Each at two mesh resolutions, the second about twice as fine, so
the printed change says how far the mesh is converged. The results are in
docs/validation.md#floe-added-mass-and-drag.
"""

from __future__ import annotations

import math

import capytaine as cpt
import numpy as np

from solver.constants import GRAVITY_M_S2 as G
from solver.dem.calibration import heave_added_mass

RHO_W, RHO_I = 997.0, 900.0

# name, shape, size (diameter or side, m), thickness (m)
FLOES = [("E disc", "circle", 0.2314, 0.02), ("S square", "square", math.sqrt(0.042), 0.02),
         ("R square", "square", 0.4, 0.0492)]


def floe_body(shape: str, size: float, h: float, fine: int) -> cpt.FloatingBody:
    """The floe's hull below z = 0 (top h - d above the water), heaving, with a lid on the
    waterplane that removes the irregular frequencies."""
    d = h * RHO_I / RHO_W
    centre = (0.0, 0.0, 0.5 * h - d)
    if shape == "circle":
        mesh = cpt.mesh_vertical_cylinder(length=h, radius=0.5 * size, center=centre,
                                          resolution=(6 * fine, 32 * fine, 2 * fine))
    else:
        n = 12 * fine
        mesh = cpt.mesh_parallelepiped(size=(size, size, h), center=centre,
                                       resolution=(n, n, 2 * fine))
    mesh = mesh.immersed_part()
    body = cpt.FloatingBody(mesh=mesh, lid_mesh=mesh.generate_lid(z=-1e-4 * h),
                            dofs=cpt.rigid_body_dofs(), name=shape)
    return body


def heave(body: cpt.FloatingBody, omega: float, solver: cpt.BEMSolver) -> tuple[float, float]:
    """(a33 kg, b33 kg/s) of the body heaving at omega (rad/s; inf: the phi = 0 limit)."""
    problem = cpt.RadiationProblem(body=body, radiating_dof="Heave", omega=omega, rho=RHO_W,
                                   g=G, water_depth=np.inf)
    result = solver.solve(problem, keep_details=False)
    return float(result.added_mass["Heave"]), float(result.radiation_damping["Heave"])


def main() -> None:
    solver = cpt.BEMSolver()
    print(f"{'floe':9s} {'mesh':>5s} {'a33 model':>10s} {'a33 inf':>9s} {'k a':>6s} "
          f"{'a33(w_n)':>9s} {'b33/crit':>9s} {'T_n model':>9s} {'T_n BEM':>8s}")
    for name, shape, size, h in FLOES:
        area = math.pi * size ** 2 / 4 if shape == "circle" else size * size
        a_eq = math.sqrt(area / math.pi)
        mass = RHO_I * area * h
        a33 = float(heave_added_mass(RHO_W, area))   # the DEM's own
        stiffness = RHO_W * G * area
        omega_model = math.sqrt(stiffness / (mass + a33))
        for fine in (1, 2):
            body = floe_body(shape, size, h, fine)
            a_inf, _ = heave(body, np.inf, solver)
            # the heave natural frequency with the BEM's own added mass there (fixed point)
            omega = omega_model
            for _ in range(20):
                a_n, b_n = heave(body, omega, solver)
                new = math.sqrt(stiffness / (mass + a_n))
                if abs(new - omega) < 1e-6 * omega:
                    break
                omega = new
            zeta = b_n / (2.0 * (mass + a_n) * omega)
            print(f"{name:9s} {body.mesh.nb_faces:5d} {a33:10.4f} {a_inf:9.4f} "
                  f"{omega * omega / G * a_eq:6.3f} {a_n:9.4f} {zeta:9.3f} "
                  f"{2 * math.pi / omega_model:9.4f} {2 * math.pi / omega:8.4f}")
        print(f"{'':9s} ratio a33 inf / model {a_inf / a33:.3f}, a33(w_n) / model {a_n / a33:.3f}, "
              f"mass m {mass:.4f} kg")


if __name__ == "__main__":
    main()
