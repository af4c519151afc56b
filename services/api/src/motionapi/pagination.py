"""Listing pieces every resource shares: bounded ``offset``/``limit`` query parameters and a
generic page body (``class MotionPage(Page[MotionOut])``)."""

from __future__ import annotations

from typing import Annotated, Generic, TypeVar

from fastapi import Query
from pydantic import BaseModel

# Far beyond any listing, far inside a 64-bit OFFSET (9223372036854775808 overflowed it).
MAX_OFFSET = 1_000_000_000
MAX_LIMIT = 500

Offset = Annotated[int, Query(ge=0, le=MAX_OFFSET, description="items to skip")]
Limit = Annotated[int, Query(ge=1, le=MAX_LIMIT, description="items per page")]

T = TypeVar("T")


class Page(BaseModel, Generic[T]):
    """One page of a listing: the items, the total matching the filters, and the window."""

    items: list[T]
    total: int
    offset: int
    limit: int
