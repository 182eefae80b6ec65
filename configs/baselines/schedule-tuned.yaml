# schedule:tuned: written by `washenv tune --split validation --seed 0` (agents/tune.py, tune_baselines) on 2026-12-13.
# Selected on the validation split only; rerun the command rather than editing by hand.
schedule: 4@250,11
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
  schedule:0@250,8: 0.5102111751810999
  schedule:0@300,8: 0.5188236074752731
  schedule:0@350,8: 0.5522658316285893
  schedule:0@400,8: 0.6011233939981161
  schedule:0@450,8: 0.6453973133121411
  schedule:0@250,11: 0.44566268334891823
  schedule:0@300,11: 0.4509006636521549
  schedule:0@350,11: 0.4961925086361575
  schedule:0@400,11: 0.5550454966266369
  schedule:0@450,11: 0.6072207734483939
  schedule:2@250,8: 0.5096424007140359
  schedule:2@300,8: 0.5168765134553752
  schedule:2@350,8: 0.5422384593638153
  schedule:2@400,8: 0.5784924581055733
  schedule:2@450,8: 0.612503546796869
  schedule:2@250,11: 0.446188958664588
  schedule:2@300,11: 0.4523212020464922
  schedule:2@350,11: 0.48497393375438824
  schedule:2@400,11: 0.5303869549568276
  schedule:2@450,11: 0.5721625649911644
  schedule:4@250,8: 0.5101755306248559
  schedule:4@300,8: 0.5152813108166017
  schedule:4@350,8: 0.5332160029095131
  schedule:4@400,8: 0.5583988290247193
  schedule:4@450,8: 0.5825332403583074
  schedule:4@250,11: 0.44494040984647754
  schedule:4@300,11: 0.450394958819661
  schedule:4@350,11: 0.4747230196903087
  schedule:4@400,11: 0.5082456861731118
  schedule:4@450,11: 0.5398772078011795
  schedule:11@220,0@350,11: 0.5875031501637225
  schedule:11@220,0@450,11: 0.694800952952642
  schedule:11@260,0@350,11: 0.6286754393242455
  schedule:11@260,0@450,11: 0.7317885320713375
  schedule:11@220,4@350,11: 0.5667873505559878
  schedule:11@220,4@450,11: 0.6294755621902284
  schedule:11@260,4@350,11: 0.6086949065596167
  schedule:11@260,4@450,11: 0.6685820661343211
  schedule:11@300,0: 1.1663517477026137
  schedule:11@400,0: 1.1169488662447433
