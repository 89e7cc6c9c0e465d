# Used by catkin_python_setup() and by `pip install -e .` (which also installs the CLI).
from setuptools import find_packages, setup

setup(
    name="kidnap_recovery",
    version="0.1.0",
    packages=find_packages("src"),
    package_dir={"": "src"},
    entry_points={"console_scripts": ["kidnap_recovery = kidnap_recovery.cli:main"]},
)
