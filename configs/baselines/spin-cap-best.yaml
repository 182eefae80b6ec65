# cap:best: written by `washenv tune --task spin --split spin-validation --seed 0` (agents/spin_tune.py) on 2026-12-21.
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
episodes_per_load: 3
seeds:
- 0
- 1
- 2
- 3
- 4
- 5
- 6
- 7
- 8
- 9
- 10
- 11
- 12
- 13
- 14
- 15
- 16
- 17
- 18
- 19
- 20
- 21
- 22
- 23
date: '2026-12-21'
command: washenv tune --task spin --split spin-validation --seed 0
criterion: lowest mean of column 'headline' (the spin-v1 score, lower is better) over
  the candidate's episodes on split 'spin-validation'; a candidate with an unstable
  episode is disqualified; ties go to the earlier candidate
scores:
  cap:93: 8.519818833416302
  cap:400: 152.99924792708512
  cap:800: 23.40371060194894
  cap:1100: 22.596257334328982
  cap:1400: 22.401837476440523
