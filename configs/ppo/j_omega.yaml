# PPO maximising the paper's J_omega (eq. 19 with the commanded forces, eq. 22): the
# walking-threshold index the paper optimises. It is monotonic in the level (metrics.py),
# so this run shows what maximising it learns. The paper's timing, as for the rule.
env:
  config: paper
  load: train
  reward: j_omega
total_timesteps: 50000
n_envs: 2
normalize_obs: true
normalize_reward: true
net_arch: [64, 64]
activation: tanh
ppo:
  learning_rate: 0.0003
  n_steps: 256          # per env: 512 samples (about 5 episodes) per update
  batch_size: 128
  n_epochs: 10
  gamma: 0.95           # a 20-step (12 s) horizon: a damper command acts within a second
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.01
validation_loads: validation
validation_episodes: 8  # all of them
validation_every: 10240  # every 20 rollouts
checkpoint_every: 5120
select_on: return       # best/ = the highest validation J_omega return
