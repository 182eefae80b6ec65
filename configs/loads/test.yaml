# Test loads: a FIXED list of 12 unseen loads, the benchmark's default evaluation set
# (what the README's main command evaluates). Every load lies OUTSIDE the training
# distribution's support (configs/loads/train.yaml: one lump, laundry 2-5 kg, lump
# 0.3-0.8 kg at 0.16-0.24 m, axial -0.5..0.5, foot mu 0.4-0.7) in at least one feature,
# named in its comment; tests/unit/test_load_split.py checks it. Everything else is nominal
# (4 kg laundry, lump at 0.22 m in the middle of the drum, machine-default foot mu 0.5),
# so each load isolates one kind of extrapolation; heavy-front-1.2kg combines two.
# Every load is individually plausible: lumps within the 0.24 m drum radius, unbalance
# 0.15-1.4 kg and laundry 0.5-6.5 kg within the literature's 0.1-1.5 kg and 0-7 kg
# (shared/design/plant.md), foot mu 0.3 (smooth vinyl) to 0.85 (rubber mat).
#
# Format (washenv.loads.load_set): `kind: fixed` and a list of loads; each load has a
# unique `name`, `laundry_mass` (kg), optional `foot_mu` (null = machine default 0.5)
# and 1-4 `lumps` with mass (kg), radius (m), axial (-1 back .. +1 front), angle_deg.
kind: fixed
name: test
description: Twelve fixed loads, each outside the training support in at least one feature.
loads:
  # lump_mass above 0.8 kg: a heavy lump (a wet bath towel bunched in one place).
  - name: heavy-1.0kg
    laundry_mass: 4.0
    foot_mu: null
    lumps: [{mass: 1.0, radius: 0.22, axial: 0.0, angle_deg: 0.0}]
  - name: heavy-1.4kg
    laundry_mass: 4.0
    foot_mu: null
    lumps: [{mass: 1.4, radius: 0.22, axial: 0.0, angle_deg: 0.0}]
  # lump_mass below 0.3 kg: a nearly balanced load.
  - name: light-0.15kg
    laundry_mass: 4.0
    foot_mu: null
    lumps: [{mass: 0.15, radius: 0.22, axial: 0.0, angle_deg: 0.0}]
  # lump_axial beyond -0.5 / +0.5: the lump at the back wall or against the door.
  - name: rear-0.9
    laundry_mass: 4.0
    foot_mu: null
    lumps: [{mass: 0.5, radius: 0.22, axial: -0.9, angle_deg: 0.0}]
  - name: front-0.9
    laundry_mass: 4.0
    foot_mu: null
    lumps: [{mass: 0.5, radius: 0.22, axial: 0.9, angle_deg: 0.0}]
  # n_lumps = 2 (training has one). Opposed: front and back lumps 180 deg apart, a pure
  # couple unbalance (no static unbalance, a rocking moment about the vertical and
  # lateral axes). Adjacent: two lumps 40 deg apart, a static unbalance of about 0.75 kg.
  - name: two-lumps-opposed
    laundry_mass: 4.0
    foot_mu: null
    lumps:
      - {mass: 0.5, radius: 0.22, axial: 0.4, angle_deg: 0.0}
      - {mass: 0.5, radius: 0.22, axial: -0.4, angle_deg: 180.0}
  - name: two-lumps-adjacent
    laundry_mass: 4.0
    foot_mu: null
    lumps:
      - {mass: 0.4, radius: 0.22, axial: 0.3, angle_deg: 0.0}
      - {mass: 0.4, radius: 0.22, axial: -0.3, angle_deg: 40.0}
  # laundry_mass below 2 kg: a nearly empty drum, a light and lively suspended unit.
  - name: laundry-0.5kg
    laundry_mass: 0.5
    foot_mu: null
    lumps: [{mass: 0.4, radius: 0.22, axial: 0.0, angle_deg: 0.0}]
  # laundry_mass above 5 kg: near the 7 kg capacity (6.5 kg + 0.5 kg lump = 7 kg).
  - name: laundry-6.5kg
    laundry_mass: 6.5
    foot_mu: null
    lumps: [{mass: 0.5, radius: 0.22, axial: 0.0, angle_deg: 0.0}]
  # foot_mu outside 0.4-0.7: a slippery floor (walking starts early) and a grippy one.
  - name: floor-mu-0.30
    laundry_mass: 4.0
    foot_mu: 0.3
    lumps: [{mass: 0.5, radius: 0.22, axial: 0.0, angle_deg: 0.0}]
  - name: floor-mu-0.85
    laundry_mass: 4.0
    foot_mu: 0.85
    lumps: [{mass: 0.5, radius: 0.22, axial: 0.0, angle_deg: 0.0}]
  # lump_mass and lump_axial: a heavy lump against the door, where the paper's model
  # says walking starts (the front feet carry the unbalance).
  - name: heavy-front-1.2kg
    laundry_mass: 4.0
    foot_mu: null
    lumps: [{mass: 1.2, radius: 0.22, axial: 0.9, angle_deg: 0.0}]
