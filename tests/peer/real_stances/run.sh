#!/bin/sh
# The diagnosis of every complete stance of the real repeated-stance recordings (see run.py).
# Python 3.9+, standard library only; set PYTHON to choose the interpreter.
REAL_STANCES_COMMAND="$0 $*"
export REAL_STANCES_COMMAND
exec "${PYTHON:-python3}" "$(dirname "$0")/run.py" "$@"
