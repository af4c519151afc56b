"""The callback URL check: hostile forms refused, public and allow-listed targets accepted."""

from __future__ import annotations

import pytest

from motionstore.callbacks import MAX_URL_LENGTH, AllowList, check_callback_url
from motionstore.errors import InvalidInput

# The 24 forms of issue 11 and their relatives: metadata services, private and special ranges,
# numeric spellings of loopback, credentials, other schemes, a URL over the length limit.
HOSTILE = [
    "http://169.254.169.254/latest/meta-data/",
    "http://[fd00:ec2::254]/latest/meta-data/",
    "http://10.0.0.1/hook",
    "http://172.16.0.1/hook",
    "http://192.168.1.1/hook",
    "http://metadata.google.internal/computeMetadata/v1/",
    "http://2130706433/hook",
    "http://0x7f000001/hook",
    "http://user:pass@example.com/hook",
    "http://127.0.0.1:8000/v1/jobs",
    "http://localhost/hook",
    "http://[::1]/hook",
    "http://0.0.0.0/hook",
    "http://127.1/hook",
    "http://0177.0.0.1/hook",
    "http://[::ffff:127.0.0.1]/hook",
    "ftp://example.com/hook",
    "file:///etc/passwd",
    "gopher://127.0.0.1:6379/_FLUSHALL",
    "http://100.64.0.1/hook",
    "http://[fe80::1]/hook",
    "http://example.com@127.0.0.1/hook",
    "http://224.0.0.1/hook",
    "https://hooks.example.com/" + "a" * (MAX_URL_LENGTH + 100),
    "http://localhost./hook",
    "javascript:alert(1)",
    "http:///hook",
    "http://[::]/hook",
    "http://router.lan/hook",
    "http://127.0.0.1:99999/hook",
]


def no_dns(host: str, port: int) -> list[str]:
    raise OSError("no DNS in this test")


@pytest.mark.parametrize("url", HOSTILE)
def test_hostile_urls_are_refused(url: str) -> None:
    with pytest.raises(InvalidInput) as info:
        check_callback_url(url, resolve=no_dns, require_resolution=False)
    assert info.value.problems[0].file == "callback_url"


def test_a_name_is_judged_by_every_address_it_resolves_to() -> None:
    def rebinding(host: str, port: int) -> list[str]:
        return ["93.184.215.14", "10.0.0.7"]

    with pytest.raises(InvalidInput, match=r"resolves to 10\.0\.0\.7"):
        check_callback_url("https://hooks.example.com/x", resolve=rebinding)
    target = check_callback_url("https://hooks.example.com/x", resolve=lambda h, p: ["93.184.215.14"])
    assert target.addresses == ("93.184.215.14",) and target.port == 443


def test_a_name_that_does_not_resolve_is_refused_only_when_resolution_is_required() -> None:
    assert check_callback_url("https://hooks.example.com/x", resolve=no_dns, require_resolution=False)
    with pytest.raises(InvalidInput, match="does not resolve"):
        check_callback_url("https://hooks.example.com/x", resolve=no_dns)


def test_the_allow_list_admits_named_hosts_and_networks() -> None:
    allow = AllowList.parse(["127.0.0.1", "10.0.0.0/8", "receiver", " ", "::1"])
    assert check_callback_url("http://127.0.0.1:9/hook", allow=allow, resolve=no_dns).host == "127.0.0.1"
    assert check_callback_url("http://[::1]:9/hook", allow=allow, resolve=no_dns)
    assert check_callback_url("http://receiver:8080/hook", allow=allow, resolve=no_dns).port == 8080
    assert check_callback_url("http://hooks.corp/x", allow=allow, resolve=lambda h, p: ["10.1.2.3"])
    with pytest.raises(InvalidInput):
        check_callback_url("http://192.168.0.1/", allow=allow, resolve=no_dns)
    with pytest.raises(ValueError, match="allow-list entry"):
        AllowList.parse(["not a host!"])
