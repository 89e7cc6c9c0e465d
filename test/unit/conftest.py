import os
import sys

# Run from a checkout without installing: the package lives in src/.
sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "src"))

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
