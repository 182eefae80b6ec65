# A faster loop for reinforcement learning: a decision and an IMU sample every 100 ms,
# with the last 3 samples (0.3 s, the paper's window) in the observation, each with its
# window RMS (the vibration amplitude the period mean hides).
control_period: 0.1
imu_period: 0.1
history: 3
window_rms: true
