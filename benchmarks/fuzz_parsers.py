"""Bounded fuzzing of the parsers: every input must parse or raise a documented error.

Two modes, both bounded:

    python benchmarks/fuzz_parsers.py mutate [--target bvh] [--runs 20000] [--seed 0]
    python benchmarks/fuzz_parsers.py atheris --target bvh [--runs 20000] [--seconds 600]

``mutate`` applies seeded structure-aware mutations (the issue's corpus: superscript and long
digit runs, tiny and huge numbers, deep nesting, repeated and dropped lines, byte flips) to the
shared files and counts the exceptions by type; anything outside the documented errors is
printed with the input's hash and the exit status is 1. ``atheris`` runs the coverage-guided
fuzzer (libFuzzer) on the same targets from the same seeds and stops at the first undocumented
exception. Documented errors: ``MotionModelError`` subclasses (all ``ValueError``); a
``MemoryError``, ``RecursionError`` or anything else is a finding.
"""

from __future__ import annotations

import argparse
import collections
import contextlib
import hashlib
import inspect
import io
import os
import sys
import tempfile
import time
import traceback
import warnings
import zipfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from motionmodel.errors import MotionModelError

DATA = Path(os.environ.get("MOTIONMODEL_DATA_DIR", Path(__file__).resolve().parents[2] / "shared" / "data"))

# Fragments from the findings and their neighbours.
TOKENS = [
    b"\xc2\xb2",  # superscript two
    b"\xe2\x81\xb6",  # superscript six
    b"\xd9\xa3",  # Arabic-Indic three
    b"9" * 5000,
    b"1e-10",
    b"1e-300",
    b"1e300",
    b"1.8e197",
    b"-0",
    b"nan",
    b"inf",
    b"0x10",
    b"1_000",
    b"{",
    b"}",
    b"JOINT j {",
    b"End Site",
    b"ROOT",
    b"MOTION",
    b"Frames:",
    b"Frame Time:",
    b"CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation",
    b"CHANNELS 7",
    b"OFFSET",
    b"\x00",
    b"\xff\xfe",
    b"\r",
    b"\t",
    b":",
    b"#",
    b"begin",
    b"end",
    b"root",
    b":bonedata",
    b":hierarchy",
    b"dof rx ry rz",
    b"axis 0 0 0 QQQ",
    b"order TX TY",
]


def mutate(data: bytes, rng: np.random.Generator) -> bytes:
    """One to four seeded mutations of ``data``, structure-aware for line-based text."""
    lines = data.split(b"\n")
    for _ in range(int(rng.integers(1, 5))):
        kind = int(rng.integers(0, 9))
        i = int(rng.integers(0, max(1, len(lines))))
        if kind == 0 and lines:  # replace one word of a line by a token
            words = lines[i].split()
            if words:
                words[int(rng.integers(0, len(words)))] = TOKENS[int(rng.integers(0, len(TOKENS)))]
                lines[i] = b" ".join(words)
        elif kind == 1:  # insert a token line
            lines.insert(i, TOKENS[int(rng.integers(0, len(TOKENS)))])
        elif kind == 2 and lines:  # drop lines
            del lines[i : i + int(rng.integers(1, 4))]
        elif kind == 3 and lines:  # repeat a line, up to thousands of times (deep nesting)
            lines[i:i] = [lines[i]] * int(rng.choice([2, 10, 1200, 6000]))
        elif kind == 4 and lines:  # a number's digits replaced
            words = lines[i].split()
            if words:
                k = int(rng.integers(0, len(words)))
                words[k] = rng.choice([b"0", b"-1", b"1e-10", b"1e308", b"7", b"99999999999999", b"3.5"])
                lines[i] = b" ".join(words)
        elif kind == 5:  # a nested block of joints, one per line or all on one
            depth = int(rng.choice([5, 70, 1100]))
            block = [
                b"JOINT j%d {\nOFFSET 0 1 0\nCHANNELS 3 Zrotation Xrotation Yrotation" % d
                for d in range(depth)
            ]
            lines[i:i] = [*block, b"End Site { OFFSET 0 1 0 }", *[b"}"] * depth]
        elif kind == 6 and lines:  # truncate
            lines = lines[:i]
        elif kind == 7:  # swap two lines
            j = int(rng.integers(0, max(1, len(lines))))
            if lines:
                lines[i], lines[j] = lines[j], lines[i]
        else:  # flip bytes
            raw = bytearray(b"\n".join(lines))
            for _ in range(int(rng.integers(1, 8))):
                if raw:
                    raw[int(rng.integers(0, len(raw)))] = int(rng.integers(0, 256))
            lines = bytes(raw).split(b"\n")
    return b"\n".join(lines)


# --------------------------------------------------------------------------- targets
def bvh_target(data: bytes) -> None:
    from motionmodel.io.bvh import read_bvh

    read_bvh(data)


def checked_target(data: bytes) -> None:
    from motionmodel.io.checked import read_checked_clip

    read_checked_clip(data, name="fuzz.bvh")


def _asf_amc_seeds() -> tuple[bytes, bytes]:
    asf = next(DATA.rglob("*.asf"))
    amc = next(asf.parent.glob("*.amc"))
    return asf.read_bytes(), b"\n".join(amc.read_bytes().split(b"\n")[:400])


def asf_target(data: bytes) -> None:
    from motionmodel.io.asfamc import motion_from_asf_amc_text

    _, amc = _asf_amc_seeds()
    motion_from_asf_amc_text(data.decode("latin-1"), amc.decode(), asf_source="f.asf", amc_source="f.amc")


def amc_target(data: bytes) -> None:
    from motionmodel.io.asfamc import motion_from_asf_amc_text

    asf, _ = _asf_amc_seeds()
    motion_from_asf_amc_text(asf.decode(), data.decode("latin-1"), asf_source="f.asf", amc_source="f.amc")


def zip_target(data: bytes) -> None:
    from motionmodel.io.bvh_zip import read_bvh_zip

    for _clip in read_bvh_zip(io.BytesIO(data), name="fuzz.zip"):
        pass


def _trajectory_target(reader: str, suffix: str) -> Callable[[bytes], None]:
    def run(data: bytes) -> None:
        from motionmodel.io import trajectories

        with tempfile.NamedTemporaryFile(suffix=suffix) as f:
            f.write(data)
            f.flush()
            getattr(trajectories, reader)(f.name)

    return run


def video_target(data: bytes) -> None:
    from motionmodel.tracking.video import VideoReader

    with tempfile.NamedTemporaryFile(suffix=".mp4") as f:
        f.write(data)
        f.flush()
        # The probe (the constructor reads the container's facts), then the first frames.
        for _ in VideoReader(f.name, stop=3, strict=False):
            pass


HOSTILE_NAMES = [
    "../up.bvh",
    "/abs.bvh",
    "C:/drive.bvh",
    "a\x00b.bvh",
    "__MACOSX/._x.bvh",
    "dir/",
    "x" * 2000 + ".bvh",
]


def mutate_zip(data: bytes, rng: np.random.Generator) -> bytes:
    """Half the time: the members' text mutated (and a hostile name or a duplicate) and the
    archive rebuilt; else byte-level damage to the archive itself."""
    if rng.random() < 0.5:
        return mutate(data, rng)
    with zipfile.ZipFile(io.BytesIO(data)) as archive:
        members = [(n, archive.read(n)) for n in archive.namelist()]
    members = [(n, mutate(d, rng) if rng.random() < 0.7 else d) for n, d in members]
    roll = rng.random()
    if roll < 0.1:
        members.append((HOSTILE_NAMES[int(rng.integers(0, len(HOSTILE_NAMES)))], b"x"))
    elif roll < 0.2 and members:
        members.append(members[0])
    elif roll < 0.3:
        members.append(("big.bvh", b"0\n" * int(rng.choice([10, 2**20]))))
    return _zip_seed(members)


def _zip_seed(members: list[tuple[str, bytes]]) -> bytes:
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w", compression=zipfile.ZIP_DEFLATED) as archive, warnings.catch_warnings():
        warnings.simplefilter("ignore")  # duplicate names are meant
        for name, data in members:
            archive.writestr(name, data)
    return buffer.getvalue()


def _bvh_seed(path: Path, frames: int = 20) -> bytes:
    """A valid BVH: the file's hierarchy and its first ``frames`` frames, so that mutations
    reach the parser and everything after it, not only the row-count check."""
    lines = path.read_bytes().split(b"\n")
    at = next(i for i, line in enumerate(lines) if line.strip().startswith(b"Frame Time"))
    rows = [r for r in lines[at + 1 :] if r.strip()][:frames]
    return b"\n".join([*lines[: at - 1], b"Frames: %d" % len(rows), lines[at], *rows]) + b"\n"


def seeds(target: str) -> list[bytes]:
    """The inputs mutations start from: the shared files of that format."""
    bvh = sorted((DATA / "mocap").rglob("*.bvh"))
    if target in ("bvh", "checked"):
        return [_bvh_seed(p) for p in bvh]
    if target == "asf":
        return [_asf_amc_seeds()[0]]
    if target == "amc":
        return [_asf_amc_seeds()[1]]
    if target == "zip":
        small = [_bvh_seed(p, 5) for p in bvh[:6]]
        return [_zip_seed([(f"clips/{k}.bvh", d) for k, d in enumerate(small[i : i + 3])]) for i in range(4)]
    crowd = DATA / "crowd"
    found = {
        "traj_eth": sorted(crowd.rglob("obsmat.txt")),
        "traj_ucy": sorted(crowd.rglob("*.vsp")),
        "traj_mot": sorted((crowd / "motmetrics_fixtures").rglob("*.txt")),
        "traj_frame_id_xy": sorted((crowd / "trajectories" / "sgan_format").rglob("*.txt")),
        "video": sorted(crowd.rglob("*.mp4")),
    }[target]
    if target == "video":
        # The container's head (and its index) is what the probe reads; the whole files are 10 MB.
        return [p.read_bytes()[:300_000] for p in found[:2]]
    if target == "traj_ucy":  # splines count their lines: a cut file is not a valid seed
        return [p.read_bytes() for p in found[:4]]
    return [b"\n".join(p.read_bytes().split(b"\n")[:300]) for p in found[:4]]


TARGETS: dict[str, Callable[[bytes], None]] = {
    "bvh": bvh_target,
    "checked": checked_target,
    "asf": asf_target,
    "amc": amc_target,
    "zip": zip_target,
    "traj_eth": _trajectory_target("read_eth_obsmat", ".txt"),
    "traj_ucy": _trajectory_target("read_ucy_vsp", ".vsp"),
    "traj_mot": _trajectory_target("read_mot", ".txt"),
    "traj_frame_id_xy": _trajectory_target("read_frame_id_xy", ".txt"),
    "video": video_target,
}


def run_mutations(target: str, runs: int, seed: int, show: int) -> int:
    fn = TARGETS[target]
    starts = seeds(target)
    if not starts:
        print(f"{target}: no seed files under {DATA}")
        return 1
    rng = np.random.default_rng(seed)
    with contextlib.suppress(Exception):  # the first call pays for imports: not in "slowest"
        fn(starts[0])
    counts: collections.Counter[str] = collections.Counter()
    findings: dict[str, tuple[str, str]] = {}
    started = time.perf_counter()
    slowest = 0.0
    for _ in range(runs):
        data = (mutate_zip if target == "zip" else mutate)(starts[int(rng.integers(0, len(starts)))], rng)
        t0 = time.perf_counter()
        try:
            fn(data)
            counts["ok"] += 1
        except MotionModelError as exc:
            if not isinstance(exc, ValueError):
                counts[f"UNDOCUMENTED {type(exc).__name__} (not a ValueError)"] += 1
            else:
                counts[type(exc).__name__] += 1
        except Exception as exc:
            key = f"UNDOCUMENTED {type(exc).__name__}"
            counts[key] += 1
            findings.setdefault(
                key + ": " + str(exc)[:80],
                (hashlib.sha256(data).hexdigest()[:12], traceback.format_exc(limit=-3)),
            )
        slowest = max(slowest, time.perf_counter() - t0)
    elapsed = time.perf_counter() - started
    bad = sum(n for k, n in counts.items() if k.startswith("UNDOCUMENTED"))
    print(f"{target}: {runs} mutated inputs in {elapsed:.1f} s (slowest {slowest:.2f} s), seed {seed}")
    for key, n in counts.most_common():
        print(f"  {n:6d}  {key}")
    print(f"  exceptions outside the documented errors: {bad}")
    for key, (digest, tb) in list(findings.items())[:show]:
        print(f"--- {key} (input sha256 {digest})\n{tb}")
    return 1 if bad else 0


def _instrument_motionmodel(atheris: Any) -> int:
    """Coverage on motionmodel's own functions only: ``atheris.instrument_all`` would also take
    numpy, scipy and numba (19,625 functions, minutes under load) for branches we do not own."""
    count = 0
    for module_name, module in list(sys.modules.items()):
        if not module_name.startswith("motionmodel"):
            continue
        for obj in list(vars(module).values()):
            members = (
                [obj] if inspect.isfunction(obj) else list(vars(obj).values()) if inspect.isclass(obj) else []
            )
            for fn in members:
                if inspect.isfunction(fn) and fn.__module__ == module_name:
                    atheris.instrument_func(fn)
                    count += 1
    return count


def run_atheris(target: str, runs: int, seconds: int) -> int:
    import atheris

    fn = TARGETS[target]
    corpus = Path(tempfile.mkdtemp(prefix=f"fuzz-{target}-"))
    # Every fourth seed: libFuzzer's own mutations spread from there, and a smaller corpus
    # leaves more of a bounded run to them.
    for k, data in enumerate(seeds(target)[::4]):
        (corpus / f"seed{k}").write_bytes(data)

    def one(data: bytes) -> None:
        try:
            fn(data)
        except MotionModelError as exc:
            if not isinstance(exc, ValueError):
                raise

    # Warm up first: numba compiles the kernels on the first call (seconds, and much slower
    # once instrumented), which libFuzzer would report as a timeout.
    for data in seeds(target)[:3]:
        one(data)
    # -max_len: headers of the seeds are up to ~60 kB; -timeout: a slow input is a finding too;
    # findings go beside the corpus, not into the working directory.
    argv = [
        sys.argv[0],
        str(corpus),
        f"-runs={runs}",
        f"-max_total_time={seconds}",
        "-max_len=200000",
        "-timeout=20",
        "-rss_limit_mb=3000",
        f"-artifact_prefix={corpus}/",
    ]
    print(f"atheris: {target}, {runs} runs or {seconds} s, corpus and findings in {corpus}", flush=True)
    _instrument_motionmodel(atheris)
    atheris.Setup(argv, one)
    atheris.Fuzz()
    return 0


def main() -> int:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("mode", choices=["mutate", "atheris"])
    parser.add_argument("--target", choices=[*TARGETS, "all"], default="all")
    parser.add_argument("--runs", type=int, default=20_000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--show", type=int, default=5, help="tracebacks to print")
    parser.add_argument("--seconds", type=int, default=600, help="atheris: stop after this long")
    args = parser.parse_args()
    if args.mode == "atheris":
        if args.target == "all":
            parser.error("atheris runs one target at a time: --target NAME")
        return run_atheris(args.target, args.runs, args.seconds)
    targets = list(TARGETS) if args.target == "all" else [args.target]
    return max(run_mutations(t, args.runs, args.seed, args.show) for t in targets)


if __name__ == "__main__":
    sys.exit(main())
