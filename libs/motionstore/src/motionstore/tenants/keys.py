"""API keys: generation, and the digest that is stored instead of the key."""

from __future__ import annotations

import hashlib
import hmac
import secrets
from dataclasses import dataclass

KEY_SCHEME = "mmk"


@dataclass(frozen=True)
class NewKey:
    """A freshly generated key: ``plaintext`` is shown once, only ``prefix`` and ``digest`` are kept."""

    plaintext: str
    prefix: str
    digest: str


def digest_key(plaintext: str) -> str:
    """SHA-256 hex digest of a key.

    A fast hash is enough here: keys carry 256 random bits, so unlike passwords they cannot be
    guessed from a dictionary, and a slow KDF would only slow every request down.
    """
    return hashlib.sha256(plaintext.encode()).hexdigest()


def generate_key() -> NewKey:
    """A new key ``mmk_<prefix>_<secret>`` with a 12-hex-digit public prefix and a 256-bit secret."""
    prefix = secrets.token_hex(6)
    plaintext = f"{KEY_SCHEME}_{prefix}_{secrets.token_urlsafe(32)}"
    return NewKey(plaintext=plaintext, prefix=prefix, digest=digest_key(plaintext))


def key_from_plaintext(plaintext: str) -> NewKey:
    """Adopt a key chosen by an operator (``MOTIONMODEL_BOOTSTRAP_API_KEY``).

    Keys in our own format keep their prefix; any other string gets a prefix derived from its
    digest, so it can still be looked up without storing it.
    """
    parts = plaintext.split("_")
    digest = digest_key(plaintext)
    prefix = parts[1] if len(parts) >= 3 and parts[0] == KEY_SCHEME and parts[1] else "x" + digest[:11]
    return NewKey(plaintext=plaintext, prefix=prefix, digest=digest)


def matches(plaintext: str, digest: str) -> bool:
    """Constant-time comparison of a presented key with a stored digest."""
    return hmac.compare_digest(digest_key(plaintext), digest)
