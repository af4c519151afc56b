"""The API fixtures (an app on SQLite, a recording queue, two tenants) for the client's tests."""

from tests.api.conftest import api, bandai2_clips

__all__ = ["api", "bandai2_clips"]
