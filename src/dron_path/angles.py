"""Angles in radians: the one wrap the package uses."""

import numpy as np


def wrap_angle(angle):
    """``angle`` [rad] (a number or an array) wrapped into [-pi, pi)."""
    return (np.asarray(angle) + np.pi) % (2 * np.pi) - np.pi
