"""CPU ms/request of another checkout's code and this one's, their rounds taken in turn.

A loaded machine changes CPU time per request by up to 2x from minute to minute, and two runs
side by side drift apart (each seeds at its own pace). Here both run ``cpu_api.py --paced``
(this checkout's script and venv; the other's sources first on PYTHONPATH), and each round of
requests runs alone: this checkout's, then the other's, the order swapped every round. A round
and its partner run seconds apart, so their ratio is what the change did; the median over
rounds is printed beside each side's median. Usage (the arguments after the checkout go to
cpu_api.py):

    python benchmarks/cpu_api_ab.py /work/main --backends postgres --operations synthesize --requests 600
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
from pathlib import Path
from typing import IO

HERE = Path(__file__).resolve().parents[1]
SOURCES = ("services/api/src", "libs/motionstore/src", "libs/motionmodel/src", "services/worker/src")
DEFAULT_ROUNDS = "12"


def start(root: Path | None, args: list[str]) -> subprocess.Popen[str]:
    env = dict(os.environ)
    if root is not None:
        env["PYTHONPATH"] = ":".join(str(root / s) for s in SOURCES)
    return subprocess.Popen(
        [str(HERE / ".venv/bin/python"), str(HERE / "benchmarks/cpu_api.py"), "--paced", *args],
        cwd=HERE,
        env=env,
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        text=True,
    )


def next_line(out: IO[str], prefix: str, name: str) -> str | None:
    """The next line of ``out`` starting with ``prefix`` (None at its end); the lines before it
    are shown as ``name``'s."""
    for line in out:
        if line.startswith(prefix):
            return line
        print(f"{name}  {line}", end="", flush=True)
    return None


def main() -> int:
    if len(sys.argv) < 2:
        raise SystemExit(__doc__)
    other = Path(sys.argv[1]).resolve()
    args = sys.argv[2:]
    if "--rounds" not in args:
        args += ["--rounds", DEFAULT_ROUNDS]
    names = (other.name if other != HERE else f"{HERE.name}'", HERE.name)
    procs = dict(zip(names, (start(other, args), start(None, args)), strict=True))
    rounds: dict[tuple[str, str], dict[str, list[float]]] = {}
    try:
        while True:
            turns = {name: next_line(proc.stdout, "TURN ", name) for name, proc in procs.items()}  # type: ignore[arg-type]
            if all(t is None for t in turns.values()):
                break
            if len(set(turns.values())) != 1:
                raise SystemExit(f"the two runs are out of step: {turns}")
            _, backend, op, k = str(turns[names[0]]).split()
            order = names if int(k) % 2 == 0 else names[::-1]
            for name in order:
                proc = procs[name]
                assert proc.stdin is not None and proc.stdout is not None
                proc.stdin.write("go\n")
                proc.stdin.flush()
                done = next_line(proc.stdout, "ROUND ", name)
                if done is None:
                    raise SystemExit(f"{name}: cpu_api.py ended in the middle of a round")
                ms = float(done.split()[3])
                rounds.setdefault((backend, op), {n: [] for n in names})[name].append(ms)
    finally:
        for proc in procs.values():
            proc.wait()
    for (backend, op), by_name in rounds.items():
        old, new = (by_name[n] for n in names)
        ratio = statistics.median(b / a for a, b in zip(old, new, strict=True))
        print(
            f"{backend:<9} {op:<11} {len(old)} rounds in turn: {names[0]} {statistics.median(old):6.2f} "
            f"ms/req, {names[1]} {statistics.median(new):6.2f} ms/req, {names[1]}/{names[0]} "
            f"median of round ratios {ratio:.3f}",
            flush=True,
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
