"""The package runs numpy's BLAS on one thread (kidnap_recovery/__init__.py)."""
import os
import subprocess
import sys

CODE = ("import kidnap_recovery, numpy, os; "
        "print(os.environ['OPENBLAS_NUM_THREADS'], os.environ['OMP_NUM_THREADS'])")


def _threads(**told):
    env = {k: v for k, v in os.environ.items()
           if k not in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS")}
    env.update(told)
    return subprocess.run([sys.executable, "-c", CODE], env=env, capture_output=True, text=True,
                          check=True).stdout.split()


def test_one_blas_thread_before_numpy_loads():
    assert _threads() == ["1", "1"]


def test_a_users_own_setting_is_kept():
    assert _threads(OPENBLAS_NUM_THREADS="2") == ["2", "1"]
