"""The one way the plot scripts get matplotlib: from this interpreter, or else from Debian's.

    from plotting import plt, np     (in a script of tools/, after `import plotting`)

When the python3 that runs a script lacks matplotlib (a pyenv or a virtualenv in front of
Debian's), the script re-runs itself once under /usr/bin/python3 if that one differs; without
matplotlib anywhere it exits with status 3 and names the package to install.
"""
import os
import sys

DEBIAN_PYTHON = "/usr/bin/python3"
REEXEC_FLAG = "ORTHORL_PLOT_REEXEC"

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # noqa: E402  (the backend is chosen first)
    import numpy as np
except ImportError:
    script = os.path.abspath(sys.argv[0])
    here = os.path.realpath(sys.executable)
    if (os.path.exists(DEBIAN_PYTHON) and os.path.realpath(DEBIAN_PYTHON) != here
            and not os.environ.get(REEXEC_FLAG)):
        os.environ[REEXEC_FLAG] = "1"
        os.execv(DEBIAN_PYTHON, [DEBIAN_PYTHON, script] + sys.argv[1:])
    sys.stderr.write("%s: matplotlib and numpy are not installed for %s (Debian: apt-get "
                     "install python3-matplotlib)\n" % (os.path.basename(script), sys.executable))
    sys.exit(3)
