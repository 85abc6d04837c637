#!/bin/sh
# The fiberdem benchmark (bench/README.md); any cwd. Options: bench/run.sh --help.
exec /usr/bin/python3 "$(dirname "$0")/run.py" "$@"
