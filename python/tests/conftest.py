"""The Python tests run against the module in the build folder: ALIGHT_PYTHON_DIR (set by ctest) or
build/python; paths below are relative to the repository root."""
import os
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.environ.get("ALIGHT_PYTHON_DIR", os.path.join(ROOT, "build", "python")))

PAD = os.path.join(ROOT, "scenarios", "library", "paper_fixed_target.yaml")
TRUCK = os.path.join(ROOT, "scenarios", "library", "truck_gusts.yaml")
SHIP = os.path.join(ROOT, "scenarios", "library", "two_uavs_one_ship.yaml")
SHORT = os.path.join(ROOT, "python", "tests", "data", "short_hover.yaml")
BAD = os.path.join(ROOT, "python", "tests", "data", "bad_key.yaml")
POLICY = os.path.join(ROOT, "policies", "paper.yaml")
ALIGHT = os.environ.get("ALIGHT_BIN", os.path.join(ROOT, "build", "alight"))
