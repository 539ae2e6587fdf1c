"""Key management and request authorisation.

Keys are ``sdb_`` + 32 random bytes (URL-safe base64): with that much entropy a plain SHA-256 is the right
hash (no salt or slow KDF is needed; those protect guessable passwords). Comparison is by hash lookup.
"""

from __future__ import annotations

import hashlib
import re
import secrets
from dataclasses import dataclass

from sqlalchemy import select, update
from sqlalchemy.orm import Session

from app.auth.models import ROLES, ApiKey
from app.errors import Conflict, Forbidden, Invalid, NotFound, Unauthorized
from app.proxy import is_loopback
from app.timeutil import utcnow

RANK = {r: i for i, r in enumerate(ROLES)}


@dataclass(frozen=True)
class Principal:
    """Who is asking: a key (id, name, role) or the open-local development mode."""

    role: str
    key_id: int | None
    label: str  # what a batch records as created_by


def _hash(key: str) -> str:
    return hashlib.sha256(key.encode()).hexdigest()


KEY_PATTERN = re.compile(r"^sdb_[A-Za-z0-9_-]{32,200}$")


def create_key(db: Session, role: str, name: str = "", key: str | None = None) -> tuple[ApiKey, str]:
    """A new key for ``role``: random, or ``key`` when one is given (a secret handed to a container), which must
    look like one of ours (``sdb_`` and at least 32 URL-safe characters) and not be registered already."""
    if role not in ROLES:
        raise Invalid.at("role", role, f"one of {', '.join(ROLES)}")
    if key is None:
        key = "sdb_" + secrets.token_urlsafe(32)
    elif not KEY_PATTERN.match(key):
        raise Invalid.at("key", key[:4] + "…", "a key is sdb_ followed by 32 to 200 URL-safe characters "
                         "(letters, digits, - and _)")
    elif db.scalar(select(ApiKey.id).where(ApiKey.key_hash == _hash(key))) is not None:
        raise Conflict("that key is registered already", [{"field": "key", "value": key[:12] + "…",
                                                            "message": "already registered"}])
    row = ApiKey(name=name[:100], role=role, prefix=key[:12], key_hash=_hash(key))
    db.add(row)
    db.commit()
    return row, key


def bootstrap_admin(db: Session, key: str | None = None) -> tuple[ApiKey, str] | None:
    """The store's first admin key, made only while it has no admin key that works: ``key`` when given, else a
    new one. None when there is one already (so a container can run this at every start)."""
    active = db.scalar(select(ApiKey.id).where(ApiKey.role == "admin", ApiKey.revoked_at.is_(None)).limit(1))
    if active is not None:
        return None
    return create_key(db, "admin", "bootstrap", key)


def list_keys(db: Session) -> list[ApiKey]:
    return list(db.scalars(select(ApiKey).order_by(ApiKey.id)))


def revoke_key(db: Session, key_id: int) -> ApiKey:
    row = db.get(ApiKey, key_id)
    if row is None:
        raise NotFound(f"no API key {key_id}", [{"field": "key", "value": key_id, "message": "unknown"}])
    if row.revoked_at is None:
        db.execute(update(ApiKey).where(ApiKey.id == key_id).values(revoked_at=utcnow()))
        db.commit()
        db.refresh(row)
    return row


def principal_for(db: Session, authorization: str | None) -> Principal | None:
    """The key named by an ``Authorization: Bearer …`` header; None without a header; 401 for a bad key."""
    if not authorization:
        return None
    scheme, _, token = authorization.partition(" ")
    if scheme.lower() != "bearer" or not token.strip():
        raise Unauthorized("the Authorization header must be 'Bearer <key>'",
                           [{"field": "Authorization", "value": scheme, "message": "Bearer scheme expected"}])
    row = db.scalar(select(ApiKey).where(ApiKey.key_hash == _hash(token.strip())))
    if row is None or row.revoked_at is not None:
        raise Unauthorized("unknown or revoked API key",
                           [{"field": "Authorization", "value": token.strip()[:12] + "…", "message": "not a valid key"}])
    return Principal(row.role, row.id, f"key {row.id} ({row.name or row.prefix})")


def _a(role: str) -> str:
    """The role with its article: "a writer", "an admin"."""
    return f"{'an' if role[:1] in 'aeiou' else 'a'} {role}"


def authorise(db: Session, authorization: str | None, client_host: str | None, need: str, write_auth: str,
              read_auth: str, local: bool | None = None) -> Principal:
    """The principal for a request that needs role ``need`` (reader | writer | admin), or 401/403. ``local``:
    whether the request counts as from this host (``app.proxy.is_local``; by default, a loopback address)."""
    p = principal_for(db, authorization)
    if p is not None:
        if RANK[p.role] < RANK[need]:
            raise Forbidden(f"this needs {_a(need)} key; key {p.key_id} is {_a(p.role)} key",
                            [{"field": "Authorization", "value": p.role, "message": f"{need} role needed"}])
        return p
    if need == "reader" and read_auth == "open":
        return Principal("reader", None, "anonymous")
    if write_auth == "open-local" and (is_loopback(client_host) if local is None else local):
        return Principal("admin", None, f"open-local {client_host}")
    if write_auth == "open-local" and is_loopback(client_host):  # loopback, yet not local: a proxy's (app/proxy.py)
        raise Unauthorized(f"this needs {_a(need)} key: the request from {client_host} is not local for open-local: it "
                           "was forwarded (X-Forwarded-For or Forwarded) by a proxy not in STABDB_TRUSTED_PROXIES, or "
                           "came from a trusted proxy without naming its client",
                           [{"field": "X-Forwarded-For", "value": client_host, "message": "not a local client"}])
    raise Unauthorized(f"this needs {_a(need)} key: send 'Authorization: Bearer <key>' "
                       f"(create one with `stabdb keys create --role {need}`)",
                       [{"field": "Authorization", "value": None, "message": f"{need} key required"}])
