# SpinControl's validation split: 8 fixed draws from spin-train.yaml (seed 2026, values
# rounded to 3 decimals), written once by the snippet in docs/spin-control.md. Baselines are
# tuned and PPO checkpoints selected on these loads only; disjoint from spin-test-id
# (tests/unit/test_load_split.py).
kind: fixed
load: wet
name: spin-validation
description: 'Eight fixed draws from spin-train (seed 2026): what baselines are tuned and checkpoints
  selected on.'
loads:
- dry_mass: 2.895
  rmc0: 1.156
  lumps:
  - {dry_mass: 0.285, radius: 0.201, axial: 0.465, angle_deg: 325.852, release: 0.677}
  foot_mu: 0.644
  name: spin-validation-00
- dry_mass: 3.492
  rmc0: 1.287
  lumps:
  - {dry_mass: 0.56, radius: 0.218, axial: 0.404, angle_deg: 185.455, release: 1.326}
  foot_mu: 0.552
  name: spin-validation-01
- dry_mass: 3.694
  rmc0: 1.011
  lumps:
  - {dry_mass: 0.363, radius: 0.206, axial: 0.261, angle_deg: 4.623, release: 0.948}
  foot_mu: 0.514
  name: spin-validation-02
- dry_mass: 2.977
  rmc0: 1.138
  lumps:
  - {dry_mass: 0.318, radius: 0.198, axial: -0.465, angle_deg: 314.865, release: 1.297}
  foot_mu: 0.623
  name: spin-validation-03
- dry_mass: 3.726
  rmc0: 1.279
  lumps:
  - {dry_mass: 0.316, radius: 0.234, axial: -0.289, angle_deg: 250.558, release: 0.814}
  - {dry_mass: 0.231, radius: 0.222, axial: -0.435, angle_deg: 177.52, release: 1.08}
  foot_mu: 0.435
  name: spin-validation-04
- dry_mass: 5.656
  rmc0: 1.119
  lumps:
  - {dry_mass: 0.411, radius: 0.202, axial: -0.128, angle_deg: 178.139, release: 0.97}
  - {dry_mass: 0.438, radius: 0.215, axial: -0.134, angle_deg: 0.649, release: 1.294}
  foot_mu: 0.584
  name: spin-validation-05
- dry_mass: 3.633
  rmc0: 1.1
  lumps:
  - {dry_mass: 0.552, radius: 0.239, axial: -0.706, angle_deg: 128.963, release: 1.23}
  foot_mu: 0.491
  name: spin-validation-06
- dry_mass: 4.835
  rmc0: 1.067
  lumps:
  - {dry_mass: 0.487, radius: 0.238, axial: 0.621, angle_deg: 223.537, release: 0.66}
  foot_mu: 0.776
  name: spin-validation-07
