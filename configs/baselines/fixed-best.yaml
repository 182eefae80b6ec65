# fixed:best: written by `washenv tune --split validation --seed 0` (agents/spin_cycle/cycle_tune.py, tune_baselines) on 2026-12-13.
# Selected on the validation split only; rerun the command rather than editing by hand.
level: 8
selected_on: validation
loads:
- validation-00
- validation-01
- validation-02
- validation-03
- validation-04
- validation-05
- validation-06
- validation-07
seeds:
- 0
- 1
- 2
- 3
- 4
- 5
- 6
- 7
date: '2026-12-13'
command: washenv tune --split validation --seed 0
criterion: lowest mean of column 'headline' (lower is better) over the candidate's
  episodes on split 'validation'; a candidate with any unstable episode is disqualified
  (score null); ties go to the earlier candidate
scores:
  fixed:0: 1.0608333352400094
  fixed:1: 0.9924487822937659
  fixed:2: 0.9106738103455378
  fixed:3: 0.8521850099028316
  fixed:4: 0.7914058510981211
  fixed:5: 0.7202514484207339
  fixed:6: 0.6579762594432548
  fixed:7: 0.5794855088923486
  fixed:8: 0.5301297985750292
  fixed:9: 0.5318998348969262
  fixed:10: 0.5615741605682903
  fixed:11: 0.5787002193388767
