"""Which ``callback_url`` a job may have: the one check, used by the API on submit and by the worker
before every delivery (and every redirect).

Only http(s), no credentials, at most :data:`MAX_URL_LENGTH` characters, and a host whose every
address is public (not loopback, private, link-local, CGNAT, multicast, reserved, unspecified,
nor such an address mapped into IPv6), unless an allow-list entry (a host name or a CIDR network,
the ``MOTIONMODEL_WEBHOOK_ALLOW`` setting) names it. Numeric host spellings that resolvers accept
(``2130706433``, ``0x7f000001``, ``0177.0.0.1``, ``127.1``) are resolved like any name and so are
judged by the address they mean.
"""

from __future__ import annotations

import ipaddress
import socket
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from urllib.parse import urlsplit

from motionstore.errors import FileProblem, InvalidInput

MAX_URL_LENGTH = 2000
FIELD = "callback_url"

# Names that only mean something inside a network (cloud metadata, mDNS, the host itself).
_PRIVATE_SUFFIXES = (".internal", ".local", ".localhost", ".localdomain", ".home.arpa", ".lan")
_PRIVATE_NAMES = frozenset({"localhost", "localhost.localdomain", "metadata", "metadata.google.internal"})

IPAddress = ipaddress.IPv4Address | ipaddress.IPv6Address
IPNetwork = ipaddress.IPv4Network | ipaddress.IPv6Network
Resolver = Callable[[str, int], Sequence[str]]


def _refuse(reason: str) -> InvalidInput:
    return InvalidInput(f"{FIELD}: {reason}", [FileProblem(file=FIELD, reason=reason)])


@dataclass(frozen=True)
class AllowList:
    """Hosts and networks that callbacks may reach even though they are not public."""

    hosts: frozenset[str] = frozenset()
    networks: tuple[IPNetwork, ...] = ()

    @classmethod
    def parse(cls, entries: Iterable[str]) -> AllowList:
        """From setting entries: ``hooks.example.test``, ``127.0.0.1``, ``10.0.0.0/8``, ``::1``.

        Raises ``ValueError`` naming an entry that is neither a host name nor a network.
        """
        hosts, networks = set(), []
        for raw in entries:
            entry = raw.strip().lower().rstrip(".")
            if not entry:
                continue
            try:
                networks.append(ipaddress.ip_network(entry.strip("[]"), strict=False))
            except ValueError:
                if not entry.replace("-", "").replace(".", "").isalnum() or not entry.isascii():
                    raise ValueError(
                        f"webhook allow-list entry {raw!r}: expected a host name or a CIDR"
                    ) from None
                hosts.add(entry)
        return cls(frozenset(hosts), tuple(networks))

    def allows_host(self, host: str) -> bool:
        return host in self.hosts

    def allows_address(self, address: IPAddress) -> bool:
        return any(address in network for network in self.networks)


def is_public(address: IPAddress) -> bool:
    """Whether ``address`` is a globally routable unicast address (IPv4-mapped IPv6 by its IPv4)."""
    if isinstance(address, ipaddress.IPv6Address) and address.ipv4_mapped is not None:
        address = address.ipv4_mapped
    return address.is_global and not address.is_multicast


def system_resolver(host: str, port: int) -> list[str]:
    """Every address ``host`` resolves to (``socket.gaierror`` when it does not)."""
    return sorted({str(info[4][0]) for info in socket.getaddrinfo(host, port, type=socket.SOCK_STREAM)})


@dataclass(frozen=True)
class Target:
    """A checked callback: the URL, its host and port, and the addresses it resolved to."""

    url: str
    host: str
    port: int
    addresses: tuple[str, ...]


def check_callback_url(
    url: str,
    *,
    allow: AllowList | None = None,
    resolve: Resolver | None = system_resolver,
    require_resolution: bool = True,
) -> Target:
    """``url`` checked as a callback target, or :class:`InvalidInput` naming ``callback_url`` and why.

    ``resolve`` looks the host up (every address must be public or allowed); with
    ``require_resolution=False`` (the API at submit time) a name that does not resolve yet is
    accepted, since the worker checks again before every delivery. ``resolve=None`` checks the
    form only.
    """
    allow = allow or AllowList()
    if len(url) > MAX_URL_LENGTH:
        raise _refuse(f"longer than {MAX_URL_LENGTH} characters")
    if not url.isascii() or any(c.isspace() or ord(c) < 32 or ord(c) == 127 for c in url):
        raise _refuse("must be ASCII without spaces or control characters (percent-encode the rest)")
    try:
        parts = urlsplit(url)
        port = parts.port
    except ValueError as exc:
        raise _refuse(f"not a valid URL: {exc}") from None
    if parts.scheme not in ("http", "https"):
        raise _refuse("must be an http:// or https:// URL")
    if parts.username is not None or parts.password is not None or "@" in parts.netloc:
        raise _refuse("must not carry credentials (user:password@); the callback is signed instead")
    host = (parts.hostname or "").rstrip(".")
    if not host:
        raise _refuse("has no host")
    port = port or (443 if parts.scheme == "https" else 80)
    literal: IPAddress | None
    try:
        literal = ipaddress.ip_address(host)
    except ValueError:
        # Resolvers read 2130706433, 0x7f000001, 0177.0.0.1 and 127.1 as addresses too.
        literal = _inet_aton(host)
    if literal is not None:
        if not (is_public(literal) or allow.allows_address(literal)):
            raise _refuse(f"{host} is not a public address")
        return Target(url, host, port, (str(literal),))
    if allow.allows_host(host):
        return Target(url, host, port, ())
    if host in _PRIVATE_NAMES or host.endswith(_PRIVATE_SUFFIXES) or "." not in host:
        raise _refuse(f"{host} is not a public host name")
    if resolve is None:
        return Target(url, host, port, ())
    try:
        addresses = tuple(resolve(host, port))
    except (OSError, UnicodeError):
        addresses = ()
    if not addresses:
        if require_resolution:
            raise _refuse(f"{host} does not resolve")
        return Target(url, host, port, ())
    for text in addresses:
        address = ipaddress.ip_address(text.split("%")[0])
        if not (is_public(address) or allow.allows_address(address)):
            raise _refuse(f"{host} resolves to {address}, which is not a public address")
    return Target(url, host, port, addresses)


def _inet_aton(host: str) -> ipaddress.IPv4Address | None:
    """The address of an inet_aton spelling (decimal, hex or octal parts), else None."""
    if not all(c.isalnum() or c == "." for c in host):
        return None
    try:
        return ipaddress.IPv4Address(socket.inet_aton(host))
    except OSError:
        return None
