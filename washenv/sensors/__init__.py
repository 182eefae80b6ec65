"""The machine's sensors: the MPU-6050-like IMU on the cabinet (:mod:`~washenv.sensors.imu`)
and the drive's torque sensor (:mod:`~washenv.sensors.drive`)."""

from washenv.sensors.drive import DriveSample, DriveSensor
from washenv.sensors.imu import HostReader, Imu, ImuSample

__all__ = ["DriveSample", "DriveSensor", "HostReader", "Imu", "ImuSample"]
