#!/usr/bin/env bash
# CPU ms/request of another checkout's code (e.g. /work/main) and this one's, measured at the
# same moment: a loaded machine inflates CPU time per request by up to 2x from minute to minute,
# so only a same-moment ratio means anything there. Both run this checkout's cpu_api.py and
# venv; the other's sources come first on PYTHONPATH. Usage:
#   benchmarks/cpu_api_ab.sh /work/main --backends postgres --operations get --requests 1500
set -euo pipefail
other=$(cd "$1" && pwd); shift
here=$(cd "$(dirname "$0")/.." && pwd)
src=(services/api/src libs/motionstore/src libs/motionmodel/src services/worker/src)
other_path=$(printf "$other/%s:" "${src[@]}")
cd "$here"
PYTHONPATH="$other_path" .venv/bin/python benchmarks/cpu_api.py "$@" | sed "s|^|$(basename "$other")  |" &
.venv/bin/python benchmarks/cpu_api.py "$@" | sed "s|^|$(basename "$here")  |" &
wait
