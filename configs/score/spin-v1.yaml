# SpinControl's task score, version 1: FROZEN once calibrated (before any agent trains on
# it). Any change is a new version (a new file), never an edit of this one.
#
#   spin = w_extraction * (rmc_end - rmc_ref) / rmc_scale
#        + w_floor      * floor_force_rms_n / floor_force_ref_n
#        + w_walk       * slip_mm           / walk_tolerance_mm
#        + w_strike     * strike_impulse_ns / strike_impulse_ref_ns
#
# Lower is better; every term is >= 0 and every reference is > 0.
# - rmc_end: the laundry's remaining moisture content (kg water / kg dry) when the time
#   budget ends (washenv.spin.water). rmc_ref = 0.35 is cotton's mechanical limit
#   (Denton 1974: 30-40 %), which no spin reaches, so the term is the extraction
#   shortfall against it; rmc_scale = 0.05 is five points of RMC, about half an EU
#   energy-label class (A < 45 %, B 45-54 %, C 54-63 %).
# - floor_force_rms_n, slip_mm, strike_impulse_ns: the headline score's ground truth
#   (configs/score/headline-v1.yaml) over the whole budget; the walking tolerance and
#   the strike reference are headline-v1's. floor_force_ref_n is the `full` baseline's
#   (straight to top speed) mean floor force RMS on spin-validation, measured by the
#   command in the provenance.
# - A catastrophe (the cabinet tipped over, the simulation unstable) ends the episode
#   with rmc_end = the load's initial RMC (the cycle failed: the laundry comes out as
#   wet as it went in) and adds catastrophe_charge = 1000: more than any whole spin scores
#   on its own terms, so failing early never pays.
name: spin-v1
rmc_ref: 0.35
rmc_scale: 0.05
floor_force_ref_n: 105.492
walk_tolerance_mm: 5.0
strike_impulse_ref_ns: 20.0
catastrophe_charge: 1000.0
weights: {extraction: 1.0, floor: 1.0, walk: 1.0, strike: 1.0}
provenance:
  measured_on: spin-validation
  policy: full
  episodes: 24
  seeds: 0..23
  per_episode_n: [80.9, 143.5, 90.3, 82.4, 127.0, 18.6, 161.2, 140.0, 80.9, 143.5, 90.3, 82.4, 127.0, 18.6, 161.2, 140.0, 80.9, 143.5, 90.3, 82.4, 127.0, 18.6, 161.2, 140.0]
  date: 2026-12-17
  command: washenv tune --task spin --split spin-validation --seed 0
