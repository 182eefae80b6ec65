# SpinControl's task score, version 2 (washenv/SpinControl-v1): FROZEN before any agent
# trains on SpinControl-v1. Any change is a new version (a new file), never an edit.
#
#   spin = w_extraction * (rmc_end - rmc_ref) / rmc_scale
#        + w_floor      * floor_force_rms_n / floor_force_ref_n
#        + w_walk       * slip_mm           / walk_tolerance_mm
#        + w_strike     * strike_impulse_ns / strike_impulse_ref_ns
#
# Lower is better; every term is >= 0 and every reference is > 0. The terms and the
# references are spin-v1's (SpinControl-v0's score):
# - rmc_end: the laundry's remaining moisture content (kg water / kg dry) when the time
#   budget ends (washenv.laundry.wet_laundry). rmc_ref = 0.35 is cotton's mechanical limit
#   (Denton 1974: 30-40 %), which no spin reaches, so the term is the extraction
#   shortfall against it; rmc_scale = 0.05 is five points of RMC, about half an EU
#   energy-label class (A < 45 %, B 45-54 %, C 54-63 %).
# - floor_force_rms_n, slip_mm, strike_impulse_ns: the headline score's ground truth
#   (configs/score/headline-v1.yaml) over the whole budget; the walking tolerance and the
#   strike reference are headline-v1's. floor_force_ref_n = 105.492 N is spin-v1's: the
#   `full` baseline's mean floor force RMS on SpinControl-v0's spin-validation, measured
#   by `washenv tune --task spin --split spin-validation --seed 0` on 2026-12-17 (24
#   episodes, seeds 0..23), kept so that the floor term means what it meant.
#
# What spin-v2 adds: limits, and a charge that exceeds by construction every whole spin.
# Past a limit the spin ends (terminated) as a catastrophe, with rmc_end = the load's
# initial RMC (the cycle failed: the laundry comes out as wet as it went in), and the
# charge is added to the terms so far.
# - slip_mm 50: the feet's mean sliding path. A washer is given about 1.5-2 in (38-50 mm)
#   beside its neighbours and walls (installation guides); a machine that walks mostly
#   one way has closed that gap, pulled on its hoses and its cord, by 50 mm of sliding.
#   Ten walking tolerances.
# - floor_force_rms_n 500: the floor force RMS over the whole budget, checked every step
#   as the RMS so far over the whole budget's physics steps (it only grows). 4.7 times the
#   reference; more than twice the worst whole spin of SpinControl-v0's three committed
#   splits that stayed within 50 mm of walking (225 N). A floor that has taken that
#   dose has been shaken past any machine's specification.
# - strike_impulse_ns 100: the bump stop's total impulse, five reference strikes: a tub
#   that keeps knocking on its stop damages itself; firmware stops such a spin.
# - rmc0 3.0: the wettest load the env takes (washenv.loads.wet.WetLoad's bound), so no
#   spin ends with more extraction shortfall than (3.0 - 0.35) / 0.05 = 53.
# A spin that runs its whole budget is within every limit at its end (the three running
# totals never fall), so its score is at most, every term at its limit:
#   53.0 + 500 / 105.492 + 50 / 5 + 100 / 20 = 72.74 = bound (checked when loaded)
# and catastrophe_charge = 100 exceeds it: a catastrophe scores above every whole spin
# whenever it happens, so failing early never pays.
name: spin-v2
rmc_ref: 0.35
rmc_scale: 0.05
floor_force_ref_n: 105.492
walk_tolerance_mm: 5.0
strike_impulse_ref_ns: 20.0
weights: {extraction: 1.0, floor: 1.0, walk: 1.0, strike: 1.0}
limits: {rmc0: 3.0, floor_force_rms_n: 500.0, slip_mm: 50.0, strike_impulse_ns: 100.0}
bound: 72.74
catastrophe_charge: 100.0
provenance:
  floor_force_ref_n: spin-v1's (configs/score/spin-v1.yaml, removed with SpinControl-v0)
  measured_on: spin-validation (SpinControl-v0's 8 loads)
  policy: full
  episodes: 24
  seeds: 0..23
  date: 2026-12-17
  frozen: 2026-12-22
