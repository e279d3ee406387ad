# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""``neuroarm view``: watch and steer a running graph in the browser, and in Foxglove.

Joins the graph of ``--domain`` (default ``ROS_DOMAIN_ID``) and serves the page on
``http://127.0.0.1:PORT/`` (``--port``, default 8080) and the Foxglove WebSocket protocol on
``ws://127.0.0.1:PORT`` (``--foxglove-port``, default 8765; ``--no-foxglove``), both on the
loopback interface only; ``NEUROARM_VIEW_PORT`` and ``NEUROARM_FOXGLOVE_PORT`` change the
defaults, also for ``neuroarm run --view``. The page gets at most ``--page-rate`` events a
second (default 30, ``NEUROARM_VIEW_RATE``) and draws at most one frame an event; Foxglove
clients get every message. It runs at a lower CPU priority than the graph
(nice 5), until Ctrl-C or SIGTERM. A port in use is one line and exit status 2.

Foxglove clients (:mod:`neuroarm_ros.view.access`): a handshake from a page of another site
is refused; clients with no ``Origin``, from the view's own ports, from ``file://`` and from
the origins of ``--allow-origin`` (repeatable) and ``NEUROARM_ALLOWED_ORIGINS`` (comma
separated) may read and publish, with ``Origin: null`` only read. They publish on ``goal``
only, unless ``--debug-client-publish`` (every topic, the loop's own signals too). A bad
origin is one line and exit status 2.
"""

from __future__ import annotations

import argparse
import os
import signal
import sys
import threading
import time

from neuroarm_ros.cli.args import nonnegative_int, one_line_errors, positive_float
from neuroarm_ros.view.access import normalize_origin, NULL_ORIGIN, ORIGINS_ENV, parse_origins

__all__ = ['HELP', 'add_arguments', 'run']

HELP = 'the live view of a running graph: a browser page and a Foxglove server'

#: How much the view lowers its own CPU priority (nice), so that it never delays the loop.
VIEW_NICE = 5

#: Events a second the page gets by default (it draws at most one frame an event), and the
#: most it may ask for.
PAGE_RATE = 30.0
MAX_PAGE_RATE = 60.0

#: Seconds after which an empty graph is pointed out.
NO_ARM_HINT_S = 5.0


def _port(text: str) -> int:
    value = nonnegative_int(text)
    if value > 65535:
        raise argparse.ArgumentTypeError(f'a port is 0..65535, got {text!r}')
    return value


def _rate(text: str) -> float:
    value = positive_float(text)
    if value > MAX_PAGE_RATE:
        raise argparse.ArgumentTypeError(f'at most {MAX_PAGE_RATE:g} events a second, '
                                         f'got {text!r}')
    return value


def _origin(text: str) -> str:
    try:
        return normalize_origin(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def _env(name: str, default, kind):
    """The value of environment variable ``name`` read by ``kind``, or ``default``.

    A bad value is one line and an exit.
    """
    text = os.environ.get(name)
    if not text:
        return default
    try:
        return kind(text)
    except argparse.ArgumentTypeError as exc:
        raise SystemExit(f'neuroarm view: error: {name}: {exc}') from None


def _report_access(foxglove) -> None:
    """Say what Foxglove clients may do, when it is not the default."""
    extra = [o for o in foxglove.origins if o not in foxglove.gate.policy.defaults]
    if extra:
        print(f'neuroarm view: Foxglove clients from {", ".join(extra)} may publish goals too',
              flush=True)
    if NULL_ORIGIN in extra:
        print(f'neuroarm view: warning: Origin {NULL_ORIGIN} may publish: a sandboxed frame of '
              'any site sends it too', file=sys.stderr, flush=True)
    if foxglove.any_topic:
        print('neuroarm view: warning: --debug-client-publish: Foxglove clients may publish '
              "on every topic, the loop's own signals too", file=sys.stderr, flush=True)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The options of ``neuroarm view``."""
    from neuroarm_ros.cli.args import domain_id
    from neuroarm_ros.cli.inspect import _namespace
    one_line_errors(parser)
    parser.add_argument('--namespace', '-n', type=_namespace, default='/', metavar='NS',
                        help='the arm shown first (default /; the page lists every arm)')
    parser.add_argument('--domain', type=domain_id, metavar='ID',
                        help='ROS domain id of the graph (default: $ROS_DOMAIN_ID or 0)')
    parser.add_argument('--port', type=_port, default=_env('NEUROARM_VIEW_PORT', 8080, _port),
                        help='port of the page on 127.0.0.1 (default $NEUROARM_VIEW_PORT or '
                        '8080; 0: any free)')
    parser.add_argument('--foxglove-port', type=_port, metavar='PORT',
                        default=_env('NEUROARM_FOXGLOVE_PORT', 8765, _port),
                        help='port of the Foxglove WebSocket server (default '
                        '$NEUROARM_FOXGLOVE_PORT or 8765)')
    parser.add_argument('--no-foxglove', action='store_true',
                        help='do not serve the Foxglove protocol')
    parser.add_argument('--page-rate', type=_rate, metavar='HZ',
                        default=_env('NEUROARM_VIEW_RATE', PAGE_RATE, _rate),
                        help='events a second to the page at most, and so its frames a second '
                        f'(default $NEUROARM_VIEW_RATE or {PAGE_RATE:g}; Foxglove clients get '
                        'every message)')
    add_origin_argument(parser)


def add_origin_argument(parser: argparse.ArgumentParser) -> None:
    """``--allow-origin`` and ``--debug-client-publish`` (also options of ``neuroarm run``)."""
    parser.add_argument('--allow-origin', type=_origin, action='append', default=[],
                        metavar='ORIGIN',
                        help='let Foxglove clients of this origin (scheme://host[:port], e.g. '
                        'https://app.foxglove.dev) connect and publish goals; repeatable, '
                        f'also ${ORIGINS_ENV} (comma separated). By default: no Origin, the '
                        "view's own http://127.0.0.1:PORT and file:// (the desktop apps); "
                        'null may only read; others are refused')
    parser.add_argument('--debug-client-publish', action='store_true',
                        help='debugging only: let Foxglove clients publish on every topic, '
                        "the loop's own signals (motor_command, joint_states, ...) too "
                        '(default: on goal only)')


def run(args: argparse.Namespace) -> int:
    """Serve until stopped; return the exit status (2: a port in use)."""
    try:
        origins = parse_origins(os.environ.get(ORIGINS_ENV, ''))
    except ValueError as exc:
        print(f'neuroarm view: error: {ORIGINS_ENV}: {exc}', file=sys.stderr)
        return 2
    origins += tuple(getattr(args, 'allow_origin', None) or ())
    try:
        from neuroarm_ros.view.server import PortInUseError, ViewServer
    except ImportError as exc:
        print(f'neuroarm view: error: cannot start: {exc}', file=sys.stderr)
        return 1
    try:
        os.nice(VIEW_NICE)     # the graph's loop comes first when the cores are busy
    except OSError:
        pass
    stop = threading.Event()
    signals = []

    def on_signal(signum, _frame) -> None:
        signals.append(signum)
        stop.set()
    previous = {sig: signal.signal(sig, on_signal) for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        try:
            server = ViewServer(namespace=args.namespace, http_port=args.port,
                                foxglove_port=None if args.no_foxglove else args.foxglove_port,
                                domain_id=args.domain, page_rate=args.page_rate,
                                allowed_origins=origins,
                                any_topic=getattr(args, 'debug_client_publish', False))
        except PortInUseError as exc:
            print(f'neuroarm view: error: {exc} (choose another with --port / '
                  '--foxglove-port)', file=sys.stderr)
            return 2
        domain = args.domain if args.domain is not None else os.environ.get('ROS_DOMAIN_ID', 0)
        fox = f', Foxglove on {server.foxglove.url}' if server.foxglove else ''
        print(f'neuroarm view: open {server.url} (arm {args.namespace}, ROS_DOMAIN_ID='
              f'{domain}){fox}; Ctrl-C stops', flush=True)
        if server.foxglove is not None:
            _report_access(server.foxglove)
        with server:
            started = time.monotonic()
            hinted = False
            while not stop.wait(0.2):
                if not hinted and time.monotonic() - started > NO_ARM_HINT_S:
                    hinted = True
                    if not server.link.namespaces:
                        print(f'neuroarm view: no arm found on ROS_DOMAIN_ID={domain} yet: is '
                              'the graph running, and on this domain (export ROS_DOMAIN_ID=… '
                              'as `neuroarm run` prints)?', file=sys.stderr, flush=True)
        return 128 + signals[0] if signals else 0
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
