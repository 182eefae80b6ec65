# The paper's case (Yalcin & Erol 2015) as one load, read physically.
#
# The paper's m_d = 10 kg at r_d = 0.2 m (Table 2) is the laundry of its 7 kg-capacity
# machine, not a lumped unbalance: 10 kg at 0.2 m and 900 rpm would be a 17.8 kN force
# (shared/design/paper-notes.md). Our reading:
# - laundry_mass 7.0 kg: the machine's rated capacity, spread evenly over the drum
#   (it adds drum mass and inertia, no unbalance). The paper's 10 kg may include the
#   water still in the laundry at the start of the spin; we keep the rated capacity.
# - one lump of 0.5 kg (the literature's typical unbalance, shared/design/plant.md:
#   0.1-1.5 kg) at r = 0.2 m, the paper's r_d (inside our 0.24 m drum: laundry lies
#   against the wall with some thickness).
# - axial 0.47: the paper puts the load at depth x2 = 0.34 m from the back feet with
#   feet d = 0.54 m apart, i.e. 0.07 m in front of the feet's centre (x2 > d/2, so the
#   front feet carry more load and walking starts there); over our drum's half length
#   of 0.15 m that is 0.07 / 0.15 = 0.47.
# - angle 0 (at t = 0; the drum turns through every angle anyway).
# - foot_mu null: the machine's default 0.5. The paper's n = 5 is an input of its index
#   (eq. 19), not a real foot friction coefficient (0.3-0.8).
# It lies outside the training support (laundry 7 kg > 5 kg).
#
# Format (washenv.loads.load_set): `kind: fixed` and a list of loads; each load has a
# unique `name`, `laundry_mass` (kg), optional `foot_mu` (null = machine default 0.5)
# and 1-4 `lumps` with mass (kg), radius (m), axial (-1 back .. +1 front), angle_deg.
kind: fixed
name: paper
description: 7 kg laundry at capacity plus a 0.5 kg lump at the paper's r_d = 0.2 m.
loads:
  - name: paper-7kg-laundry-0.5kg-lump
    laundry_mass: 7.0
    foot_mu: null
    lumps: [{mass: 0.5, radius: 0.2, axial: 0.47, angle_deg: 0.0}]
