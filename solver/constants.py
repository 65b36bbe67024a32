"""Physical constants shared by the DEM and the ship model (SI units)."""

# Standard gravity, exact by definition (3rd CGPM, 1901; ISO 80000-3). The reference study
# states no local value; the same g must act on floes and ship alike.
GRAVITY_M_S2 = 9.80665
