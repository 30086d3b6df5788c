#!/bin/sh
# The foreign hidden-effect suite (see run_suite.py). Needs python3 with numpy: set PYTHON.
exec "${PYTHON:-python3}" "$(dirname "$0")/run_suite.py" "$@"
