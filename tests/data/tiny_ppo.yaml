# A PPO config small enough for a test: 3 s episodes (5 decisions), 64-step rollouts.
env:
  config: paper
  load: train
  reward: j_v_paper
  profile: {ramp: {duration: 3.0}}
total_timesteps: 128
n_envs: 1
net_arch: [16, 16]
ppo:
  n_steps: 64
  batch_size: 32
  n_epochs: 2
validation_episodes: 1
validation_every: 64
checkpoint_every: 64
