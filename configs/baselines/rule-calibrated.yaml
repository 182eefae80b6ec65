# rule:calibrated: written by `washenv tune --split validation --seed 0` (agents/spin_cycle/cycle_tune.py, tune_baselines) on 2026-12-13.
# Selected on the validation split only; rerun the command rather than editing by hand.
bin_width: 0.0382528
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
criterion: 'bin_width = (percentile 95 of the positive G of the uncontrolled machine
  (level 0 held) over every step of every load of split ''validation'') / 11, so that
  its G spans all 12 Table 1 levels; scores: the criterion ''headline'' of the calibrated
  and of the paper''s rule, for the record'
g_percentile: 95.0
g_positive_count: 416
g_count: 800
scores:
  rule:bin=0.0382528: 0.9825575157608859
  rule: 1.0608333352400094
