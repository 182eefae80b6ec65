# firmware:first: the first `washenv tune --task spin` on spin-validation (2026-12-17), frozen.
# That tuning searched the redistribution rule and the speed table with the measurement
# fixed at 2 samples to settle and 8 to average; the retune (spin-firmware.yaml) added
# the measurement length to the grid and scored this candidate again, to the last digit.
# Kept as a baseline because the shipped PPO residuals (configs/ppo/spin-residual.yaml)
# are built on it; never rewritten by the tuner.
params:
  measure_steps: 8
  settle_steps: 2
  redistribute_kgm: 0.16
  attempts: 3
  low_kgm: 0.08
  high_kgm: 0.25
  max_rpm: 1400.0
  mid_rpm: 1400.0
  low_rpm: 93.0
selected_on: spin-validation
episodes_per_load: 3
score: 6.333747942490466
date: '2026-12-17'
command: washenv tune --task spin --split spin-validation --seed 0 (before the measurement length joined its grid)
