"""Both blob stores honour the same contract; keys cannot escape the store."""

from __future__ import annotations

import io
from pathlib import Path

import pytest
from sqlalchemy.engine import Engine

from motionstore.blobs import (
    BlobNotFound,
    BlobStore,
    DatabaseBlobStore,
    LocalDiskBlobStore,
    blob_store_from_url,
)


@pytest.fixture(params=["disk", "database"])
def store(request: pytest.FixtureRequest, tmp_path: Path, engine: Engine) -> BlobStore:
    if request.param == "disk":
        return LocalDiskBlobStore(tmp_path / "blobs")
    return DatabaseBlobStore(engine)


def test_put_get_overwrite_delete(store: BlobStore) -> None:
    assert store.put("a/b.bvh", io.BytesIO(b"one")) == 3
    assert store.exists("a/b.bvh") and store.get("a/b.bvh") == b"one"
    store.put("a/b.bvh", io.BytesIO(b"two!"))
    assert store.get("a/b.bvh") == b"two!"
    store.delete("a/b.bvh")
    store.delete("a/b.bvh")
    assert not store.exists("a/b.bvh")
    with pytest.raises(BlobNotFound):
        store.get("a/b.bvh")


@pytest.mark.parametrize("key", ["../x", "/etc/passwd", "a/../../x", "a//b", "a\\b", ""])
def test_unsafe_keys_are_refused(store: BlobStore, key: str) -> None:
    with pytest.raises(ValueError, match="invalid blob key"):
        store.put(key, io.BytesIO(b"x"))


def test_failed_disk_write_leaves_no_file(tmp_path: Path) -> None:
    class Broken(io.RawIOBase):
        def readinto(self, buffer: object) -> int:
            raise OSError("disk on fire")

    store = LocalDiskBlobStore(tmp_path)
    with pytest.raises(OSError, match="disk on fire"):
        store.put("k", Broken())  # type: ignore[arg-type]
    assert [p.name for p in tmp_path.iterdir()] == []


def test_store_from_url(tmp_path: Path, engine: Engine) -> None:
    assert isinstance(blob_store_from_url(f"file://{tmp_path}", engine=engine), LocalDiskBlobStore)
    assert isinstance(blob_store_from_url("database", engine=engine), DatabaseBlobStore)
    with pytest.raises(ValueError, match="expected 'file://<directory>' or 'database'"):
        blob_store_from_url("s3://bucket", engine=engine)
