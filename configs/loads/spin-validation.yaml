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
- dry_mass: 3.305
  rmc0: 1.156
  lumps:
  - {dry_mass: 0.354, radius: 0.214, axial: 0.523, angle_deg: 325.852, release: 0.677}
  foot_mu: 0.561
  name: spin-validation-00
- dry_mass: 3.842
  rmc0: 1.287
  lumps:
  - {dry_mass: 0.656, radius: 0.225, axial: 0.455, angle_deg: 185.455, release: 1.326}
  foot_mu: 0.479
  name: spin-validation-01
- dry_mass: 4.025
  rmc0: 1.011
  lumps:
  - {dry_mass: 0.439, radius: 0.217, axial: 0.294, angle_deg: 4.623, release: 0.948}
  foot_mu: 0.446
  name: spin-validation-02
- dry_mass: 3.379
  rmc0: 1.138
  lumps:
  - {dry_mass: 0.389, radius: 0.212, axial: -0.523, angle_deg: 314.865, release: 1.297}
  foot_mu: 0.543
  name: spin-validation-03
- dry_mass: 4.053
  rmc0: 1.279
  lumps:
  - {dry_mass: 0.388, radius: 0.236, axial: -0.325, angle_deg: 250.558, release: 0.814}
  - {dry_mass: 0.294, radius: 0.228, axial: -0.49, angle_deg: 177.52, release: 1.08}
  foot_mu: 0.376
  name: spin-validation-04
- dry_mass: 5.791
  rmc0: 1.119
  lumps:
  - {dry_mass: 0.492, radius: 0.215, axial: -0.144, angle_deg: 178.139, release: 0.97}
  - {dry_mass: 0.522, radius: 0.223, axial: -0.151, angle_deg: 0.649, release: 1.294}
  foot_mu: 0.508
  name: spin-validation-05
- dry_mass: 3.969
  rmc0: 1.1
  lumps:
  - {dry_mass: 0.648, radius: 0.24, axial: -0.794, angle_deg: 128.963, release: 1.23}
  foot_mu: 0.426
  name: spin-validation-06
- dry_mass: 5.052
  rmc0: 1.067
  lumps:
  - {dry_mass: 0.576, radius: 0.238, axial: 0.699, angle_deg: 223.537, release: 0.66}
  foot_mu: 0.679
  name: spin-validation-07
