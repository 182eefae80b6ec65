# cap:best: written by `washenv tune --task spin --split spin-validation --seed 0` (agents/spin_control/control_tune.py) on 2026-12-22.
# Selected on the spin-validation split only; rerun the command rather than editing by hand.
cap_rpm: 93.0
selected_on: spin-validation
loads:
- spin-validation-00
- spin-validation-01
- spin-validation-02
- spin-validation-03
- spin-validation-04
- spin-validation-05
- spin-validation-06
- spin-validation-07
- spin-validation-08
- spin-validation-09
- spin-validation-10
- spin-validation-11
- spin-validation-12
- spin-validation-13
- spin-validation-14
- spin-validation-15
- spin-validation-16
- spin-validation-17
- spin-validation-18
- spin-validation-19
- spin-validation-20
- spin-validation-21
- spin-validation-22
- spin-validation-23
- spin-validation-24
- spin-validation-25
- spin-validation-26
- spin-validation-27
- spin-validation-28
- spin-validation-29
- spin-validation-30
- spin-validation-31
- spin-validation-32
- spin-validation-33
- spin-validation-34
- spin-validation-35
- spin-validation-36
- spin-validation-37
- spin-validation-38
- spin-validation-39
episodes_per_load: 1
seeds: 0..39
date: '2026-12-22'
command: washenv tune --task spin --split spin-validation --seed 0
criterion: lowest mean of column 'headline' (the spin-v2 score, lower is better) over
  the candidate's episodes on split 'spin-validation'; a candidate with an unstable
  episode is disqualified; ties go to the earlier candidate
scores:
  cap:93: 8.51628786584451
  cap:400: 59.43972752873666
  cap:800: 58.46433888861893
  cap:1100: 57.990145547294375
  cap:1400: 57.71068525470764
