"""quadctl: quadrotor position control with the state transformation technique.

The Python face of the C++17 header library (double precision): parameters and configurations,
the four controllers (on the "+" or the X frame), the rotor layouts, both plants, faults,
trajectories, the firmware outputs (rate and attitude setpoints, the ESC thrust curve), and
simulate() / monte_carlo(), which run the closed loop entirely in C++ and return numpy arrays.
Reference: docs/python.md.
"""

import numpy as _numpy  # noqa: F401  (the module's arrays are numpy arrays)

from ._quadctl import *  # noqa: F401,F403
from ._quadctl import __doc__ as _native_doc  # noqa: F401

__version__ = "0.1.0"
