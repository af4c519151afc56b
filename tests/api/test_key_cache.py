"""The key cache: a checked key costs no query for ``auth_cache_ttl_s``, and no longer than that."""

from __future__ import annotations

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
