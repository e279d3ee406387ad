# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""Two network namespaces joined by a veth link: "two hosts" on one machine (needs root).

For the network boundary tests and ``neuroarm bench graph --across-hosts``. The namespaces
and their link are created by :func:`linked_namespaces` and removed when it exits (their
processes killed first), whatever happens inside. Addresses must come from the
documentation networks 198.51.100.0/24 or 203.0.113.0/24; nothing is routed out of the
pair (no default route, no address on the host side). :func:`popen` starts a process in a
namespace with a private ``/dev/shm``, so that Fast DDS shared memory does not connect
"hosts" that share this machine's ``/dev/shm``. rclpy-free.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from contextlib import contextmanager
import ipaddress
import os
import shutil
import signal
import subprocess
import time
from typing import NamedTuple
import uuid

__all__ = ['ALLOWED_NETWORKS', 'Link', 'NetnsError', 'linked_namespaces', 'popen',
           'unavailable_reason']

#: The only networks the namespaces may use (RFC 5737 documentation ranges).
ALLOWED_NETWORKS = (ipaddress.ip_network('198.51.100.0/24'),
                    ipaddress.ip_network('203.0.113.0/24'))

#: Run "$@" with a tmpfs of its own on /dev/shm (ip netns exec gives a mount namespace).
_PRIVATE_SHM = 'mount -t tmpfs -o size=256m,mode=1777 neuroarm-shm /dev/shm && exec "$@"'


class NetnsError(RuntimeError):
    """A namespace, link or qdisc could not be set up (one line, with ip's message)."""


class Link(NamedTuple):
    """Two namespaces and the veth pair between them."""

    ns_a: str
    ns_b: str
    dev_a: str
    dev_b: str
    addr_a: str
    addr_b: str


def _ip(*args: str, check: bool = True) -> subprocess.CompletedProcess:
    proc = subprocess.run(['ip', *args], capture_output=True, text=True, timeout=10)
    if check and proc.returncode != 0:
        raise NetnsError(f'ip {" ".join(args)}: {proc.stderr.strip() or proc.returncode}')
    return proc


def unavailable_reason() -> str | None:
    """Why namespaces cannot be made here (not root, no ``ip``/``tc``), or None."""
    if os.geteuid() != 0:
        return 'needs root for ip netns (network namespaces)'
    for tool in ('ip', 'tc', 'mount'):
        if shutil.which(tool) is None:
            return f'needs {tool} (iproute2) for network namespaces'
    name = f'natry{uuid.uuid4().hex[:6]}'
    proc = _ip('netns', 'add', name, check=False)
    if proc.returncode != 0:
        return f'ip netns add not permitted: {proc.stderr.strip()}'
    _ip('netns', 'del', name, check=False)
    return None


def _check_address(address: str) -> None:
    ip = ipaddress.ip_address(address)
    if not any(ip in net for net in ALLOWED_NETWORKS):
        raise NetnsError(f'{address} is outside {", ".join(map(str, ALLOWED_NETWORKS))}')


def _kill_namespace_processes(ns: str) -> None:
    for sig in (signal.SIGINT, signal.SIGKILL):
        pids = _ip('netns', 'pids', ns, check=False).stdout.split()
        for pid in pids:
            try:
                os.kill(int(pid), sig)
            except (OSError, ValueError):
                pass
        if not pids:
            return
        time.sleep(0.5)


def _wait_carrier(link: Link, timeout: float = 10.0) -> None:
    """Wait until both ends are operationally up (Fast DDS lists only running interfaces)."""
    deadline = time.monotonic() + timeout
    for ns, dev in ((link.ns_a, link.dev_a), (link.ns_b, link.dev_b)):
        while 'LOWER_UP' not in _ip('-n', ns, '-o', 'link', 'show', 'dev', dev).stdout:
            if time.monotonic() > deadline:
                raise NetnsError(f'{dev} in {ns} did not come up within {timeout:g} s')
            time.sleep(0.05)


@contextmanager
def linked_namespaces(addr_a: str = '198.51.100.1', addr_b: str = '198.51.100.2',
                      prefix_len: int = 24, delay_ms: float | None = None) -> Iterator[Link]:
    """Create two namespaces joined by veth, with ``addr_a``/``addr_b``; remove them after.

    Args:
        addr_a: Address of the first namespace's end.
        addr_b: Address of the second's.
        prefix_len: Prefix length of both.
        delay_ms: If given, ``tc netem delay`` on both ends: each direction is delayed.

    Yields:
        The :class:`Link`.

    Raises:
        NetnsError: An address outside the allowed networks, or ``ip``/``tc`` failed.
    """
    for address in (addr_a, addr_b):
        _check_address(address)
    tag = uuid.uuid4().hex[:6]
    link = Link(f'neuroarm-{tag}-a', f'neuroarm-{tag}-b', f'na{tag}a', f'na{tag}b',
                addr_a, addr_b)
    made = []
    try:
        for ns in (link.ns_a, link.ns_b):
            _ip('netns', 'add', ns)
            made.append(ns)
        _ip('link', 'add', link.dev_a, 'netns', link.ns_a, 'type', 'veth',
            'peer', 'name', link.dev_b, 'netns', link.ns_b)
        for ns, dev, address in ((link.ns_a, link.dev_a, addr_a),
                                 (link.ns_b, link.dev_b, addr_b)):
            _ip('-n', ns, 'addr', 'add', f'{address}/{prefix_len}', 'dev', dev)
            _ip('-n', ns, 'link', 'set', 'lo', 'up')
            _ip('-n', ns, 'link', 'set', dev, 'up')
            if delay_ms is not None:
                proc = subprocess.run(
                    ['ip', 'netns', 'exec', ns, 'tc', 'qdisc', 'add', 'dev', dev, 'root',
                     'netem', 'delay', f'{float(delay_ms):g}ms'],
                    capture_output=True, text=True, timeout=10)
                if proc.returncode != 0:
                    raise NetnsError(f'tc netem on {dev}: {proc.stderr.strip()}')
        _wait_carrier(link)
        yield link
    finally:
        for ns in made:
            _kill_namespace_processes(ns)
            _ip('netns', 'del', ns, check=False)


def popen(ns: str, argv: Sequence[str], env: dict | None = None,
          **kwargs) -> subprocess.Popen:
    """Start ``argv`` in namespace ``ns`` with a private /dev/shm, in a session of its own."""
    return subprocess.Popen(['ip', 'netns', 'exec', ns, 'sh', '-c', _PRIVATE_SHM, 'sh',
                             *argv], env=env, start_new_session=True, **kwargs)
