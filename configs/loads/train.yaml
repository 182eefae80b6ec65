# Training load distribution: what an agent may see while it learns.
#
# Format (washenv.loads.load_set): `kind: distribution` and one entry per feature under
# `features`. A real feature is uniform on [lower, upper] with a `default` (the midpoint
# if omitted); `period` makes it circular (angles). `n_lumps` is a choice feature
# (each choice equally likely). Every lump of a load draws its mass, radius, axial
# position and angle independently. Units: kg, m, deg; axial runs -1 (back) .. +1 (front).
#
# The support of this distribution (every feature within its bounds) is what
# configs/loads/test.yaml stays outside of, in at least one feature per test load
# (tests/unit/test_load_split.py checks it). Ranges sit in the middle of the literature's
# (shared/design/plant.md: laundry 0-7 kg, unbalance 0.1-1.5 kg, foot mu 0.3-0.8).
kind: distribution
name: train
description: >-
  One lump of 0.3-0.8 kg at 0.16-0.24 m in the middle half of the drum, at any angle,
  on 2-5 kg of evenly spread laundry; foot friction 0.4-0.7.
features:
  laundry_mass:   {lower: 2.0, upper: 5.0, default: 4.0}
  n_lumps:        {choices: [1], default: 1}
  lump_mass:      {lower: 0.3, upper: 0.8, default: 0.5}
  lump_radius:    {lower: 0.16, upper: 0.24, default: 0.22}
  lump_axial:     {lower: -0.5, upper: 0.5, default: 0.0}
  lump_angle_deg: {lower: 0.0, upper: 360.0, default: 0.0, period: 360.0}
  foot_mu:        {lower: 0.4, upper: 0.7, default: 0.5}
