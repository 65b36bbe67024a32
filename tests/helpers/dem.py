"""The DEM tests' devices, still water and reference floe (5 cm of 900 kg/m3 ice in
997 kg/m3 water)."""

import warp as wp

from solver.constants import GRAVITY_M_S2
from solver.dem import WaterSettings

wp.config.quiet = True
DEVICES = ["cpu"] + (["cuda:0"] if wp.is_cuda_available() else [])
STILL = WaterSettings(form_drag=0.0, skin_drag=0.0, heave_drag=0.0)
H, RHO_I, RHO_W, G = 0.05, 900.0, 997.0, GRAVITY_M_S2
Z_EQ = 0.5 * H - H * RHO_I / RHO_W  # centroid height of a floe floating level
