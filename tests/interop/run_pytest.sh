#!/bin/sh
# Runs the interop tests (this folder) with the Python $1; the rest of the arguments go to pytest. Exits 77 (ctest:
# skipped), with the reason on stdout, when that Python is missing or lacks Pinocchio, MuJoCo, numpy or pytest:
# bash .ci/deps installs them into the venv .venv-interop at the top of the source tree.
py="$1"
shift
if [ ! -x "$py" ]; then
  echo "interop tests skipped: no Python at $py (bash .ci/deps makes that venv, with pin, mujoco, numpy and pytest"
  echo "from PyPI; or configure with -DRPR_INTEROP_PYTHON=/path/to/python)"
  exit 77
fi
if ! missing=$("$py" -c "import pinocchio, mujoco, numpy, pytest" 2>&1); then
  echo "interop tests skipped: $py cannot import pinocchio, mujoco, numpy and pytest: $missing"
  exit 77
fi
exec "$py" -m pytest -q -rs -p no:cacheprovider "$(dirname "$0")" "$@"
