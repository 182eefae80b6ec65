# In-distribution test loads: a FIXED list of 12 loads drawn once from the training
# distribution (configs/loads/train.yaml), held out like the test set: never used for
# training, model selection or baseline tuning (agents/spin_cycle/cycle_tune.py refuses any split whose
# name starts with "test"). Unlike configs/loads/test.yaml, every load here lies INSIDE
# the training support; none coincides with a validation or a test load
# (tests/unit/test_load_split.py checks all three), so it measures generalisation to fresh draws
# of the training distribution, not extrapolation.
#
# Generated with seed 20150692 (disjoint from validation's 692570), values rounded to
# 3 decimals (angles to 0.1 deg), by:
#   from washenv.loads import load_set
#   for i, ld in enumerate(load_set("train").loads_for(12, seed=20150692)):
#       lp = ld.lumps[0]
#       print(f"  - {{name: test-id-{i:02d}, laundry_mass: {ld.laundry_mass:.3f}, "
#             f"foot_mu: {ld.foot_mu:.3f},\n     lumps: [{{mass: {lp.mass:.3f}, "
#             f"radius: {lp.radius:.3f}, axial: {lp.axial:.3f}, angle_deg: {lp.angle_deg:.1f}}}]}}")
# tests/unit/test_load_split.py regenerates the list and compares, so a change to train.yaml or
# to the sampler that would silently change these loads fails a test; regenerate then.
#
# Format (washenv.loads.load_set): `kind: fixed` and a list of loads; each load has a
# unique `name`, `laundry_mass` (kg), optional `foot_mu` (null = machine default 0.5)
# and 1-4 `lumps` with mass (kg), radius (m), axial (-1 back .. +1 front), angle_deg.
kind: fixed
name: test-id
description: Twelve held-out loads drawn from the training distribution (seed 20150692), fixed.
loads:
  - {name: test-id-00, laundry_mass: 2.177, foot_mu: 0.607,
     lumps: [{mass: 0.559, radius: 0.176, axial: 0.274, angle_deg: 7.6}]}
  - {name: test-id-01, laundry_mass: 2.928, foot_mu: 0.569,
     lumps: [{mass: 0.695, radius: 0.206, axial: -0.347, angle_deg: 273.3}]}
  - {name: test-id-02, laundry_mass: 4.468, foot_mu: 0.511,
     lumps: [{mass: 0.577, radius: 0.204, axial: 0.333, angle_deg: 190.4}]}
  - {name: test-id-03, laundry_mass: 3.823, foot_mu: 0.409,
     lumps: [{mass: 0.327, radius: 0.224, axial: -0.333, angle_deg: 68.8}]}
  - {name: test-id-04, laundry_mass: 4.929, foot_mu: 0.481,
     lumps: [{mass: 0.749, radius: 0.234, axial: 0.389, angle_deg: 350.4}]}
  - {name: test-id-05, laundry_mass: 3.190, foot_mu: 0.638,
     lumps: [{mass: 0.652, radius: 0.231, axial: -0.379, angle_deg: 22.6}]}
  - {name: test-id-06, laundry_mass: 3.336, foot_mu: 0.440,
     lumps: [{mass: 0.672, radius: 0.182, axial: 0.029, angle_deg: 343.9}]}
  - {name: test-id-07, laundry_mass: 3.900, foot_mu: 0.510,
     lumps: [{mass: 0.491, radius: 0.236, axial: -0.335, angle_deg: 91.8}]}
  - {name: test-id-08, laundry_mass: 4.109, foot_mu: 0.433,
     lumps: [{mass: 0.339, radius: 0.201, axial: 0.348, angle_deg: 17.1}]}
  - {name: test-id-09, laundry_mass: 3.925, foot_mu: 0.440,
     lumps: [{mass: 0.790, radius: 0.234, axial: 0.008, angle_deg: 117.0}]}
  - {name: test-id-10, laundry_mass: 3.671, foot_mu: 0.647,
     lumps: [{mass: 0.669, radius: 0.182, axial: 0.054, angle_deg: 178.3}]}
  - {name: test-id-11, laundry_mass: 4.834, foot_mu: 0.434,
     lumps: [{mass: 0.721, radius: 0.202, axial: 0.386, angle_deg: 54.8}]}
