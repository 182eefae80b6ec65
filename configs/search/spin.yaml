# SpinControl-v1's learner study: a small grid over PPO's step size and entropy bonus, the
# two hyperparameters the four learners share and PPO is most sensitive to, for every
# learner of the study. Each trial trains on its config's loads (spin-train) and is ranked
# by its best spin-validation score, from its own seed (not the study's 0-2), for a fifth
# of the study's budget: it ranks early learning. `washenv search --spec spin`.
configs: [spin, spin-maskable, spin-recurrent, spin-residual]
grid:
  learning_rate: [0.0001, 0.0003, 0.001]
  ent_coef: [0.0, 0.01]
seed: 1000
total_timesteps: 61440    # 30 rollouts of 2,048 steps
validation_every: 30720   # and at the end
