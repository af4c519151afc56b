"""The key cache: a checked key costs no query for ``auth_cache_ttl_s``, and no longer than that."""

from __future__ import annotations

import asyncio
import datetime as dt

from sqlalchemy import update

from motionapi.key_cache import KeyCache
from motionstore.tenants.tables import ApiKey, Tenant

from .conftest import Api


class FakeClock:
    def __init__(self) -> None:
        self.now = 100.0

    def __call__(self) -> float:
        return self.now


def test_a_key_is_remembered_for_its_ttl_then_forgotten() -> None:
    clock = FakeClock()
    cache = KeyCache(ttl_s=5.0, clock=clock)
    tenant = Tenant(name="acme")
    cache.put("mmk_abc_secret", tenant)
    clock.now += 4.9
    assert cache.get("mmk_abc_secret") is tenant
    assert cache.get("mmk_abc_other") is None
    clock.now += 0.2
    assert cache.get("mmk_abc_secret") is None


def test_the_oldest_key_goes_first_when_full_and_zero_ttl_keeps_nothing() -> None:
    cache = KeyCache(ttl_s=60.0, size=2)
    tenants = [Tenant(name=f"t{i}") for i in range(3)]
    for i, tenant in enumerate(tenants):
        cache.put(f"key-{i}", tenant)
    assert cache.get("key-0") is None
    assert cache.get("key-2") is tenants[2]
    off = KeyCache(ttl_s=0.0)
    off.put("key", tenants[0])
    assert off.get("key") is None


def test_the_cache_never_holds_a_plaintext_key() -> None:
    cache = KeyCache(ttl_s=60.0)
    cache.put("mmk_abc_verysecret", Tenant(name="acme"))
    assert not any("verysecret" in digest for digest in cache._entries)


class SlowLookup:
    """A database lookup that answers ``tenant`` when released, counting its calls."""

    def __init__(self, tenant: Tenant | None) -> None:
        self.tenant = tenant
        self.calls = 0
        self.release = asyncio.Event()

    async def __call__(self) -> Tenant | None:
        self.calls += 1
        await self.release.wait()
        return self.tenant


def test_requests_that_miss_a_key_together_share_one_lookup_and_a_later_miss_looks_again() -> None:
    clock = FakeClock()
    cache = KeyCache(ttl_s=5.0, clock=clock)
    tenant = Tenant(name="acme")

    async def scenario() -> tuple[list[Tenant | None], int, int]:
        lookup = SlowLookup(tenant)
        waiting = [asyncio.ensure_future(cache.authenticate("mmk_abc_secret", lookup)) for _ in range(8)]
        await asyncio.sleep(0.01)
        lookup.release.set()
        answers = await asyncio.gather(*waiting)
        first_calls = lookup.calls
        clock.now += 5.0  # expired: the next request asks the database again
        await cache.authenticate("mmk_abc_secret", lookup)
        return answers, first_calls, lookup.calls

    answers, first_calls, calls = asyncio.run(scenario())
    assert first_calls == 1 and calls == 2
    assert all(answer is tenant for answer in answers)


def test_a_waiter_that_goes_away_leaves_the_lookup_to_the_others_and_a_wrong_key_is_shared_not_kept() -> None:
    cache = KeyCache(ttl_s=5.0)

    async def scenario() -> tuple[list[Tenant | None], int]:
        lookup = SlowLookup(None)
        gone = asyncio.ensure_future(cache.authenticate("mmk_nope_wrong", lookup))
        staying = [asyncio.ensure_future(cache.authenticate("mmk_nope_wrong", lookup)) for _ in range(3)]
        await asyncio.sleep(0.01)
        gone.cancel()
        lookup.release.set()
        return await asyncio.gather(*staying), lookup.calls

    answers, calls = asyncio.run(scenario())
    assert answers == [None, None, None] and calls == 1
    assert cache.get("mmk_nope_wrong") is None


def test_a_revoked_key_is_refused_once_its_cache_entry_expires(api: Api) -> None:
    clock = FakeClock()
    api.runtime.keys = KeyCache(ttl_s=5.0, clock=clock)
    assert api.client.get("/v1/motions", headers=api.auth()).status_code == 200
    with api.runtime.sessions() as session:
        session.execute(update(ApiKey).values(revoked_at=dt.datetime.now(dt.UTC)))
        session.commit()
    # Within the TTL the process still trusts what it checked (the documented price) ...
    assert api.client.get("/v1/motions", headers=api.auth()).status_code == 200
    clock.now += 5.0
    # ... and after it the key is looked up again and refused.
    response = api.client.get("/v1/motions", headers=api.auth())
    assert response.status_code == 401
    assert response.json()["type"] == "/problems/unauthorized"


def test_a_wrong_key_is_not_remembered(api: Api) -> None:
    assert api.client.get("/v1/motions", headers=api.auth("mmk_nope_wrong")).status_code == 401
    assert api.runtime.keys.get("mmk_nope_wrong") is None
