# Validation loads for train-walk.yaml: a FIXED list of 8 loads drawn once from it, for
# model selection by a config that trains on train-walk. Inside the training support, outside
# the test set (tests/unit/test_load_split.py checks both, and regenerates the draw).
#
# Generated as validation.yaml's loads (same seed 692570, same rounding) with
# load_set("train-walk") in place of load_set("train") and names validation-walk-NN.
#
# Format (washenv.loads.load_set): `kind: fixed` and a list of loads; see validation.yaml.
kind: fixed
name: validation-walk
description: Eight loads drawn from the walking corner of the training distribution (seed 692570), fixed.
loads:
  - {name: validation-walk-00, laundry_mass: 3.819, foot_mu: 0.431,
     lumps: [{mass: 0.694, radius: 0.201, axial: 0.012, angle_deg: 49.5}]}
  - {name: validation-walk-01, laundry_mass: 2.292, foot_mu: 0.482,
     lumps: [{mass: 0.700, radius: 0.215, axial: -0.208, angle_deg: 54.5}]}
  - {name: validation-walk-02, laundry_mass: 2.820, foot_mu: 0.492,
     lumps: [{mass: 0.654, radius: 0.208, axial: 0.155, angle_deg: 8.4}]}
  - {name: validation-walk-03, laundry_mass: 4.736, foot_mu: 0.540,
     lumps: [{mass: 0.712, radius: 0.221, axial: 0.349, angle_deg: 129.5}]}
  - {name: validation-walk-04, laundry_mass: 4.944, foot_mu: 0.484,
     lumps: [{mass: 0.761, radius: 0.239, axial: 0.136, angle_deg: 77.3}]}
  - {name: validation-walk-05, laundry_mass: 3.854, foot_mu: 0.542,
     lumps: [{mass: 0.621, radius: 0.203, axial: -0.164, angle_deg: 19.3}]}
  - {name: validation-walk-06, laundry_mass: 2.291, foot_mu: 0.532,
     lumps: [{mass: 0.735, radius: 0.231, axial: -0.388, angle_deg: 233.2}]}
  - {name: validation-walk-07, laundry_mass: 2.088, foot_mu: 0.515,
     lumps: [{mass: 0.716, radius: 0.204, axial: -0.260, angle_deg: 13.3}]}
