"""Kinematics of serial and parallel robots and Bug planners, for the executable book."""

__version__ = "0.1.0"
