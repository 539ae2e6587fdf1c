"""Which client a request comes from when reverse proxies forward it (STABDB_TRUSTED_PROXIES).

A proxy connects to the server itself, so the connection's address is the proxy's; it names the client in an
``X-Forwarded-For`` or RFC 7239 ``Forwarded`` header, which anyone can also send. ``ClientAddress`` (pure ASGI,
outside everything that looks at the client) believes those headers only from a trusted proxy and then takes the
right-most address that is not itself a trusted proxy: each proxy appends the address it received the request
from, so everything left of the nearest untrusted address was written by someone we do not trust (RFC 7239 §5.2;
MDN, "X-Forwarded-For", "Selecting an IP address"). The request's ``client`` becomes that address, so the rate
limit, the access log and ``created_by`` see the client; ``scope["state"]["local"]`` says whether the request may
count as local for STABDB_WRITE_AUTH=open-local and the loopback exemption of the rate limit:

- a request from a loopback address with no forwarding header is local;
- one that carries a forwarding header its connection's address is not trusted for is not local (it says it was
  forwarded, by a proxy nobody declared: the proxy on the same host that would make every client look local);
- one from a trusted proxy without a forwarding header is not local (the proxy did not say whom it forwarded);
- one resolved through trusted proxies is local when the address found is loopback.

The rules and what ``stabdb serve`` refuses at start: docs/operations.md, Clients behind a reverse proxy.
"""

from __future__ import annotations

import ipaddress
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from functools import lru_cache
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from starlette.types import ASGIApp, Receive, Scope, Send

Network = ipaddress.IPv4Network | ipaddress.IPv6Network
_LOOPBACK = (ipaddress.ip_network("127.0.0.0/8"), ipaddress.ip_network("::1/128"))


@lru_cache(maxsize=4096)
def _ip(text: str) -> ipaddress.IPv4Address | ipaddress.IPv6Address | None:
    """The address ``text`` spells, or None (cached: a server sees the same few addresses over and over)."""
    try:
        return ipaddress.ip_address(text)
    except ValueError:
        return None


def parse_address(token: str) -> str | None:
    """The IP address of one forwarded-for node (``192.0.2.4``, ``192.0.2.4:8080``, ``[2001:db8::1]:80``,
    ``2001:db8::1``, quoted or not), normalised; None for ``unknown``, an obfuscated name (RFC 7239 §6.3) or
    anything else that is not an address."""
    token = token.strip().strip('"').strip()
    if token.startswith("["):
        token = token[1:].partition("]")[0]
    elif token.count(":") == 1:
        token = token.partition(":")[0]
    address = _ip(token)
    return None if address is None else str(address)


def _x_forwarded_for(values: Iterable[str]) -> list[str]:
    return [part for value in values for part in value.split(",")]


def _forwarded(values: Iterable[str]) -> list[str]:
    """The ``for=`` of each forwarded-element of RFC 7239 ``Forwarded`` headers, in order (an element without one
    counts as an unknown node)."""
    out = []
    for value in values:
        for element in value.split(","):
            found = "unknown"
            for pair in element.split(";"):
                name, _, node = pair.partition("=")
                if name.strip().lower() == "for":
                    found = node
            out.append(found)
    return out


@dataclass(frozen=True)
class Client:
    """Where a request comes from: ``host`` is the address the rate limit keys and ``created_by`` records, ``local``
    whether it counts as loopback (module docstring), ``peer`` the connection's own address."""

    host: str | None
    local: bool
    peer: str | None


def is_loopback(host: str | None) -> bool:
    address = None if host is None else _ip(host)
    return address is not None and address.is_loopback


class TrustedProxies:
    """The proxies of STABDB_TRUSTED_PROXIES (addresses and networks)."""

    def __init__(self, networks: Sequence[Network]) -> None:
        self.networks = tuple(networks)

    def trusts(self, host: str | None) -> bool:
        address = None if host is None or not self.networks else _ip(host)
        return address is not None and any(address in n for n in self.networks)

    def _rightmost_untrusted(self, nodes: list[str]) -> str | None:
        """The nearest node that is not a trusted proxy (the left-most when all are); None when the walk meets a
        node that is not an address first (then nobody can say who the client is)."""
        found = None
        for token in reversed(nodes):
            found = parse_address(token)
            if found is None or not self.trusts(found):
                return found
        return found

    def resolve(self, peer: str | None, headers: Iterable[tuple[bytes, bytes]]) -> Client:
        xff, fwd = [], []
        for name, value in headers:
            if name == b"x-forwarded-for":
                xff.append(value.decode("latin-1"))
            elif name == b"forwarded":
                fwd.append(value.decode("latin-1"))
        if not xff and not fwd:
            return Client(peer, is_loopback(peer) and not self.trusts(peer), peer)
        if not self.trusts(peer):
            return Client(peer, False, peer)  # forwarded, by a proxy not declared: believed for nothing
        found = {self._rightmost_untrusted(nodes) for nodes in (_x_forwarded_for(xff), _forwarded(fwd)) if nodes}
        if len(found) != 1 or None in found:  # both headers, disagreeing (one of them the client's), or no address
            return Client(peer, False, peer)
        host = found.pop()
        return Client(host, is_loopback(host), peer)


def _on_this_host(n: Network) -> bool:
    return any(n.version == lo.version and n.subnet_of(lo) for lo in _LOOPBACK)  # type: ignore[arg-type]


def open_local_refusal(host: str, trusted: TrustedProxies) -> str | None:
    """Why ``stabdb serve`` must not start with STABDB_WRITE_AUTH=open-local on ``host``, or None: a non-loopback
    address, or a trusted proxy that is not on this host (both mean clients come over the network)."""
    if not is_loopback("127.0.0.1" if host == "localhost" else host):
        return (f"refusing to serve on {host}: STABDB_WRITE_AUTH=open-local opens writes without a key; use "
                "STABDB_WRITE_AUTH=required (and `stabdb keys create`) on a non-loopback address")
    remote = [str(n) for n in trusted.networks if not _on_this_host(n)]
    if remote:
        return (f"refusing to start: STABDB_WRITE_AUTH=open-local with STABDB_TRUSTED_PROXIES naming {', '.join(remote)}, "
                "a proxy on another host that forwards clients from the network; use STABDB_WRITE_AUTH=required")
    return None


_trusted: tuple[object, TrustedProxies] | None = None


def trusted_proxies() -> TrustedProxies:
    """STABDB_TRUSTED_PROXIES, made once per settings object."""
    global _trusted
    from app.config import get_settings

    s = get_settings()
    if _trusted is None or _trusted[0] is not s:
        _trusted = (s, TrustedProxies(s.trusted_proxies))
    return _trusted[1]


_FORWARDING = (b"x-forwarded-for", b"forwarded")


class ClientAddress:
    """Pure ASGI: the request's ``client`` replaced by the one trusted proxies forwarded for, and
    ``scope["state"]["local"]`` set (module docstring). A request without a forwarding header to a server that
    trusts no proxy passes untouched (``is_local`` then reads its address)."""

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] == "http":
            trusted = trusted_proxies()
            headers = scope.get("headers", ())
            if trusted.networks or any(k in _FORWARDING for k, _v in headers):
                peer = scope.get("client")
                c = trusted.resolve(peer[0] if peer else None, headers)
                state: dict[str, Any] = scope.setdefault("state", {})
                state["local"], state["peer"] = c.local, c.peer
                if c.host != c.peer:
                    scope["client"] = (c.host, 0)
                if trusted.trusts(c.peer):  # the scheme the client used (redirects the app makes keep https)
                    proto = next((v for k, v in headers if k == b"x-forwarded-proto"), b"").strip().lower()
                    if proto in (b"http", b"https"):
                        scope["scheme"] = proto.decode()
        await self.app(scope, receive, send)


def is_local(scope: Scope) -> bool:
    """Whether the request counts as from this host (``ClientAddress``); without that layer, its address."""
    state = scope.get("state") or {}
    if "local" in state:
        return bool(state["local"])
    client = scope.get("client")
    return is_loopback(client[0] if client else None)
