# SpinControl's in-distribution held-out split: 12 fresh draws from spin-train.yaml (seed
# 20261216, values rounded to 3 decimals), disjoint from spin-validation. Nothing is tuned,
# trained or selected on it; only the harness scores it.
kind: fixed
load: wet
name: spin-test-id
description: 'Twelve fresh draws from spin-train (seed 20261216): the in-distribution held-out split.'
loads:
- dry_mass: 4.918
  rmc0: 0.919
  lumps:
  - {dry_mass: 0.462, radius: 0.208, axial: 0.258, angle_deg: 154.284, release: 1.486}
  - {dry_mass: 0.216, radius: 0.212, axial: 0.728, angle_deg: 10.811, release: 0.539}
  foot_mu: 0.372
  name: spin-test-id-00
- dry_mass: 2.693
  rmc0: 1.229
  lumps:
  - {dry_mass: 0.466, radius: 0.239, axial: -0.465, angle_deg: 203.102, release: 1.487}
  - {dry_mass: 0.207, radius: 0.204, axial: 0.613, angle_deg: 166.874, release: 0.889}
  foot_mu: 0.695
  name: spin-test-id-01
- dry_mass: 3.485
  rmc0: 1.166
  lumps:
  - {dry_mass: 0.426, radius: 0.217, axial: 0.288, angle_deg: 240.678, release: 1.362}
  foot_mu: 0.516
  name: spin-test-id-02
- dry_mass: 6.18
  rmc0: 1.212
  lumps:
  - {dry_mass: 0.437, radius: 0.223, axial: -0.729, angle_deg: 31.394, release: 0.686}
  foot_mu: 0.397
  name: spin-test-id-03
- dry_mass: 5.339
  rmc0: 1.05
  lumps:
  - {dry_mass: 0.544, radius: 0.206, axial: -0.267, angle_deg: 41.157, release: 0.727}
  foot_mu: 0.632
  name: spin-test-id-04
- dry_mass: 3.727
  rmc0: 1.203
  lumps:
  - {dry_mass: 0.381, radius: 0.207, axial: 0.788, angle_deg: 334.002, release: 0.92}
  foot_mu: 0.574
  name: spin-test-id-05
- dry_mass: 6.981
  rmc0: 1.291
  lumps:
  - {dry_mass: 0.388, radius: 0.23, axial: 0.391, angle_deg: 23.033, release: 1.196}
  foot_mu: 0.353
  name: spin-test-id-06
- dry_mass: 2.883
  rmc0: 1.093
  lumps:
  - {dry_mass: 0.539, radius: 0.219, axial: -0.081, angle_deg: 99.224, release: 1.11}
  - {dry_mass: 0.269, radius: 0.239, axial: 0.774, angle_deg: 205.035, release: 0.787}
  foot_mu: 0.337
  name: spin-test-id-07
- dry_mass: 6.205
  rmc0: 1.081
  lumps:
  - {dry_mass: 0.495, radius: 0.211, axial: 0.115, angle_deg: 245.374, release: 0.507}
  - {dry_mass: 0.438, radius: 0.213, axial: 0.46, angle_deg: 108.877, release: 0.872}
  foot_mu: 0.638
  name: spin-test-id-08
- dry_mass: 6.466
  rmc0: 0.919
  lumps:
  - {dry_mass: 0.287, radius: 0.215, axial: 0.043, angle_deg: 220.707, release: 1.235}
  foot_mu: 0.362
  name: spin-test-id-09
- dry_mass: 3.746
  rmc0: 1.29
  lumps:
  - {dry_mass: 0.179, radius: 0.23, axial: 0.686, angle_deg: 327.246, release: 1.141}
  - {dry_mass: 0.21, radius: 0.23, axial: -0.844, angle_deg: 19.281, release: 1.164}
  foot_mu: 0.413
  name: spin-test-id-10
- dry_mass: 5.975
  rmc0: 1.156
  lumps:
  - {dry_mass: 0.494, radius: 0.216, axial: 0.336, angle_deg: 129.118, release: 1.405}
  - {dry_mass: 0.303, radius: 0.208, axial: 0.61, angle_deg: 314.202, release: 0.986}
  foot_mu: 0.302
  name: spin-test-id-11
