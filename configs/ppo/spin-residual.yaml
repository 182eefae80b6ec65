# PPO on SpinControl-v0 as a residual around a tuned firmware (agents/ppo/residual.py):
# each step the network keeps the firmware's drum command (choice 0) or sends hold,
# faster, slower or redistribute instead; the dampers stay the firmware's
# (schedule:2@270,11; span 0). The firmware keeps measuring whatever was chosen.
# The base is the firmware of the first tuning on spin-validation (2 samples to settle, 8
# to measure, threshold 0.16: 6.3337 there), copied here explicitly so the shipped models
# keep their base. The retune that added the measurement length to the grid
# (configs/baselines/spin-firmware.yaml) scored this candidate again, to the last digit,
# and chose 0 + 3 at 0.20 with 4 attempts (5.7037); a residual around that one is not
# trained yet.
# zero_logit 5 adds 5 to the firmware choice's initial logit: the untrained policy is the
# firmware and samples another command on 2.6 % of steps (about 5 of an episode's 200;
# a random redistribution at speed costs a whole re-plastering).
env_id: washenv/SpinControl-v0
env:
  load: spin-train
# 122,880 steps: about 15 min a seed here (2 cores, ~136 steps/s), so the 5 seeds fit one
# session beside the test evaluations. The validation score was flat from 30,720 steps on
# (seed 0: 6.13, 6.35, 6.33 at 30,720, 61,440, 92,160 in a longer run), so a longer budget
# was not the lever. PPO's schedules here are constant: the first 122,880 steps of a
# longer run are this run.
total_timesteps: 122880   # 614 whole episodes, 60 rollouts
n_envs: 2
normalize_obs: true
normalize_reward: true
net_arch: [128, 128]
activation: tanh
ppo:
  learning_rate: 0.0003
  n_steps: 1024           # per env: 2,048 samples (about 10 episodes) per update
  batch_size: 256
  n_epochs: 10
  gamma: 0.995            # the choices that matter come early and pay at the end
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.001         # exploration comes from the zero logit's 2.6 %, not entropy
validation_loads: spin-validation
validation_episodes: 8    # all of them
validation_every: 30720   # every 15 rollouts
checkpoint_every: 10240
select_on: headline       # best/ = the lowest validation spin-v1 score
residual:
  base: "firmware:measure_steps=8,settle_steps=2,redistribute_kgm=0.16,attempts=3,low_kgm=0.08,high_kgm=0.25,max_rpm=1400,mid_rpm=1400,low_rpm=93"
  span: 0
  zero_logit: 5.0
