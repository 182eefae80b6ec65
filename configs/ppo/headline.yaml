# PPO minimising the headline score (washenv.score: floor force RMS, slip, strike impulse)
# in the `rl` timing: a decision and an IMU sample every 0.1 s, the last 3 samples (0.3 s,
# the paper's window) in the observation, each with its window RMS (configs/env/rl.yaml).
# Reward `headline`: minus each step's share of the headline score (its episode sum is minus
# (floor RMS / ref)^2 plus the slip and strike terms; washenv.rewards), the score the
# verdict ranks by. An export records this env in its model.json,
# and `washenv evaluate` runs it in that timing beside the baselines in theirs.
# A whole 60 s profile is 600 decisions: 200k steps are 333 episodes, about 10-12 min on
# 2 cores (about 340 agent steps/s with n_envs 2, plus validation).
env:
  config: rl
  load: train
  reward: headline
total_timesteps: 200000   # 333 whole-profile episodes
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
  gamma: 0.99           # a 100-step (10 s) horizon, as j_v.yaml's 0.95 at 0.6 s (12 s)
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.01
validation_loads: validation
validation_episodes: 8  # all of them
validation_every: 20480  # every 10 rollouts
checkpoint_every: 10240
select_on: headline      # best/ = the lowest validation headline score
