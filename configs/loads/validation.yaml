# Validation loads: a FIXED list of 8 loads drawn once from the training distribution
# (configs/loads/train.yaml), for periodic evaluation during training (model selection,
# early stopping). Never the test set: every load here lies inside the training support,
# every test load outside it (tests/unit/test_load_split.py checks both).
#
# Generated with seed 692570 (the paper's article number), values rounded to 3 decimals
# (angles to 0.1 deg), by:
#   from washenv.loads import load_set
#   for i, ld in enumerate(load_set("train").loads_for(8, seed=692570)):
#       lp = ld.lumps[0]
#       print(f"  - {{name: validation-{i:02d}, laundry_mass: {ld.laundry_mass:.3f}, "
#             f"foot_mu: {ld.foot_mu:.3f},\n     lumps: [{{mass: {lp.mass:.3f}, "
#             f"radius: {lp.radius:.3f}, axial: {lp.axial:.3f}, angle_deg: {lp.angle_deg:.1f}}}]}}")
# tests/unit/test_load_split.py regenerates the list and compares, so a change to train.yaml or
# to the sampler that would silently change these loads fails a test; regenerate then.
#
# Format (washenv.loads.load_set): `kind: fixed` and a list of loads; each load has a
# unique `name`, `laundry_mass` (kg), optional `foot_mu` (null = machine default 0.5)
# and 1-4 `lumps` with mass (kg), radius (m), axial (-1 back .. +1 front), angle_deg.
kind: fixed
name: validation
description: Eight loads drawn from the training distribution (seed 692570), fixed.
loads:
  - {name: validation-00, laundry_mass: 3.819, foot_mu: 0.461,
     lumps: [{mass: 0.535, radius: 0.162, axial: 0.012, angle_deg: 49.5}]}
  - {name: validation-01, laundry_mass: 2.292, foot_mu: 0.563,
     lumps: [{mass: 0.549, radius: 0.190, axial: -0.208, angle_deg: 54.5}]}
  - {name: validation-02, laundry_mass: 2.820, foot_mu: 0.585,
     lumps: [{mass: 0.436, radius: 0.176, axial: 0.155, angle_deg: 8.4}]}
  - {name: validation-03, laundry_mass: 4.736, foot_mu: 0.681,
     lumps: [{mass: 0.581, radius: 0.203, axial: 0.349, angle_deg: 129.5}]}
  - {name: validation-04, laundry_mass: 4.944, foot_mu: 0.568,
     lumps: [{mass: 0.703, radius: 0.238, axial: 0.136, angle_deg: 77.3}]}
  - {name: validation-05, laundry_mass: 3.854, foot_mu: 0.684,
     lumps: [{mass: 0.352, radius: 0.166, axial: -0.164, angle_deg: 19.3}]}
  - {name: validation-06, laundry_mass: 2.291, foot_mu: 0.664,
     lumps: [{mass: 0.638, radius: 0.222, axial: -0.388, angle_deg: 233.2}]}
  - {name: validation-07, laundry_mass: 2.088, foot_mu: 0.630,
     lumps: [{mass: 0.589, radius: 0.168, axial: -0.260, angle_deg: 13.3}]}
