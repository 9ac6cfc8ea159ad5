"""The interop tests run the rpr program and rpr_values of a build: RPR_EXE and RPR_VALUES_EXE (set by ctest, test
interop_python); they need Pinocchio (PyPI: pin) and MuJoCo (PyPI: mujoco), which tools/make_interop_venv.sh installs into a venv."""

import os
import sys

sys.path.insert(0, os.path.dirname(__file__))
