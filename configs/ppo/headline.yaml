# PPO minimising the headline score (washenv.score: floor force RMS, slip, strike impulse)
# in the `rl` timing: a decision and an IMU sample every 0.1 s, the last 3 samples (0.3 s,
# the paper's window) in the observation, each with its window RMS (configs/env/rl.yaml).
# Reward `headline`: minus each step's share of the headline score (its episode sum is minus
# (floor RMS / ref)^2 plus the slip and strike terms; washenv.rewards), the score the
# verdict ranks by. An export records this env in its model.json,
# and `washenv evaluate` runs it in that timing beside the baselines in theirs.
# A whole 60 s profile is 600 decisions: 153,600 steps are 256 episodes, 9-15 min on 2
# cores (170-340 agent steps/s with n_envs 2, plus validation). Tried on seed 0 first
# (validation headline of best/): gamma 0.99, ent_coef 0.01, 200k steps: 0.467;
# gamma 0.95, ent_coef 0.001, 102k steps: 0.463 (0.461 already at 41k). The tuning grid's
# 4@250,11 scores 0.446 on the same loads (schedule:tuned, refined to 2@270,11, 0.443).
env:
  config: rl
  load: train
  reward: headline
total_timesteps: 153600   # 256 whole-profile episodes, 75 rollouts
n_envs: 2
normalize_obs: true
normalize_reward: true
net_arch: [64, 64]
activation: tanh
ppo:
  learning_rate: 0.0003
  n_steps: 1024         # per env: 2048 samples (about 3.4 episodes) per update
  batch_size: 256
  n_epochs: 10
  gamma: 0.95           # a 20-step (2 s) horizon: validation headline 0.461 at 41k steps against 0.535 with 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.001       # 0.01 kept the policy hedging between levels
validation_loads: validation
validation_episodes: 8  # all of them
validation_every: 20480  # every 10 rollouts
checkpoint_every: 10240
select_on: headline      # best/ = the lowest validation headline score
