"""kidnap_recovery: give a lost robot its pose back (the pure-Python core; no rospy here)."""
import os

# One BLAS thread, set before numpy first loads (every node, the CLI and its worker processes
# import this package first): the core's linear algebra is on 3x3 to 6x6 matrices, where
# OpenBLAS's worker threads only spin, and on a busy machine a 3x3 inverse then took 3.7 ms
# instead of 12 µs (bench/recognition.py's layout rows: 1.1 s of 20 frames' 4 s).
for _threads in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS"):
    os.environ.setdefault(_threads, "1")

__version__ = "0.1.0"
