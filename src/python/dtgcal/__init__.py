"""dtgcal: calibration of dynamically tuned gyroscopes on a two-axis test stand (docs/python.md)."""
import sys

# The results hold numpy arrays (matrices, series, columns): without numpy the first call would
# fail deep inside; say so at import instead.
try:
    import numpy  # noqa: F401
except ImportError as error:
    raise ImportError(
        "dtgcal needs numpy: its results are numpy arrays. Install it for this Python (%s), "
        "e.g. Debian's python3-numpy or `%s -m pip install numpy`." % (sys.executable,
                                                                       sys.executable)) from error

from ._dtgcal import *  # noqa: F401,F403,E402
from ._dtgcal import software_version  # noqa: E402

__version__ = software_version.split()[-1]
