"""Running one untrusted step (parsing a batch member) in a forked child with a memory cap and a
time limit, while the parent keeps checking whether the job was cancelled.

Why a child process: a parse cannot be interrupted from outside in Python, and a hostile member
must cost neither the worker's memory (the child's address space is capped with
``RLIMIT_AS``) nor its responsiveness (the parent polls for cancellation every
``poll_interval_s`` and kills the child at once). A fork on Linux costs a few milliseconds
(copy-on-write), small beside parsing a clip.
"""

from __future__ import annotations

import contextlib
import os
import pickle
import resource
import select
import signal
import time
from collections.abc import Callable
from typing import TypeVar

T = TypeVar("T")

_PAGE = os.sysconf("SC_PAGE_SIZE")


class StepFailed(Exception):
    """The isolated step raised, ran out of memory or time, or died; ``reason`` says which."""

    def __init__(self, reason: str, *, kind: str) -> None:
        super().__init__(reason)
        self.reason = reason
        self.kind = kind  # "error", "memory", "timeout", "crashed"


class Cancelled(Exception):
    """``should_stop`` said to stop while the step ran; the child was killed."""


def _address_space() -> int:
    with open("/proc/self/statm") as statm:
        return int(statm.read().split()[0]) * _PAGE


def run_isolated(
    step: Callable[[], T],
    *,
    memory_bytes: int,
    timeout_s: float,
    should_stop: Callable[[], bool],
    poll_interval_s: float = 0.25,
) -> T:
    """``step()`` run in a forked child; its (picklable) result, or an exception.

    The child may map ``memory_bytes`` beyond the parent's current address space; a step that
    needs more fails with ``MemoryError`` (:class:`StepFailed` ``kind="memory"``). Every
    ``poll_interval_s`` the parent calls ``should_stop``; when it returns True the child is
    killed and :class:`Cancelled` raised, so a cancel is noticed within that interval plus one
    ``should_stop`` call.
    """
    read_fd, write_fd = os.pipe()
    limit = _address_space() + memory_bytes
    pid = os.fork()
    if pid == 0:  # the child: run, send the outcome, exit without running the parent's atexit
        os.close(read_fd)
        status = 0
        try:
            resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
            try:
                outcome: tuple[str, object] = ("ok", step())
            except MemoryError:
                outcome = ("memory", f"needed more than the {memory_bytes // 2**20} MiB memory cap")
            except BaseException as exc:
                outcome = ("error", f"{type(exc).__name__}: {exc}")
            payload = pickle.dumps(outcome, protocol=pickle.HIGHEST_PROTOCOL)
            view = memoryview(payload)
            while view:
                view = view[os.write(write_fd, view) :]
        except BaseException:
            status = 1
        finally:
            os._exit(status)
    os.close(write_fd)
    chunks: list[bytes] = []
    deadline = time.monotonic() + timeout_s
    try:
        while True:
            ready, _, _ = select.select([read_fd], [], [], poll_interval_s)
            if ready:
                chunk = os.read(read_fd, 1 << 20)
                if not chunk:
                    break
                chunks.append(chunk)
                continue
            if should_stop():
                raise Cancelled()
            if time.monotonic() > deadline:
                raise StepFailed(f"took longer than {timeout_s:g} s", kind="timeout")
    except BaseException:
        _kill(pid)  # cancelled, out of time, or should_stop itself failed: no child outlives us
        raise
    finally:
        os.close(read_fd)
    _, status = os.waitpid(pid, 0)
    if not chunks:
        if os.WIFSIGNALED(status):
            name = signal.Signals(os.WTERMSIG(status)).name
            raise StepFailed(f"the parser process died ({name})", kind="crashed")
        raise StepFailed("the parser process ended without a result", kind="crashed")
    kind, value = pickle.loads(b"".join(chunks))
    if kind == "ok":
        return value
    raise StepFailed(str(value), kind=kind)


def _kill(pid: int) -> None:
    with contextlib.suppress(ProcessLookupError):
        os.kill(pid, signal.SIGKILL)
    os.waitpid(pid, 0)
