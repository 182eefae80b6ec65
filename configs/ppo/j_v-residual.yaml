# PPO minimising the paper's J_v summed (as configs/ppo/j_v.yaml: reward j_v_paper, the
# paper's timing) as a residual policy (agents/ppo/residual.py): the network picks an offset
# in -3..+3 from the level of schedule:4@250,11, clipped to 0..11. That base has the lowest
# validation J_v summed of every baseline and schedule tried: 3.383, against the rule's
# 3.447; lower than the rule's on each of the 8 validation loads. zero_logit 2 makes the untrained policy
# the base. 100,352 steps: about 15-25 min a seed on 2 cores.
env:
  config: paper
  load: train
  reward: j_v_paper
total_timesteps: 100352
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
residual:
  base: "schedule:4@250,11"   # the lowest validation J_v summed of the baselines (above)
  span: 3
  zero_logit: 2.0
