# PPO on J_v plus the ground-truth walk penalty (foot slip in mm + 10 x lift-off in s per
# step): what the simulator can measure and the paper could not. The paper's timing.
#
# It trains and validates on the walking corner of the training distribution
# (configs/loads/train-walk.yaml, validation-walk.yaml): a penalty teaches only where it
# is paid, and on the whole of train.yaml the machine rarely walks, so the first version
# of this config (load: train) learned J_v's schedule and walked as much as the rule.
env:
  config: paper
  load: train-walk
  # The walk weight makes the action-dependent parts comparable: a policy moves J_v summed
  # by about 0.03 (of about 3.4, mostly gyro drift) and slip by about 0.1-0.5 mm.
  reward: {j_v_paper: 1.0, walk: 20.0}
total_timesteps: 20000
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
validation_loads: validation-walk
validation_episodes: 8  # all of them: walking is a threshold event, four loads are too few
validation_every: 5000
checkpoint_every: 2500
