# PPO minimising the headline score (washenv.score: floor force RMS, slip, strike impulse)
# in the `rl` timing: a decision and an IMU sample every 0.1 s, the last 3 samples (0.3 s,
# the paper's window) in the observation, each with its window RMS (configs/env/rl.yaml).
# Reward `headline`: minus each step's share of the headline score (its episode sum is minus
# (floor RMS / ref)^2 plus the slip and strike terms; washenv.rewards), the score the
# verdict ranks by. An export records this env in its model.json,
# and `washenv evaluate` runs it in that timing beside the baselines in theirs.
# A whole 60 s profile is 600 decisions. Not trained yet: at the bench's 133 agent steps/s
# per env, 120k steps are about 8 min of env time on 2 cores, plus PPO's updates.
env:
  config: rl
  load: train
  reward: headline
total_timesteps: 120000   # 200 whole-profile episodes (j_v.yaml: 150)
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
validation_episodes: 4
validation_every: 20000
checkpoint_every: 10000
