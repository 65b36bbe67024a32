"""The reference ship in open water: self-propulsion, the calibrated V2 turn, the
rule-sized rudder, mirror symmetry, the vertical modes, and a user's mesh in place of the
parametric hull."""

import copy
import math

import numpy as np
import pytest

from solver.config import load_study
from solver.constants import GRAVITY_M_S2
from solver.manoeuvre_metrics import turning_metrics
from solver.ship.build import ship_from_case
from solver.ship.calibrate import calibrate_turn
from solver.ship.estimate import dnv_rudder_area_m2
from solver.ship.manoeuvre import run_open_water
from solver.ship.ship import ShipState

V2_TACTICAL_DIAMETER_M = 37.239     # STUDY.md, published
V2_STEADY_SPEED_M_S = 0.841


@pytest.fixture(scope="module")
def paper():
    return load_study("configs/paper.yaml")


@pytest.fixture(scope="module")
def ship(paper):
    return ship_from_case(paper.cases["V2"])


def turn(ship, case):
    tr = run_open_water(ship, case)
    speed = np.hypot(tr["u"], tr["v"])
    m = turning_metrics(tr["t"], tr["x0"], tr["y0"], tr["heading"], speed,
                        case["manoeuvre"]["rudder_start_s"], case["manoeuvre"]["steady_from_deg"],
                        3600.0)
    return tr, m


def test_self_propulsion_point_holds_the_approach_speed(paper, ship):
    """Released at 1.22 m/s with zero rudder at 8.5 rev/s, the ship keeps 1.22 m/s (1 %)."""
    case = copy.deepcopy(paper.cases["V2"])
    case["manoeuvre"].update(rudder_angle_deg=0.0, duration_s=300.0)
    tr = run_open_water(ship, case)
    assert tr["u"][-1] == pytest.approx(1.22, rel=0.01)
    assert np.all(tr["v"] == 0.0) and np.all(tr["heading"] == 0.0)   # a straight course


def test_v2_turn_meets_the_published_figures(paper, ship):
    """The schema's calibration (python -m solver calibrate-ship) meets V2 within 1 %."""
    tr, m = turn(ship, paper.cases["V2"])
    assert m.tactical_diameter_m == pytest.approx(V2_TACTICAL_DIAMETER_M, rel=0.01)
    assert m.steady_speed_m_s == pytest.approx(V2_STEADY_SPEED_M_S, rel=0.01)
    assert tr["y0"][-1] < 0 and tr["heading"][-1] < 0     # starboard turn: towards -y, CW


def test_the_default_rudder_is_dnvs_minimum_for_the_default_ship(paper, ship):
    """DNV's minimum rudder area A_R = (L T / 100)(1 + 25 (B/L)^2), by hand for Lpp 7.571 m,
    T 0.451 m, B 1.093 m: L T = 3.414521 m^2, (B/L)^2 = 0.0208417, so A_R = 0.0341452 x
    1.521042 = 0.0519363 m^2 (1.52 % of L T; the schema holds 6 figures). The span is kept
    at 0.338 m, so the aspect ratio is 0.338^2 / 0.0519363 = 2.1997 and Fujii's lift slope
    6.13 x 2.1997 / 4.4497 = 3.0303."""
    cfg = paper.cases["V2"]["ship"]
    assert (cfg["lpp_m"], cfg["draught_m"], cfg["beam_m"]) == (7.571, 0.451, 1.093)
    assert cfg["rudder"]["area_m2"] == pytest.approx(0.0519363, rel=2e-6)
    assert ship.mmg.rudder_area_m2 == cfg["rudder"]["area_m2"]
    assert ship.mmg.f_alpha == pytest.approx(3.0303, rel=1e-4)
    assert cfg["rudder"]["area_m2"] == pytest.approx(dnv_rudder_area_m2(7.571, 0.451, 1.093), rel=2e-6)


@pytest.mark.slow
def test_calibration_from_kijimas_yaw_damping_gives_the_defaults(paper):
    """calibrate_turn started from Kijima's N'_r (ship.n_r null) and the previous X'_vr
    (-0.308879) ends on the schema's N'_r and X'_vr (to 1e-4: Newton stops at 1e-5 of the
    targets) with the rudder left as the case has it."""
    case = copy.deepcopy(paper.cases["V2"])
    defaults = case["ship"]["n_r"], case["ship"]["x_vr"]
    case["ship"].update(n_r=None, x_vr=-0.308879)
    k = 2 * 0.451 / 7.571
    assert ship_from_case(case).mmg.n_r == pytest.approx(-(0.54 * k - k * k))     # Kijima's
    n_r, x_vr, (td, speed) = calibrate_turn(case)
    assert (n_r, x_vr) == pytest.approx(defaults, rel=1e-4)
    assert (td, speed) == pytest.approx((V2_TACTICAL_DIAMETER_M, V2_STEADY_SPEED_M_S), rel=1e-5)


def test_port_and_starboard_turns_mirror(paper, ship):
    """With the propeller's port-starboard asymmetries (gamma_R, C2) made equal."""
    import dataclasses
    sym = dataclasses.replace(ship, mmg=dataclasses.replace(
        ship.mmg, gamma_r_pos=ship.mmg.gamma_r_neg, c2_pos=ship.mmg.c2_neg))
    stbd = copy.deepcopy(paper.cases["V2"])
    stbd["manoeuvre"]["duration_s"] = 80.0
    port = copy.deepcopy(stbd)
    port["manoeuvre"]["rudder_angle_deg"] = -35.0
    a, b = run_open_water(sym, stbd), run_open_water(sym, port)
    assert np.allclose(a["x0"], b["x0"], atol=1e-9)
    assert np.allclose(a["y0"], -b["y0"], atol=1e-9)
    assert np.allclose(a["heading"], -b["heading"], atol=1e-12)


def test_heave_and_pitch_settle_on_their_hydrostatic_springs(ship):
    """A steady downward force F sinks the ship F / (rho g A_WP); a moment M trims it
    M / (rho g V GM_L); the damped oscillation decays (exact linear hydrostatics, 1e-6)."""
    s = ShipState(u=0.0).array()
    force, moment = -200.0, 300.0
    for _ in range(40000):
        s = ship.step(s, 0.005, 0.0, (0.0, 0.0, force, 0.0, moment - ship.x_flotation_m * force, 0.0),
                      rps=0.0)
    h = ship.hydro
    assert s[6] == pytest.approx(force / (ship.rho_kg_m3 * GRAVITY_M_S2 * h.waterplane_area_m2), rel=1e-6)
    gm_l = h.gm_longitudinal_m(ship.kg_m)
    assert s[8] == pytest.approx(moment / (ship.rho_kg_m3 * GRAVITY_M_S2 * h.volume_m3 * gm_l), rel=1e-6)


def ship_batch(n: int = 6, seed: int = 3):
    """n turning states with their rudders (deg) and ice loads, all different."""
    rng = np.random.default_rng(seed)
    states = np.zeros((n, 10))
    states[:, 0:3] = rng.uniform(-5.0, 5.0, (n, 3))
    states[:, 3] = rng.uniform(0.6, 1.3, n)
    states[:, 4:6] = rng.uniform(-0.1, 0.1, (n, 2))
    states[:, 6:10] = rng.uniform(-1e-3, 1e-3, (n, 4))
    return states, rng.uniform(-35.0, 35.0, n), rng.uniform(-50.0, 50.0, (n, 6))


def test_ships_stepped_together_are_each_the_ship_stepped_alone(ship):
    """One kernel launch steps every ship of a batch (solver.ship.kernels): each row is bit
    for bit the same ship stepped alone, and a batch's rows do not mix."""
    states, rudders, ice = ship_batch()
    together = ship.step(states, 0.01, rudders, ice)
    for k in range(len(states)):
        alone = ship.step(states[k], 0.01, rudders[k], ice[k])
        assert np.array_equal(together[k], alone), k
    assert np.array_equal(ship.step(states[::-1], 0.01, rudders[::-1], ice[::-1]), together[::-1])
    assert len({tuple(row) for row in together}) == len(states)


@pytest.mark.skipif(not __import__("warp").is_cuda_available(), reason="needs a CUDA GPU")
def test_the_ship_kernel_gives_the_cpus_steps_on_cuda(ship):
    """The same implementation on both devices: a batch stepped 200 times on CUDA follows
    the CPU's within rounding (1e-9 relative; the devices' libm differ in the last bits)."""
    from solver.ship.kernels import ShipStepper

    states, rudders, ice = ship_batch()
    cpu, cuda = states.copy(), states.copy()
    on_cuda = ShipStepper(ship.stepper.hull, ship.stepper.vertical, "cuda:0")
    for _ in range(200):
        cpu = ship.stepper.step(cpu, 0.01, np.radians(rudders), ship.rps, ice)
        cuda = on_cuda.step(cuda, 0.01, np.radians(rudders), ship.rps, ice)
    assert np.allclose(cuda, cpu, rtol=1e-9, atol=1e-12)


def test_a_user_mesh_replaces_the_hull(paper, tmp_path):
    """A box hull from an OBJ file: its own volume and waterplane, exactly. Lpp is 5 % longer
    than the box, so that C_B = 0.952 lies where the MMG estimate is defined (a box of
    C_B = 1 is refused: tests/config/test_rejected_files.py)."""
    L, B, D, T = 7.0, 1.0, 0.8, 0.45
    v = np.array([[x, y, z] for x in (0, L) for y in (-B / 2, B / 2) for z in (0, D)])
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    path = tmp_path / "box.obj"
    path.write_text("".join(f"v {a} {b} {c}\n" for a, b, c in v)
                    + "".join(f"f {a + 1} {b + 1} {c + 1} {d + 1}\n" for a, b, c, d in quads))
    case = copy.deepcopy(paper.cases["V2"])
    case["ship"].update(hull_mesh=str(path), lpp_m=1.05 * L, beam_m=B, draught_m=T,
                        hull_pressure="none")   # hydrostatics only: no flow panels wanted
    ship = ship_from_case(case)
    assert ship.hydro.volume_m3 == pytest.approx(L * B * T, rel=1e-12)
    assert ship.hydro.waterplane_area_m2 == pytest.approx(L * B, rel=1e-12)
    assert math.isfinite(ship.mmg.y_v)
