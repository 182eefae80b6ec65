# The walking corner of the training distribution, for configs that learn from the
# ground-truth walk penalty (reward `walk` or `combined`; no shipped config uses it).
#
# Why: a penalty teaches only where it is paid. On the full training distribution
# (train.yaml) the machine walks more than 1 mm in about 1 episode in 5, by a few mm
# (20 draws, level 0 or 8 held: mean slip 0.6 / 2.0 mm); on this corner about 1 in 2,
# by up to 27 mm (mean 3.0 / 5.2 mm): heavy lumps at a large radius on a slippery floor.
#
# Every feature's range lies inside train.yaml's, so this support is a subset of the
# training support and every test load lies outside it as well (tests/unit/test_load_split.py).
#
# Format: as train.yaml (washenv.loads.load_set, `kind: distribution`).
kind: distribution
name: train-walk
description: >-
  The walking corner of the training support: one lump of 0.6-0.8 kg at 0.20-0.24 m in
  the middle half of the drum, at any angle, on 2-5 kg of laundry; foot friction 0.4-0.55.
features:
  laundry_mass:   {lower: 2.0, upper: 5.0, default: 4.0}
  n_lumps:        {choices: [1], default: 1}
  lump_mass:      {lower: 0.6, upper: 0.8, default: 0.7}
  lump_radius:    {lower: 0.20, upper: 0.24, default: 0.22}
  lump_axial:     {lower: -0.5, upper: 0.5, default: 0.0}
  lump_angle_deg: {lower: 0.0, upper: 360.0, default: 0.0, period: 360.0}
  foot_mu:        {lower: 0.4, upper: 0.55, default: 0.45}
