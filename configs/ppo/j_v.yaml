# PPO minimising the paper's J_v summed over the six signals (eq. 23, Tables 3-4):
# reward j_v_paper = minus sum |theta| (deg) + |alpha| (deg/s^2) over each step's samples.
# The paper's timing (0.6 s decisions, 0.3 s IMU), so the harness evaluates it exactly as
# it evaluates the rule. 100k steps are 1000 whole-profile episodes (wall times:
# docs/training.md).
env:
  config: paper
  load: train
  reward: j_v_paper
total_timesteps: 100000
n_envs: 2
normalize_obs: true
normalize_reward: true
net_arch: [64, 64]
activation: tanh
ppo:
  learning_rate: 0.0003
  n_steps: 512          # per env: 1024 samples (about 10 episodes) per update
  batch_size: 128
  n_epochs: 10
  gamma: 0.95           # a 20-step (12 s) horizon: a damper command acts within a second
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.01
validation_loads: validation
validation_episodes: 8  # all of them
validation_every: 10240  # every 10 rollouts
checkpoint_every: 5120
select_on: j_v          # best/ = the lowest validation J_v summed
