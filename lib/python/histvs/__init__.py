"""histvs: direct visual servoing from multiple intensity histograms.

The C++ library (Bateux & Marchand, ICRA 2015), for Python: the servo
(``Servo``: ``set_desired`` then ``step`` per frame), the named methods, the
features and velocity laws below it, the closed loop (``run_servo``) with a
plant written in Python, the replay of recorded frames; and, when the module
is built with the simulator (``has_simulator``), the planar renderer and the
ray caster, the simulated plant, the preset scenarios and the studies.

Images are NumPy ``uint8`` arrays and depth maps ``float32`` arrays of shape
(height, width), read in place without a copy; poses are 4 x 4 ``float64``
arrays. Enum values are the library's spellings (``histvs.spellings()``).
Bad input raises ``ValueError`` with the library's sentence. docs/python.md
has the whole guide.
"""

from . import _histvs
from ._histvs import *  # noqa: F401,F403  (the module's public names are the package's)

__version__ = _histvs.__version__


class Plant:
    """What ``run_servo`` drives, written in Python: subclass it, or write any
    object with the same methods.

    ``observe()`` returns the current frame ``(image, depth or None, z)``: a
    ``uint8`` image of the servo's size, an optional ``float32`` depth map
    (metres) and the constant depth ``z``; the loop reads the arrays until the
    next ``actuate``. ``actuate(velocity, dt)`` applies the camera-frame
    velocity (a float64 array of 6: m/s, rad/s) for ``dt`` seconds.
    ``pose_error()``, when the plant knows its true pose error, returns a
    ``PoseError`` or ``(translation_m, rotation_deg)`` (else ``None``): it is
    recorded and judges success, and never steers the loop.
    """

    def observe(self):
        """The current frame: (image, depth or None, z)."""
        raise NotImplementedError

    def actuate(self, velocity, dt):
        """Apply the camera-frame velocity (6) for dt seconds."""
        raise NotImplementedError

    def pose_error(self):
        """The true pose error, or None when the plant does not know it."""
        return None


__all__ = sorted([n for n in dir(_histvs) if not n.startswith("_")] + ["Plant"])
