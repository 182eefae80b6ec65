# The paper's timing: the host reads the IMU every 300 ms, the step motor is commanded
# every 600 ms. These are also the env's defaults.
control_period: 0.6
imu_period: 0.3
history: 2
