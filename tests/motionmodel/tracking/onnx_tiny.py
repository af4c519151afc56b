"""A tiny ONNX detector written byte by byte (no onnx package needed): it ignores its image and
always outputs the same YOLOv5-style rows, so a test knows exactly which people it "sees"."""

from __future__ import annotations

from pathlib import Path

import numpy as np

# Field numbers from onnx.proto (ModelProto, GraphProto, NodeProto, TensorProto, ValueInfoProto).
_FLOAT, _INT64 = 1, 7


def _varint(n: int) -> bytes:
    out = b""
    while True:
        b, n = n & 0x7F, n >> 7
        if n:
            out += bytes([b | 0x80])
        else:
            return out + bytes([b])


def _int(field: int, value: int) -> bytes:
    return _varint(field << 3) + _varint(value)


def _bytes(field: int, data: bytes) -> bytes:
    return _varint((field << 3) | 2) + _varint(len(data)) + data


def _str(field: int, text: str) -> bytes:
    return _bytes(field, text.encode())


def _tensor(name: str, arr: np.ndarray) -> bytes:
    dtype = _FLOAT if arr.dtype == np.float32 else _INT64
    return b"".join(_int(1, d) for d in arr.shape) + _int(2, dtype) + _str(8, name) + _bytes(9, arr.tobytes())


def _value_info(name: str, shape: tuple[int, ...]) -> bytes:
    dims = b"".join(_bytes(1, _int(1, d)) for d in shape)
    return _str(1, name) + _bytes(2, _bytes(1, _int(1, _FLOAT) + _bytes(2, dims)))


def _node(op: str, inputs: list[str], outputs: list[str], attrs: tuple[bytes, ...] = ()) -> bytes:
    return (
        b"".join(_str(1, i) for i in inputs)
        + b"".join(_str(2, o) for o in outputs)
        + _str(4, op)
        + b"".join(_bytes(5, a) for a in attrs)
    )


def write_constant_detector(path: Path, rows: np.ndarray, input_size: tuple[int, int]) -> Path:
    """An ONNX model mapping a (1, 3, H, W) image to the constant (1, N, 6) ``rows``.

    The output depends on the input through ``mean(image) * 0``, so OpenCV runs a real graph.
    """
    rows = np.asarray(rows, dtype=np.float32).reshape(1, -1, 6)
    w, h = input_size
    axes = _str(1, "axes") + b"".join(_int(8, a) for a in (1, 2, 3)) + _int(20, 7)
    keepdims = _str(1, "keepdims") + _int(3, 1) + _int(20, 2)
    graph = (
        _bytes(1, _node("ReduceMean", ["images"], ["m"], (axes, keepdims)))
        + _bytes(1, _node("Reshape", ["m", "shape"], ["r"]))
        + _bytes(1, _node("Mul", ["r", "zero"], ["z"]))
        + _bytes(1, _node("Add", ["z", "rows"], ["output"]))
        + _str(2, "constant-detector")
        + _bytes(5, _tensor("shape", np.array([1, 1, 1], np.int64)))
        + _bytes(5, _tensor("zero", np.zeros(1, np.float32)))
        + _bytes(5, _tensor("rows", rows))
        + _bytes(11, _value_info("images", (1, 3, h, w)))
        + _bytes(12, _value_info("output", rows.shape))
    )
    model = (
        _int(1, 7) + _str(2, "motionmodel-tests") + _bytes(7, graph) + _bytes(8, _str(1, "") + _int(2, 13))
    )
    path.write_bytes(model)
    return path
