"""Blobs: the store behind one interface (disk or database), its metadata table and repository."""

from motionstore.blobs.store import (
    BlobNotFound,
    BlobStore,
    DatabaseBlobStore,
    LocalDiskBlobStore,
    blob_store_from_url,
    check_key,
)

__all__ = [
    "BlobNotFound",
    "BlobStore",
    "DatabaseBlobStore",
    "LocalDiskBlobStore",
    "blob_store_from_url",
    "check_key",
]
