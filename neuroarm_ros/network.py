# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The network boundary: the one home of the environment every project process runs with.

Two modes, chosen by ``--network`` (``neuroarm run``, ``neuroarm inspect``):

``localhost`` (the default)
    Nothing from another host gets in. Fast DDS is given ``config/fastdds_localhost.xml``
    (UDPv4 on 127.0.0.1 only, shared memory, no builtin transports, discovery by unicast to
    127.0.0.1) through ``FASTRTPS_DEFAULT_PROFILES_FILE`` (the name Fast DDS 2.14 reads;
    ``FASTDDS_DEFAULT_PROFILES_FILE`` is read from Fast DDS 3 on), with
    ``ROS_AUTOMATIC_DISCOVERY_RANGE=SYSTEM_DEFAULT``: with ``LOCALHOST``, rmw_fastrtps
    (Jazzy) appends an unrestricted UDPv4 transport whose sockets bind 0.0.0.0 and every
    interface address. If the user configured Fast DDS (a profiles file, builtin transports,
    an environment file, ``DEFAULT_FASTRTPS_PROFILES.xml`` in the working directory) or
    chose another RMW, their configuration is left alone, the range is ``LOCALHOST``, and a
    note says so.
``subnet``
    Reachable from the local network, on purpose: ``ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET``,
    ``ROS_STATIC_PEERS`` from ``--peers`` and ``config/fastdds_subnet.xml`` (UDPv4 on every
    interface, shared memory, 32 participants tried at each peer).

rclpy-free: the environment must be set before ``rclpy.init`` / the first node of a process
(Fast DDS reads its profiles file once a process, at the first participant). Also
``python -m neuroarm_ros.network [--network M] [--peers A,B]`` prints the settings as
``export`` / ``unset`` lines for a shell (``eval "$(python -m neuroarm_ros.network)"``), for
``ros2 run`` users and the Makefile. :func:`bound_sockets` lists the addresses a process's
sockets are bound to (from ``/proc``), what the boundary tests check.
"""

from __future__ import annotations

import argparse
from collections.abc import Mapping, MutableMapping
from dataclasses import dataclass
import ipaddress
import os
from pathlib import Path
import re
import shlex
import sys
from typing import NamedTuple

__all__ = [
    'BoundSocket', 'DEFAULT_NETWORK', 'MODES', 'Network', 'NetworkEnvironment',
    'NetworkError', 'PROFILE_ENV', 'add_arguments', 'apply', 'bound_sockets', 'environment',
    'main', 'network_from_args', 'non_loopback', 'parse_peers', 'profile_path',
]

#: The modes of ``--network``, default first.
MODES = ('localhost', 'subnet')
#: The Fast DDS profile of each mode, in config/.
PROFILES = {'localhost': 'fastdds_localhost.xml', 'subnet': 'fastdds_subnet.xml'}
#: The variable Fast DDS 2.14 (the PyPI wheel) reads its default profiles file from.
PROFILE_ENV = 'FASTRTPS_DEFAULT_PROFILES_FILE'
RANGE_ENV = 'ROS_AUTOMATIC_DISCOVERY_RANGE'
PEERS_ENV = 'ROS_STATIC_PEERS'
LOCALHOST_ONLY_ENV = 'ROS_LOCALHOST_ONLY'
#: Environment variables by which a user configures Fast DDS (2.14 and 3).
USER_FASTDDS_ENV = ('FASTRTPS_DEFAULT_PROFILES_FILE', 'FASTDDS_DEFAULT_PROFILES_FILE',
                    'FASTDDS_BUILTIN_TRANSPORTS', 'FASTDDS_ENVIRONMENT_FILE')
#: The profiles file Fast DDS 2.14 loads from the working directory (unless
#: SKIP_DEFAULT_XML_FILE=1).
CWD_PROFILES = 'DEFAULT_FASTRTPS_PROFILES.xml'
#: RMW implementations built on Fast DDS, the ones the profiles configure.
FASTDDS_RMWS = ('rmw_fastrtps_cpp', 'rmw_fastrtps_dynamic_cpp')

_HOSTNAME = re.compile(r'^(?=.{1,253}$)([A-Za-z0-9]([A-Za-z0-9-]{0,61}[A-Za-z0-9])?)'
                       r'(\.[A-Za-z0-9]([A-Za-z0-9-]{0,61}[A-Za-z0-9])?)*$')


class NetworkError(ValueError):
    """A bad network mode or peer address."""


def check_peer(text: str) -> str:
    """Return a static peer (IPv4 address or host name) or raise :class:`NetworkError`.

    rmw_fastrtps takes the first IPv4 address a name resolves to, so IPv6 addresses, the
    unspecified, broadcast and multicast addresses are refused.
    """
    peer = text.strip()
    try:
        address = ipaddress.ip_address(peer)
    except ValueError:
        if not _HOSTNAME.match(peer) or peer.replace('.', '').isdigit():
            raise NetworkError(f'{text!r} is not an IPv4 address or host name') from None
        return peer
    if address.version != 4:
        raise NetworkError(f'{text!r}: an IPv4 address is needed (rmw_fastrtps uses IPv4)')
    if address.is_unspecified or address.is_multicast or peer == '255.255.255.255':
        raise NetworkError(f'{text!r} is not a host address')
    return peer


def parse_peers(text: str) -> tuple[str, ...]:
    """``'ADDR,ADDR'`` -> the peers, each checked by :func:`check_peer`."""
    parts = text.split(',')
    if not text.strip() or any(not p.strip() for p in parts):
        raise NetworkError(f'{text!r}: give peers as ADDR[,ADDR...]')
    return tuple(check_peer(p) for p in parts)


@dataclass(frozen=True)
class Network:
    """A network mode and its static peers (``subnet`` only)."""

    mode: str = 'localhost'
    peers: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        """Refuse an unknown mode, bad peers, or peers in localhost mode."""
        if self.mode not in MODES:
            raise NetworkError(f'network mode {self.mode!r}: choose one of {", ".join(MODES)}')
        for peer in self.peers:
            check_peer(peer)
        if self.peers and self.mode != 'subnet':
            raise NetworkError('peers need the subnet mode (--network subnet)')


DEFAULT_NETWORK = Network()


def profile_path(mode: str) -> Path:
    """The shipped Fast DDS profile of ``mode`` (config/ of the source tree or share/)."""
    from neuroarm_ros.model.config import config_dir
    return (config_dir() / PROFILES[mode]).resolve()


def _own_profiles() -> set[str]:
    out = set()
    for mode in MODES:
        try:
            out.add(str(profile_path(mode)))
        except Exception:   # noqa: B902 - no config dir: nothing is ours
            pass
    return out


class NetworkEnvironment(NamedTuple):
    """What to change in an environment: ``None`` unsets; notes for the user."""

    changes: dict[str, str | None]
    notes: tuple[str, ...]

    def apply(self, environ: MutableMapping[str, str]) -> None:
        """Make the changes in ``environ``."""
        for key, value in self.changes.items():
            if value is None:
                environ.pop(key, None)
            else:
                environ[key] = value

    def applied_to(self, environ: Mapping[str, str]) -> dict[str, str]:
        """A copy of ``environ`` with the changes made."""
        out = dict(environ)
        self.apply(out)
        return out


def _user_fastdds(env: Mapping[str, str], cwd: Path, own: set[str]) -> str | None:
    """What configures Fast DDS besides us, or None."""
    for key in USER_FASTDDS_ENV:
        value = env.get(key)
        if value and not (key.endswith('PROFILES_FILE') and _resolved(value) in own):
            return f'{key}={value}'
    if env.get('SKIP_DEFAULT_XML_FILE') != '1' and (cwd / CWD_PROFILES).is_file():
        return f'{CWD_PROFILES} in {cwd}'
    return None


def _resolved(path: str) -> str:
    try:
        return str(Path(path).resolve())
    except OSError:
        return path


def environment(network: Network = DEFAULT_NETWORK, environ: Mapping[str, str] | None = None,
                cwd: str | Path | None = None) -> NetworkEnvironment:
    """The environment changes that put a process on ``network``.

    Args:
        network: The mode and peers.
        environ: The environment to start from (``os.environ`` by default); read only.
        cwd: The working directory of the process (for ``DEFAULT_FASTRTPS_PROFILES.xml``).

    Returns:
        The changes (variable -> value, None to unset) and notes for a log line.
    """
    env = os.environ if environ is None else environ
    cwd = Path.cwd() if cwd is None else Path(cwd)
    own = _own_profiles()
    notes = []
    changes: dict[str, str | None] = {LOCALHOST_ONLY_ENV: None}
    wide = (env.get(RANGE_ENV) == 'SUBNET' or env.get(PEERS_ENV)
            or env.get(LOCALHOST_ONLY_ENV) == '0'
            or (env.get(RANGE_ENV) == 'SYSTEM_DEFAULT'
                and _resolved(env.get(PROFILE_ENV, '')) not in own))
    if network.mode == 'localhost' and wide:
        shown = ', '.join(f'{k}={env[k]}' for k in (RANGE_ENV, PEERS_ENV, LOCALHOST_ONLY_ENV)
                          if env.get(k))
        notes.append(f'ignoring {shown}: this machine only unless --network subnet')
    rmw = env.get('RMW_IMPLEMENTATION', '')
    user = _user_fastdds(env, cwd, own)
    if rmw and rmw not in FASTDDS_RMWS:
        notes.append(f'RMW_IMPLEMENTATION={rmw}: the Fast DDS transport profile does not '
                     'apply; only the discovery range bounds the network')
        managed = False
    elif user is not None:
        notes.append(f'Fast DDS configured by {user}: using that configuration, not '
                     f'the {network.mode} transport profile')
        managed = False
    else:
        managed = True
    profile = profile_path(network.mode)
    if managed and not profile.is_file():
        # Fast DDS would skip a missing file and run with its defaults: every interface.
        notes.append(f'{profile} is missing: discovery range LOCALHOST only')
        managed = False
    if managed:
        changes[PROFILE_ENV] = str(profile)
    elif _resolved(env.get(PROFILE_ENV, '')) in own:
        changes[PROFILE_ENV] = None
    if network.mode == 'localhost':
        changes[RANGE_ENV] = 'SYSTEM_DEFAULT' if managed else 'LOCALHOST'
        changes[PEERS_ENV] = None
    else:
        changes[RANGE_ENV] = 'SUBNET'
        changes[PEERS_ENV] = ';'.join(network.peers) if network.peers else None
    return NetworkEnvironment(changes, tuple(notes))


def apply(network: Network = DEFAULT_NETWORK,
          environ: MutableMapping[str, str] | None = None) -> tuple[str, ...]:
    """Put ``environ`` (``os.environ`` by default) on ``network``; return the notes."""
    env = os.environ if environ is None else environ
    result = environment(network, env)
    result.apply(env)
    return result.notes


# --- argparse ---------------------------------------------------------------------------------

def _peers_type(text: str) -> tuple[str, ...]:
    try:
        return parse_peers(text)
    except NetworkError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def add_arguments(parser, default=None) -> None:
    """``--network {localhost,subnet}`` and ``--peers ADDR,...`` (as run and inspect take).

    Args:
        parser: An ``argparse`` parser or argument group.
        default: Maps a default value to the one to register (as inspect's sub-commands
            use ``argparse.SUPPRESS``); identity when None.
    """
    default = default or (lambda value: value)
    parser.add_argument(
        '--network', choices=MODES, default=default(None),
        help='localhost (default): loopback and shared memory only, nothing from another '
             'host gets in; subnet: DDS on every interface, discoverable and writable by '
             'any host of the local network on the same ROS_DOMAIN_ID (see SECURITY.md)')
    parser.add_argument(
        '--peers', type=_peers_type, default=default(None), metavar='ADDR[,ADDR...]',
        help='with --network subnet: hosts to discover by unicast (ROS_STATIC_PEERS), '
             'for networks without multicast')


def network_from_args(args: argparse.Namespace) -> Network:
    """The :class:`Network` of parsed arguments (raises :class:`NetworkError`)."""
    mode = getattr(args, 'network', None) or 'localhost'
    peers = getattr(args, 'peers', None) or ()
    if peers and mode != 'subnet':
        raise NetworkError('--peers needs --network subnet')
    return Network(mode, tuple(peers))


# --- what is bound ----------------------------------------------------------------------------

class BoundSocket(NamedTuple):
    """A socket of a process: protocol, local address and port."""

    proto: str
    address: str
    port: int


def _socket_inodes(pid: int) -> set[int]:
    inodes = set()
    fd_dir = Path(f'/proc/{pid}/fd')
    for fd in fd_dir.iterdir():
        try:
            target = os.readlink(fd)
        except OSError:
            continue
        if target.startswith('socket:['):
            inodes.add(int(target[8:-1]))
    return inodes


def _hex_address(text: str) -> tuple[str, int]:
    host, port = text.split(':')
    raw = bytes.fromhex(host)
    if len(raw) == 4:
        address = str(ipaddress.IPv4Address(raw[::-1]))
    else:   # four little-endian 32-bit words
        words = b''.join(raw[i:i + 4][::-1] for i in range(0, 16, 4))
        address = str(ipaddress.IPv6Address(words))
    return address, int(port, 16)


def bound_sockets(pid: int) -> list[BoundSocket]:
    """The UDP and listening TCP sockets of process ``pid`` (its network namespace).

    Read from ``/proc/<pid>/net/{udp,udp6,tcp,tcp6}`` and the inodes of
    ``/proc/<pid>/fd``: the same as ``ss -ulpn`` / ``ss -tlpn`` show for the process.

    Raises:
        OSError: the process is gone or not readable.
    """
    inodes = _socket_inodes(pid)
    out = []
    for proto in ('udp', 'udp6', 'tcp', 'tcp6'):
        try:
            lines = Path(f'/proc/{pid}/net/{proto}').read_text().splitlines()[1:]
        except FileNotFoundError:
            continue
        for line in lines:
            fields = line.split()
            if int(fields[9]) not in inodes:
                continue
            if proto.startswith('tcp') and fields[3] != '0A':   # LISTEN only
                continue
            address, port = _hex_address(fields[1])
            out.append(BoundSocket(proto, address, port))
    return out


def non_loopback(sockets: list[BoundSocket]) -> list[BoundSocket]:
    """The sockets bound to an address other than a loopback one (0.0.0.0 included)."""
    return [s for s in sockets if not ipaddress.ip_address(s.address).is_loopback]


# --- python -m neuroarm_ros.network -------------------------------------------------------------

def main(argv: list[str] | None = None) -> int:
    """Print the settings of a mode as shell lines; 0, or 2 for bad arguments."""
    parser = argparse.ArgumentParser(
        prog='python -m neuroarm_ros.network',
        description='Print the environment of the neuroarm network boundary as shell '
                    'lines: eval "$(python -m neuroarm_ros.network)" before ros2 run.')
    add_arguments(parser)
    args = parser.parse_args(argv)
    try:
        result = environment(network_from_args(args))
    except NetworkError as exc:
        print(f'{parser.prog}: error: {exc}', file=sys.stderr)
        return 2
    for note in result.notes:
        print(f'# note: {note}')
    for key, value in sorted(result.changes.items()):
        print(f'unset {key}' if value is None else f'export {key}={shlex.quote(value)}')
    return 0


if __name__ == '__main__':   # pragma: no cover
    sys.exit(main())
