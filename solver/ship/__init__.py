"""The ship: hull geometry and hydrostatics, the MMG manoeuvring model (hull, propeller, rudder),
steering, the equations of motion, the open-water calibration and FSICR."""
