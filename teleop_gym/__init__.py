"""teleop_gym: Gymnasium environments for haptic and teleoperation research."""

__version__ = "0.1.0"
