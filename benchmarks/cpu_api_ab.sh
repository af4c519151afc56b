#!/usr/bin/env bash
# CPU ms/request of another checkout's code (e.g. /work/main) and this one's, their rounds run in
# turn (cpu_api_ab.py): on a loaded machine only a ratio of rounds taken seconds apart means
# anything. Usage:
#   benchmarks/cpu_api_ab.sh /work/main --backends postgres --operations get --requests 1500 [--rounds 12]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
exec "$here/.venv/bin/python" "$here/benchmarks/cpu_api_ab.py" "$@"
