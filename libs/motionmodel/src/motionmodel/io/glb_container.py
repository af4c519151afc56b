"""The GLB container: a JSON chunk and one binary chunk behind a 12-byte header (glTF 2.0, ch. 4.4)."""

from __future__ import annotations

import json
import struct
from typing import Any

from motionmodel.errors import GLTFParseError

MAGIC = 0x46546C67  # "glTF"
CHUNK_JSON = 0x4E4F534A  # "JSON"
CHUNK_BIN = 0x004E4942  # "BIN\0"

# glTF enums used by our files.
FLOAT = 5126
UNSIGNED_BYTE = 5121
UNSIGNED_SHORT = 5123
UNSIGNED_INT = 5125
ARRAY_BUFFER = 34962
ELEMENT_ARRAY_BUFFER = 34963


def pack_glb(document: dict[str, Any], binary: bytes) -> bytes:
    """A GLB file from a glTF JSON document and its buffer 0 (``binary``)."""
    text = json.dumps(document, separators=(",", ":"), allow_nan=False).encode("utf-8")
    # The JSON chunk pads with spaces and the binary chunk with zeros, to 4-byte boundaries.
    text += b" " * (-len(text) % 4)
    binary += b"\0" * (-len(binary) % 4)
    parts = [struct.pack("<II", len(text), CHUNK_JSON), text]
    if binary:
        parts += [struct.pack("<II", len(binary), CHUNK_BIN), binary]
    body = b"".join(parts)
    return struct.pack("<III", MAGIC, 2, 12 + len(body)) + body


def unpack_glb(data: bytes, *, source: str | None = None) -> tuple[dict[str, Any], bytes]:
    """The JSON document and the binary chunk (empty if none) of a GLB file.

    Raises
    ------
    GLTFParseError naming the byte offset when the header or a chunk is malformed
    """
    if len(data) < 20:
        raise GLTFParseError(f"{len(data)} bytes is too short for a GLB file", source=source)
    magic, version, length = struct.unpack_from("<III", data, 0)
    if magic != MAGIC:
        raise GLTFParseError("not a GLB file (the first 4 bytes are not 'glTF')", source=source)
    if version != 2:
        raise GLTFParseError(f"GLB version {version}; only version 2 is supported", source=source)
    if length > len(data):
        raise GLTFParseError(f"header declares {length} bytes, the file has {len(data)}", source=source)
    chunks: dict[int, bytes] = {}
    offset = 12
    while offset + 8 <= length:
        size, kind = struct.unpack_from("<II", data, offset)
        if offset + 8 + size > length:
            raise GLTFParseError(f"chunk at byte {offset} runs past the end of the file", source=source)
        chunks.setdefault(kind, data[offset + 8 : offset + 8 + size])
        offset += 8 + size
    if CHUNK_JSON not in chunks:
        raise GLTFParseError("no JSON chunk", source=source)
    try:
        document = json.loads(chunks[CHUNK_JSON].decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise GLTFParseError(f"JSON chunk is not valid JSON: {exc}", source=source) from None
    if not isinstance(document, dict):
        raise GLTFParseError("JSON chunk is not an object", source=source)
    return document, chunks.get(CHUNK_BIN, b"")
