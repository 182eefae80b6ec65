# The headline score, version 1: FROZEN. Any change is a new version (a new file), never
# an edit of this one: results and trained agents refer to it by name.
#
#   headline = w_floor  * floor_force_rms_n / floor_force_ref_n
#            + w_walk   * slip_mm           / walk_tolerance_mm
#            + w_strike * strike_impulse_ns / strike_impulse_ref_ns
#
# Lower is better; every term is >= 0 and every reference is > 0.
# - floor_force_rms_n: RMS over the whole spin profile (every physics step) of the
#   dynamic floor reaction vector (the four feet's total reaction minus the static weight).
# - slip_mm: the feet's mean sliding path over the whole profile (walking).
# - strike_impulse_ns: the integral of the bump-stop force (tub strikes).
# floor_force_ref_n is the uncontrolled machine's (level 0 held) mean floor_force_rms_n
# on the validation split, measured by the command below; the walking tolerance is a few
# mm of foot slip; the strike reference is the impulse of one moderate strike of the
# 45 kg suspended unit at about 0.3 m/s with restitution 0.5 ((1 + e) m v = 20 N s).
name: headline-v1
floor_force_ref_n: 162.641
walk_tolerance_mm: 5.0
strike_impulse_ref_ns: 20.0
weights: {floor: 1.0, walk: 1.0, strike: 1.0}
provenance:
  measured_on: validation
  policy: uncontrolled
  seeds: 0..7
  per_load_n: [154.64, 164.09, 149.55, 168.70, 186.64, 135.93, 179.85, 161.71]
  date: 2026-12-13
  command: washenv tune --split validation --seed 0
