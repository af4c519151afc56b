"""Blob storage behind one interface: files on local disk, or rows in the database.

The database store lets API and workers on different hosts share blobs through Postgres with
no extra server; the disk store is the embedded default. Keys are relative POSIX paths made of
``[A-Za-z0-9._-]`` segments (callers build them from ids, never from user file names).
"""

from __future__ import annotations

import os
import re
import shutil
import tempfile
from pathlib import Path
from typing import BinaryIO, Protocol

from sqlalchemy import delete, select
from sqlalchemy.engine import Engine
from sqlalchemy.orm import Session

from motionstore.blobs.tables import BlobContent

_KEY = re.compile(r"^[A-Za-z0-9._-]+(/[A-Za-z0-9._-]+)*$")
_CHUNK = 1 << 20


class BlobNotFound(KeyError):
    """No blob under that key."""


def check_key(key: str) -> str:
    """Return ``key`` if it is a safe relative key, else raise ``ValueError`` naming it."""
    if not _KEY.match(key) or any(part in {".", ".."} for part in key.split("/")):
        raise ValueError(f"invalid blob key {key!r}: expected '/'-separated [A-Za-z0-9._-] segments")
    return key


class BlobStore(Protocol):
    """Where blob bytes live. ``put`` overwrites, so retrying a write with the same key is safe."""

    def put(self, key: str, stream: BinaryIO) -> int:
        """Store the stream's bytes under ``key``; return the number of bytes written."""
        ...

    def get(self, key: str) -> bytes:
        """The bytes under ``key``; :class:`BlobNotFound` if absent."""
        ...

    def delete(self, key: str) -> None:
        """Remove ``key``; absent keys are ignored."""
        ...

    def exists(self, key: str) -> bool:
        """Whether ``key`` holds a blob."""
        ...


class LocalDiskBlobStore:
    """Blobs as files under ``root``; writes go to a temporary file then rename, so never torn."""

    def __init__(self, root: str | os.PathLike[str]) -> None:
        self.root = Path(root)
        self.root.mkdir(parents=True, exist_ok=True)

    def _path(self, key: str) -> Path:
        return self.root / check_key(key)

    def put(self, key: str, stream: BinaryIO) -> int:
        path = self._path(key)
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=".tmp-")
        try:
            with os.fdopen(fd, "wb") as out:
                shutil.copyfileobj(stream, out, _CHUNK)
                size = out.tell()
            os.replace(tmp, path)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
        return size

    def get(self, key: str) -> bytes:
        try:
            return self._path(key).read_bytes()
        except FileNotFoundError:
            raise BlobNotFound(key) from None

    def delete(self, key: str) -> None:
        self._path(key).unlink(missing_ok=True)

    def exists(self, key: str) -> bool:
        return self._path(key).is_file()


class DatabaseBlobStore:
    """Blobs as rows of ``blob_contents`` (``bytea`` on Postgres), each write its own transaction."""

    def __init__(self, engine: Engine) -> None:
        self.engine = engine

    def put(self, key: str, stream: BinaryIO) -> int:
        data = stream.read()
        with Session(self.engine) as session, session.begin():
            session.merge(BlobContent(key=check_key(key), data=data))
        return len(data)

    def get(self, key: str) -> bytes:
        with Session(self.engine) as session:
            data = session.scalar(select(BlobContent.data).where(BlobContent.key == key))
        if data is None:
            raise BlobNotFound(key)
        return bytes(data)

    def delete(self, key: str) -> None:
        with Session(self.engine) as session, session.begin():
            session.execute(delete(BlobContent).where(BlobContent.key == key))

    def exists(self, key: str) -> bool:
        with Session(self.engine) as session:
            return session.scalar(select(BlobContent.key).where(BlobContent.key == key)) is not None


def blob_store_from_url(url: str, *, engine: Engine) -> BlobStore:
    """The store a setting names: ``file:///abs/dir`` or ``file://rel/dir`` (disk), ``database``.

    Raises ``ValueError`` with the accepted forms for anything else.
    """
    if url.startswith("file://"):
        return LocalDiskBlobStore(url.removeprefix("file://"))
    if url in {"database", "db://"}:
        return DatabaseBlobStore(engine)
    raise ValueError(f"blob store {url!r}: expected 'file://<directory>' or 'database'")
