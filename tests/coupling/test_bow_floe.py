"""A floe resting against the bow of a ship towed at constant speed is pushed along, and
the ice resistance the ship feels is the floe's water drag (force balance).

The case: quick.yaml's tow case at 0.3 m/s in still water (hull flow and slipstream off),
heave and pitch held, one 0.4 m square floe 0.0492 m thick (the R field's floe), aligned with
the ship, on the centreline 2 cm ahead of the stem at the waterline (x = Lpp/2 at t = 0).
The hull reaches it at 0.07 s; it bounces off the soft 1000 N/m spring a few times and
rides on the stem from about 1.5 s. Over the steady part, 3 to 8 s:

1. it is carried along: its speed is the tow speed (within 1 %; measured 1.4e-5 low), its
   place on the bow stays put (within 1 mm; measured 0.04 mm), it stays on the centreline
   and square to the ship, in contact at every sample, and in front of the stem, not
   under it: its rear face stays ahead of the point where the raked stem (60 deg) crosses
   the floe's bottom. (At 0.7 and 1 m/s the floe is pushed under, and ends up pinned
   against the stem at about 60 deg of pitch, 0.3 to 0.6 m aft of where it began; the
   last check fails there.)
2. the mean ice resistance equals the floe's water drag at the tow speed, computed here
   from the DEM's water model (solver/dem/water.py `add_column`, summed over the area
   rule whose weights add up to 1): 1/2 rho_w U^2 (C_skin A + C_form 2 R s), where R is
   the circumradius (the model takes the side area as 2 R s whatever the floe's
   orientation), and s is the mean submerged depth. The stem pushes the floe down, so s is
   more than the floating draft. It comes from the floe's vertical balance, which is
   rho_w g A s = m g + F_z, with F_z the ice force on the ship, upwards. This holds while
   the floe is not fully under (s < h). At steady speed the floe's momentum is constant, so
   the contact force on the floe (normal, static friction and all) balances the drag
   exactly; the reaction on the hull is that force's opposite. The 1 % tolerance covers the
   floe's residual speed changes and its small yaw and pitch motions (the stem contact
   switches step by step between two sampled stem points), and the time average of the
   load. Measured: 1.1850 N against 1.1843 N (+0.06 %). The skin friction is 3.3 % of the
   drag and the push-down adds 1.5 % (drag at the floating draft: 1.1667 N), so either
   one left out of the model, or a reaction lost or counted twice, fails this.
3. the sideways force is small: its mean is within 1 % of the resistance (measured
   0.06 %) and its samples within 10 % r.m.s. (measured 4.2 %).

One run, about 3 s of CPU.
"""

import copy
import math

import numpy as np
import pytest
import xarray as xr

from solver.config import load_study
from solver.constants import GRAVITY_M_S2
from solver.simulate import simulate_case

TOW_SPEED = 0.3          # m/s
SIDE, THICKNESS = 0.4, 0.0492
GAP = 0.02               # m between the stem and the floe's rear face at t = 0
DURATION, STEADY_FROM = 8.0, 3.0


def one_floe(x, y, side, thickness, density):
    """An ice.nc-like Dataset of one square floe, aligned with x (an edge normal on +x)."""
    area = side * side

    def var(value, units, long_name, dtype=float):
        return ("floe", np.array([value], dtype), {"units": units, "long_name": long_name})

    return xr.Dataset({
        "x": var(x, "m", "floe centre x"), "y": var(y, "m", "floe centre y"),
        "orientation": var(0.0, "rad", "floe orientation"),
        "thickness": var(thickness, "m", "floe thickness"),
        "top_area": var(area, "m2", "floe top area"),
        "mass": var(area * thickness * density, "kg", "floe mass"),
        "circumradius": var(side / math.sqrt(2.0), "m", "circumradius"),
        "n_sides": var(4, "1", "number of sides", np.int32)})


def tow_case(speed, duration, **contact):
    """The bow-floe case towed at `speed` (m/s) for `duration` (s), with `contact` settings."""
    case = copy.deepcopy(load_study("configs/quick.yaml").cases["V1"])
    case["id"] = "bow-floe"
    case["ice"].update(shape="square", side_m=SIDE, thickness_m=THICKNESS,
                       orientation_spread_deg=0, ice_free_patch=None,
                       region={"kind": "field", "x_min_m": 3.5, "x_max_m": 8.0,
                               "y_min_m": -1.0, "y_max_m": 1.0})
    case["manoeuvre"].update(mode="tow", tow_speed_m_s=speed, duration_s=duration,
                             heave_pitch="fixed")
    case["flow"].update(hull_flow=False, slipstream=False)   # still water
    case["output"].update(interval_s=0.1, snapshot_interval_s=0.1)
    case["contact"].update(contact)
    stem_x = 0.5 * case["ship"]["lpp_m"]
    ice = one_floe(stem_x + GAP + 0.5 * SIDE, 0.0, SIDE, THICKNESS, case["ice"]["density_kg_m3"])
    return case, simulate_case(case, ice, None, device="cpu")


@pytest.fixture(scope="module")
def bow_run():
    return tow_case(TOW_SPEED, DURATION)


def test_the_stem_is_where_the_case_puts_it(bow_run):
    """The hull's stem crosses the waterline at x = Lpp/2 (the floe's placing relies on it)."""
    case, run = bow_run
    assert float(run.hull_outline_x.max()) == pytest.approx(0.5 * case["ship"]["lpp_m"], abs=1e-6)


def test_the_floe_is_pushed_along_at_the_tow_speed(bow_run):
    case, run = bow_run
    t_snap = run.snapshot_time.values
    steady = t_snap >= STEADY_FROM
    x = run.floe_x.values[steady, 0]
    y = run.floe_y.values[steady, 0]
    yaw = run.floe_orientation.values[steady, 0]
    t = t_snap[steady]
    ship_x = np.interp(t, run.time.values, run.x0.values)
    # the tow holds its speed (x0 lags U t by 2e-5 of it: within each RK4 step the open-water
    # resistance slows u before the constraint resets it, and x0 keeps what it lost)
    assert np.allclose(ship_x, TOW_SPEED * t, rtol=1e-4, atol=0.0)
    speed = (x[-1] - x[0]) / (t[-1] - t[0])
    assert speed == pytest.approx(TOW_SPEED, rel=0.01)
    assert np.all(np.abs(np.diff(x) / np.diff(t) / TOW_SPEED - 1.0) < 0.01)
    on_bow = x - ship_x                                            # body frame x of the floe
    assert np.ptp(on_bow) < 1e-3
    assert np.abs(y).max() < 5e-3 and np.abs(yaw).max() < 0.01
    in_steady = run.time.values > STEADY_FROM
    assert float(run.hull_contacts[in_steady].min()) >= 1.0
    # in front of the stem, not under it: the rear face ahead of where the 60 deg stem
    # crosses the floe's bottom (at the floating draft)
    stem_x = 0.5 * case["ship"]["lpp_m"]
    draft = THICKNESS * case["ice"]["density_kg_m3"] / case["water"]["density_kg_m3"]
    stem_at_bottom = stem_x - draft / math.tan(math.radians(case["ship"]["stem_angle_deg"]))
    assert np.all(on_bow - 0.5 * SIDE > stem_at_bottom)
    assert np.all(on_bow < stem_x + 0.5 * SIDE)                   # and touching it


def test_ice_resistance_is_the_floes_water_drag(bow_run):
    case, run = bow_run
    steady = run.time.values > STEADY_FROM
    resistance = float(run.ice_resistance[steady].mean())
    f_up = float(run.ice_force_z[steady].mean())   # on the ship, up: the stem pushes the floe down
    water, rho_i = case["water"], case["ice"]["density_kg_m3"]
    rho, g = water["density_kg_m3"], GRAVITY_M_S2
    area, radius = SIDE * SIDE, SIDE / math.sqrt(2.0)
    # form drag on the width across the flow: a square turned by yaw shows s (|cos| + |sin|);
    # the old rule took 2 R at every heading
    yaw = float(np.abs(run.floe_orientation.values[run.snapshot_time.values >= STEADY_FROM, 0]).mean())
    width = (SIDE * (abs(math.cos(yaw)) + abs(math.sin(yaw)))
             if water["form_drag_width"] == "projected" else 2.0 * radius)
    mass = rho_i * area * THICKNESS
    # the floe's vertical balance gives its mean submerged depth; valid while not fully under
    assert 0.0 <= f_up < (rho * area * THICKNESS - mass) * g
    submerged = (mass * g + f_up) / (rho * g * area)
    drag = 0.5 * rho * TOW_SPEED ** 2 * (water["skin_drag"] * area
                                         + water["form_drag"] * width * submerged)
    assert resistance == pytest.approx(drag, rel=0.01)


def test_sideways_force_is_small(bow_run):
    _, run = bow_run
    steady = run.time.values > STEADY_FROM
    resistance = float(run.ice_resistance[steady].mean())
    side = run.ice_force_y[steady].values
    assert abs(side.mean()) < 0.01 * resistance
    assert math.sqrt(float(np.mean(side ** 2))) < 0.1 * resistance


# --- with edge-edge contact at the stem (contact.hull_edge_contact, solver/dem/edge_contact.py)
#
# The stem angle phi is FSICR's phi_1, the stem's angle to the waterline (the hull's
# x_stem(z) = FP + (z - T) / tan(phi), 60 deg). The floe's rear top edge crosses the stem
# line and is pushed along their common normal (sin phi, 0, -cos phi): the hull feels
# F_z / F_x = cot(phi) without friction, within the friction cone [cot(phi + atan mu),
# cot(phi - atan mu)] with it. The edge contact lets the floe bob on the stem longer: it
# rides steadily from about 7 s (the old contact: 1.5 s), so these runs last 12 s and
# average over 8 to 12 s.
EDGE_DURATION, EDGE_STEADY_FROM = 12.0, 8.0


def friction_cone(case):
    phi = math.radians(case["ship"]["stem_angle_deg"])
    mu = case["contact"]["friction_ice_hull"]
    return 1.0 / math.tan(phi + math.atan(mu)), 1.0 / math.tan(phi - math.atan(mu))


def buoyancy_reserve(case):
    """rho_w g A (h - draft) (N): the push-down that sinks the level floe to its top face."""
    rho, rho_i = case["water"]["density_kg_m3"], case["ice"]["density_kg_m3"]
    return rho * GRAVITY_M_S2 * SIDE * SIDE * THICKNESS * (1.0 - rho_i / rho)


def predicted_push_down(case, speed, ratio):
    """The steady push-down F_z = ratio D (N) of a floe pushed along square at `speed`: the
    drag D = 1/2 rho U^2 (C_skin A + C_form s_w s) on its side s_w, with the submerged depth
    s = draft + F_z / (rho g A) that the push-down gives (linear in F_z, solved exactly)."""
    water, rho_i = case["water"], case["ice"]["density_kg_m3"]
    rho, area = water["density_kg_m3"], SIDE * SIDE
    q = 0.5 * rho * speed ** 2
    draft = THICKNESS * rho_i / rho
    d0 = q * (water["skin_drag"] * area + water["form_drag"] * SIDE * draft)
    drag = d0 / (1.0 - ratio * q * water["form_drag"] * SIDE / (rho * GRAVITY_M_S2 * area))
    return ratio * drag


@pytest.fixture(scope="module", params=[0.0, 0.1], ids=["mu0", "mu0.1"])
def edge_run(request):
    return tow_case(TOW_SPEED, EDGE_DURATION, hull_edge_contact=True,
                    friction_ice_hull=request.param)


def test_edge_contact_pushes_down_by_the_stem_angle(edge_run):
    """mu = 0: F_z / F_x = cot(phi) within 2 % (measured 0.57735, cot 60 deg 0.57735). mu =
    0.1, the floe held on the stem: inside the friction cone [0.451, 0.719] (measured 0.550).
    The old contact gives 0.018 here: the sampled stem point pushes through the rear face."""
    case, run = edge_run
    steady = run.time.values > EDGE_STEADY_FROM
    ratio = float(run.ice_force_z[steady].mean()) / float(run.ice_resistance[steady].mean())
    if case["contact"]["friction_ice_hull"] == 0.0:
        assert ratio == pytest.approx(1.0 / math.tan(math.radians(case["ship"]["stem_angle_deg"])),
                                      rel=0.02)
    else:
        lo, hi = friction_cone(case)
        assert lo < ratio < hi


def test_edge_contact_floe_stays_afloat_in_front_of_the_stem(edge_run):
    """At 0.3 m/s the predicted push-down (at the cone's upper edge) is 8 % of the buoyancy
    reserve (92 % margin): the floe stays afloat and in front of the stem, touching it at
    every sample, and the resistance is its water drag at the depth the measured push-down
    gives (within 2 %: the bobbing has not quite died out; measured +0.6 % at mu = 0, +0.1 %
    at mu = 0.1)."""
    case, run = edge_run
    _, hi = friction_cone(case)
    assert predicted_push_down(case, TOW_SPEED, hi) < 0.8 * buoyancy_reserve(case)
    steady = run.time.values > EDGE_STEADY_FROM
    assert float(run.hull_contacts[steady].min()) >= 1.0
    snap = run.snapshot_time.values >= EDGE_STEADY_FROM
    on_bow = run.floe_x.values[snap, 0] - np.interp(run.snapshot_time.values[snap], run.time.values,
                                                     run.x0.values)
    stem_x = 0.5 * case["ship"]["lpp_m"]
    draft = THICKNESS * case["ice"]["density_kg_m3"] / case["water"]["density_kg_m3"]
    stem_at_bottom = stem_x - draft / math.tan(math.radians(case["ship"]["stem_angle_deg"]))
    assert np.all(on_bow - 0.5 * SIDE > stem_at_bottom)
    f_up = float(run.ice_force_z[steady].mean())
    water, rho = case["water"], case["water"]["density_kg_m3"]
    submerged = (case["ice"]["density_kg_m3"] * THICKNESS * SIDE * SIDE * GRAVITY_M_S2 + f_up) / (
        rho * GRAVITY_M_S2 * SIDE * SIDE)
    drag = 0.5 * rho * TOW_SPEED ** 2 * (water["skin_drag"] * SIDE * SIDE
                                         + water["form_drag"] * SIDE * submerged)
    assert float(run.ice_resistance[steady].mean()) == pytest.approx(drag, rel=0.02)


@pytest.mark.parametrize("speed, margin", [(0.3, 0.919), (0.7, 0.542), (1.0, 0.017)])
def test_predicted_push_down_against_the_buoyancy_reserve(speed, margin):
    """The steady push-down at the friction cone's upper edge, cot(phi - atan mu) D, against
    the reserve rho_w g A (h - draft) = 7.49 N: margins 92 %, 54 % and 2 % at 0.3, 0.7 and
    1 m/s (hand computation, to 0.005). Only 0.3 m/s is asserted afloat (above). At 0.7
    m/s the steady push would leave 54 %, but the hull meets the floe at rest at 0.7 m/s
    and the impact (not the steady push) takes it under the bow in the first second; at
    1 m/s there is no margin (docs/validation.md, "Stem edge contact")."""
    case = copy.deepcopy(load_study("configs/quick.yaml").cases["V1"])
    _, hi = friction_cone(case)
    got = 1.0 - predicted_push_down(case, speed, hi) / buoyancy_reserve(case)
    assert got == pytest.approx(margin, abs=0.005)
