"""kidnap_recovery: give a lost robot its pose back (the pure-Python core; no rospy here)."""
__version__ = "0.1.0"
