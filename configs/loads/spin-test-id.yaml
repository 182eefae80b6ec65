# SpinControl's in-distribution held-out split: 12 fresh draws from spin-train.yaml (seed
# 20261216, values rounded to 3 decimals), disjoint from spin-validation. Nothing is tuned,
# trained or selected on it; only the harness scores it.
kind: fixed
load: wet
name: spin-test-id
description: 'Twelve fresh draws from spin-train (seed 20261216): the in-distribution held-out split.'
loads:
- dry_mass: 4.687
  rmc0: 0.919
  lumps:
  - {dry_mass: 0.384, radius: 0.192, axial: 0.229, angle_deg: 154.284, release: 1.486}
  - {dry_mass: 0.16, radius: 0.197, axial: 0.647, angle_deg: 10.811, release: 0.539}
  foot_mu: 0.431
  name: spin-test-id-00
- dry_mass: 2.214
  rmc0: 1.229
  lumps:
  - {dry_mass: 0.387, radius: 0.238, axial: -0.414, angle_deg: 203.102, release: 1.487}
  - {dry_mass: 0.152, radius: 0.186, axial: 0.545, angle_deg: 166.874, release: 0.889}
  foot_mu: 0.795
  name: spin-test-id-01
- dry_mass: 3.094
  rmc0: 1.166
  lumps:
  - {dry_mass: 0.351, radius: 0.205, axial: 0.256, angle_deg: 240.678, release: 1.362}
  foot_mu: 0.593
  name: spin-test-id-02
- dry_mass: 6.089
  rmc0: 1.212
  lumps:
  - {dry_mass: 0.361, radius: 0.215, axial: -0.648, angle_deg: 31.394, release: 0.686}
  foot_mu: 0.459
  name: spin-test-id-03
- dry_mass: 5.155
  rmc0: 1.05
  lumps:
  - {dry_mass: 0.459, radius: 0.19, axial: -0.237, angle_deg: 41.157, release: 0.727}
  foot_mu: 0.724
  name: spin-test-id-04
- dry_mass: 3.363
  rmc0: 1.203
  lumps:
  - {dry_mass: 0.31, radius: 0.191, axial: 0.7, angle_deg: 334.002, release: 0.92}
  foot_mu: 0.658
  name: spin-test-id-05
- dry_mass: 6.979
  rmc0: 1.291
  lumps:
  - {dry_mass: 0.316, radius: 0.225, axial: 0.347, angle_deg: 23.033, release: 1.196}
  foot_mu: 0.41
  name: spin-test-id-06
- dry_mass: 2.426
  rmc0: 1.093
  lumps:
  - {dry_mass: 0.454, radius: 0.209, axial: -0.072, angle_deg: 99.224, release: 1.11}
  - {dry_mass: 0.208, radius: 0.238, axial: 0.688, angle_deg: 205.035, release: 0.787}
  foot_mu: 0.392
  name: spin-test-id-07
- dry_mass: 6.117
  rmc0: 1.081
  lumps:
  - {dry_mass: 0.413, radius: 0.197, axial: 0.102, angle_deg: 245.374, release: 0.507}
  - {dry_mass: 0.362, radius: 0.199, axial: 0.409, angle_deg: 108.877, release: 0.872}
  foot_mu: 0.73
  name: spin-test-id-08
- dry_mass: 6.406
  rmc0: 0.919
  lumps:
  - {dry_mass: 0.225, radius: 0.202, axial: 0.038, angle_deg: 220.707, release: 1.235}
  foot_mu: 0.42
  name: spin-test-id-09
- dry_mass: 3.385
  rmc0: 1.29
  lumps:
  - {dry_mass: 0.126, radius: 0.226, axial: 0.61, angle_deg: 327.246, release: 1.141}
  - {dry_mass: 0.155, radius: 0.226, axial: -0.751, angle_deg: 19.281, release: 1.164}
  foot_mu: 0.477
  name: spin-test-id-10
- dry_mass: 5.861
  rmc0: 1.156
  lumps:
  - {dry_mass: 0.413, radius: 0.204, axial: 0.299, angle_deg: 129.118, release: 1.405}
  - {dry_mass: 0.239, radius: 0.193, axial: 0.542, angle_deg: 314.202, release: 0.986}
  foot_mu: 0.353
  name: spin-test-id-11
