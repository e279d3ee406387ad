# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""``neuroarm inspect``: topics, echo, hz and goal on any ROS 2 graph.

What ``ros2 topic list / echo / hz / pub`` offer, for machines where ros2cli
cannot be installed. Works against any graph in the ROS domain, not only
neuroarm's: types are discovered from the graph and imported by name, and the
subscription QoS follows what the publishers offer.

Exit status: 0 on success, 1 when the topic, type or message did not show up
(one line on stderr), 2 for bad arguments, 130 after Ctrl-C (143 after SIGTERM).
SIGINT and SIGTERM end it even when it was started with SIGINT ignored, as a background job
of a non-interactive shell (or a test suite run as one) starts it: Python raises no
KeyboardInterrupt then, so the handlers are set explicitly, as ``neuroarm run`` sets its
own.
rclpy is imported only when a sub-command runs, so ``neuroarm --help`` works
without it.
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import sys
import time

from neuroarm_ros import network as net
from neuroarm_ros.cli.args import (
    domain_id, finite_float, nonnegative_int, one_line_errors, positive_float, positive_int)

__all__ = ['HELP', 'add_arguments', 'run']

HELP = 'Inspect a live ROS 2 graph: list topics, echo messages, measure rates, send a goal.'

#: How long echo and hz wait for a publisher when no --timeout is given, in seconds.
DISCOVERY_WAIT_S = 5.0
#: The process ends as soon as the sub-verb returns (:func:`neuroarm_ros.cli.main.main`): its
#: session is closed by then, and the interpreter's teardown of rclpy and Fast DDS does nothing
#: the answer needs (a Ctrl-C'd echo was seen to hang there for over 60 s in a long test run).
EXIT_AT_ONCE = True
#: Default wait of ``goal`` for a subscriber to take the goal, in seconds.
GOAL_WAIT_S = 5.0
#: ``goal`` exits when no new subscriber has matched and no new node appeared for this long,
#: in seconds, once every subscription the graph lists (the posture network's and the
#: recorder's among them) has taken the goal. A participant that missed our first
#: announcements answers at its next periodic one: every 0.25 s in a graph that `neuroarm
#: run` starts (config/fastdds_localhost.xml), so this is more than one of its periods
#: and a half.
GOAL_QUIET_S = 0.4
#: Default discovery wait of ``topics``, in seconds: a little more than Fast DDS's
#: 3 s participant announcement period, so late-answering participants are listed.
TOPICS_WAIT_S = 3.2
#: ``topics`` answers before TOPICS_WAIT_S once every node of a neuroarm graph is seen in the
#: namespace and the topic list has not changed for this long, in seconds: more than one
#: period of the graph's participant announcements (0.25 s, config/fastdds_localhost.xml).
TOPICS_QUIET_S = 0.3


class _Terminated(Exception):
    """SIGTERM arrived."""


class _StopSignals:
    """SIGINT and SIGTERM: raise at once, and stay requested for the spin loop.

    The exception is raised where the signal lands (it interrupts a blocked write, too),
    and :meth:`requested` keeps answering it, so that one raised where Python swallows it
    (a destructor, a callback's cleanup) still ends the next turn of
    :meth:`~neuroarm_ros.inspect.graph.Session.spin_until`.
    """

    SIGNALS = (signal.SIGINT, signal.SIGTERM)

    def __init__(self) -> None:
        """Nothing requested; the handlers are not set until :meth:`install`."""
        self.exc: type[BaseException] | None = None
        self._previous: dict = {}

    def install(self) -> None:
        """Set the handlers, whatever the inherited dispositions (SIG_IGN included)."""
        for sig in self.SIGNALS:
            self._previous[sig] = signal.signal(sig, self)

    def restore(self) -> None:
        """Put the previous handlers back."""
        for sig, handler in self._previous.items():
            signal.signal(sig, handler)
        self._previous.clear()

    def __call__(self, signum, _frame) -> None:
        """The handler: remember the stop, raise it here."""
        self.exc = KeyboardInterrupt if signum == signal.SIGINT else _Terminated
        raise self.exc()

    def requested(self) -> type[BaseException] | None:
        """The exception of the stop requested so far (None: none)."""
        return self.exc


# --- argparse types -------------------------------------------------------------------------


def _namespace(text: str) -> str:
    from rclpy.validate_namespace import validate_namespace
    ns = text if text.startswith('/') else '/' + text
    if len(ns) > 1:
        ns = ns.rstrip('/')
    try:
        validate_namespace(ns)
    except Exception:
        raise argparse.ArgumentTypeError(
            f'invalid namespace {text!r}: use names of letters, digits and _ '
            f'separated by /') from None
    return ns


def _message_type(text: str) -> type:
    from neuroarm_ros.inspect.errors import UnknownTypeError
    from neuroarm_ros.inspect.message import import_message_type
    try:
        return import_message_type(text)
    except UnknownTypeError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def _frame_id(text: str) -> str:
    if not text.strip():
        raise argparse.ArgumentTypeError('frame id must not be empty')
    return text


# --- parser ---------------------------------------------------------------------------------

def _add_common(parser: argparse.ArgumentParser, default) -> None:
    """Options accepted both before and after the sub-command."""
    group = parser.add_argument_group('graph options')
    group.add_argument('--namespace', '-n', type=_namespace, default=default('/'),
                       metavar='NS', help='resolve relative topic names under NS '
                       '(topics: list only topics under NS)')
    group.add_argument('--domain', type=domain_id, default=default(None), metavar='ID',
                       help='ROS domain id (default: $ROS_DOMAIN_ID or 0)')
    group.add_argument('--timeout', type=positive_float, default=default(None), metavar='S',
                       help='give up after S seconds: a one-line error and exit status 1 '
                       'if what was asked for did not happen')
    net.add_arguments(group, default)


def _add_qos(parser: argparse.ArgumentParser) -> None:
    group = parser.add_argument_group('QoS (default: matched to the publishers)')
    group.add_argument('--qos-reliability', choices=('reliable', 'best_effort'))
    group.add_argument('--qos-durability', choices=('volatile', 'transient_local'))
    group.add_argument('--qos-depth', type=positive_int, default=10, metavar='N')


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the sub-commands and options of ``neuroarm inspect``."""
    one_line_errors(parser)
    _add_common(parser, lambda value: value)

    def suppress(_value):
        return argparse.SUPPRESS

    sub = parser.add_subparsers(dest='inspect_command', metavar='COMMAND')
    sub.required = True

    p = sub.add_parser('topics', help='list topics with types and endpoint counts',
                       description='List the topics of the graph: name, type, number of '
                       'publishers and subscriptions (the inspector itself not counted).')
    p.add_argument('-v', '--verbose', action='store_true',
                   help='also list each endpoint with its node and QoS')
    p.add_argument('-a', '--all', action='store_true', dest='include_hidden',
                   help='include hidden topics')
    p.add_argument('--json', action='store_true', help='print one JSON object')
    p.add_argument('--spin-time', type=positive_float, metavar='S',
                   help=f'wait S seconds for discovery (default {TOPICS_WAIT_S:g}: '
                   'participants that miss our first announcement answer within 3 s)')
    _add_common(p, suppress)

    p = sub.add_parser('echo', help='print messages of a topic as YAML',
                       description='Print the messages of TOPIC, of any type, as YAML '
                       'documents separated by ---.')
    p.add_argument('topic', metavar='TOPIC')
    p.add_argument('msg_type', nargs='?', type=_message_type, metavar='TYPE',
                   help='message type (pkg/msg/Type); default: from the graph')
    p.add_argument('--once', action='store_true', help='print one message and exit')
    p.add_argument('--count', type=positive_int, metavar='N',
                   help='print N messages and exit')
    p.add_argument('--field', metavar='PATH', help='print only this field, e.g. point.x')
    p.add_argument('--truncate-length', type=nonnegative_int, default=128, metavar='N',
                   help='cut sequences and strings after N items (0: never; default 128)')
    p.add_argument('--flow-style', action='store_true', help='print sequences inline')
    _add_qos(p)
    _add_common(p, suppress)

    p = sub.add_parser('hz', help='measure the rate and period jitter of a topic',
                       description='Print the rate of TOPIC from receipt times every '
                       'second: average rate, min/max/std dev of the period and the '
                       'jitter (largest |period - mean period|), as ros2 topic hz.')
    p.add_argument('topic', metavar='TOPIC')
    p.add_argument('msg_type', nargs='?', type=_message_type, metavar='TYPE',
                   help='message type (pkg/msg/Type); default: from the graph')
    p.add_argument('--window', '-w', type=positive_int, default=10000, metavar='N',
                   help='statistics over the last N periods (default 10000)')
    p.add_argument('--count', type=positive_int, metavar='N',
                   help='exit after N messages, printing the final statistics')
    _add_qos(p)
    _add_common(p, suppress)

    p = sub.add_parser('goal', help='publish a reach goal (geometry_msgs/PointStamped)',
                       description='Publish one goal point on the goal topic with the '
                       'QoS the arm expects (reliable, transient local, depth 1), wait '
                       'until a subscriber has it, and exit.')
    p.add_argument('x', type=finite_float, metavar='X', help='forward, metres')
    p.add_argument('z', type=finite_float, metavar='Z', help='up, metres')
    p.add_argument('--frame', type=_frame_id, default='shoulder',
                   help='frame id of the point (default shoulder)')
    p.add_argument('--topic', default='goal', help='topic name (default goal, relative)')
    p.add_argument('--keep', action='store_true',
                   help='keep offering the goal to late subscribers until Ctrl-C')
    _add_common(p, suppress)
    for subparser in sub.choices.values():
        one_line_errors(subparser)


# --- commands -------------------------------------------------------------------------------

def _domain_hint(args) -> str:
    """Which domain was looked at, for messages about an empty graph."""
    domain = args.domain if args.domain is not None else os.environ.get('ROS_DOMAIN_ID', '0')
    return (f'looked on ROS_DOMAIN_ID={domain}: is the graph on this domain? `neuroarm run` '
            'prints the export line to use')


def _deadline(timeout: float | None) -> float | None:
    return None if timeout is None else time.monotonic() + timeout


def _cmd_topics(session, args) -> int:
    from neuroarm_ros.inspect.graph import qos_summary
    wait = args.spin_time if args.spin_time is not None else TOPICS_WAIT_S
    if args.timeout is not None:
        wait = min(wait, args.timeout)
    if args.spin_time is None:
        session.spin_until(_graph_settled(session, args.namespace or '/'),
                           time.monotonic() + wait)
    else:
        session.wait_discovery(wait)
    topics = session.topics(include_hidden=args.include_hidden, namespace=args.namespace)
    if args.json:
        doc = {'topics': [
            {'name': t.name, 'types': list(t.types),
             'publishers': len(t.publishers), 'subscriptions': len(t.subscriptions),
             'endpoints': [{'node': e.node, 'kind': e.kind, 'type': e.msg_type,
                            'qos': qos_summary(e.qos)}
                           for e in t.publishers + t.subscriptions]}
            for t in topics]}
        print(json.dumps(doc, indent=2))
        return 0
    if not topics:
        print(f'(no topics; {_domain_hint(args)})', file=sys.stderr)
        return 0
    name_w = max(5, *(len(t.name) for t in topics))
    type_w = max(4, *(len(', '.join(t.types)) for t in topics))
    print(f'{"TOPIC":<{name_w}}  {"TYPE":<{type_w}}  PUB  SUB')
    for t in topics:
        print(f'{t.name:<{name_w}}  {", ".join(t.types):<{type_w}}  '
              f'{len(t.publishers):>3}  {len(t.subscriptions):>3}')
        if args.verbose:
            for e in t.publishers + t.subscriptions:
                label = 'pub' if e.kind == 'publisher' else 'sub'
                print(f'    {label} {e.node}  {qos_summary(e.qos)}')
    return 0


def _graph_settled(session, namespace: str):
    """A condition: the neuroarm graph's nodes are all seen and the topics are steady.

    Another graph (no neuroarm plant in ``namespace``) never settles this way: ``topics``
    then waits its whole discovery time, as for any ROS 2 graph.
    """
    from neuroarm_ros.interface import NODE_NAMES
    state = {'topics': None, 'since': 0.0}

    def settled() -> bool:
        now = time.monotonic()
        names = session.node.get_node_names_and_namespaces()
        if not all((n, namespace) in names for n in NODE_NAMES):
            return False
        topics = sorted(session.node.get_topic_names_and_types())
        counts = [(t, session.node.count_publishers(t), session.node.count_subscribers(t))
                  for t, _ in topics]
        if counts != state['topics']:
            state['topics'], state['since'] = counts, now
        return now - state['since'] >= TOPICS_QUIET_S
    return settled


def _subscription_setup(session, args):
    """Resolve the topic, find its type and choose the QoS; return (topic, type, qos)."""
    from neuroarm_ros.inspect.errors import UnknownTopicError, UnknownTypeError
    from neuroarm_ros.inspect.graph import choose_qos
    from neuroarm_ros.inspect.message import import_message_type

    topic = session.resolve(args.topic)
    wait = args.timeout if args.timeout is not None else DISCOVERY_WAIT_S
    found = session.wait_for_publisher(topic, time.monotonic() + wait)
    pubs, subs = session.endpoints(topic)
    msg_type = args.msg_type
    if msg_type is None:
        types = sorted({e.msg_type for e in pubs} or set(session.topic_types(topic)))
        if not types:
            raise UnknownTopicError(
                f'unknown topic {topic}: not seen in the graph within {wait:g} s '
                f'(`neuroarm inspect topics` lists the graph; give TYPE to wait anyway; '
                f'{_domain_hint(args)})')
        if len(types) > 1:
            raise UnknownTypeError(
                f'topic {topic} has several types ({", ".join(types)}); give TYPE')
        msg_type = import_message_type(types[0])
    if not found:
        print(f'waiting for a publisher on {topic} ...', file=sys.stderr, flush=True)
    choice = choose_qos(pubs, subs, depth=args.qos_depth,
                        reliability=args.qos_reliability, durability=args.qos_durability)
    return topic, msg_type, choice.profile


def _event_callbacks(topic: str):
    from rclpy.event_handler import SubscriptionEventCallbacks

    warned = set()

    def incompatible(info) -> None:
        policy = getattr(info.last_policy_kind, 'name', str(info.last_policy_kind))
        if policy not in warned:
            warned.add(policy)
            print(f'warning: a publisher on {topic} offers QoS incompatible with ours '
                  f'({policy}); see --qos-reliability/--qos-durability',
                  file=sys.stderr, flush=True)

    return SubscriptionEventCallbacks(incompatible_qos=incompatible)


def _cmd_echo(session, args) -> int:
    from neuroarm_ros.inspect.errors import InspectTimeoutError
    from neuroarm_ros.inspect.message import (message_to_yaml, resolve_field,
                                              validate_field_path)
    deadline = _deadline(args.timeout)
    start = time.monotonic()
    if args.field is not None and args.msg_type is not None:
        validate_field_path(args.msg_type, args.field)
    topic, msg_type, qos = _subscription_setup(session, args)
    parts = validate_field_path(msg_type, args.field) if args.field is not None else []
    wanted = 1 if args.once else args.count
    truncate = args.truncate_length or None
    received = [0]

    def on_message(msg) -> None:
        if wanted is not None and received[0] >= wanted:
            return
        received[0] += 1
        value = resolve_field(msg, parts) if parts else msg
        sys.stdout.write(message_to_yaml(value, truncate_length=truncate,
                                         flow_style=args.flow_style))
        sys.stdout.write('---\n')
        sys.stdout.flush()

    session.node.create_subscription(msg_type, topic, on_message, qos,
                                     event_callbacks=_event_callbacks(topic))
    done = session.spin_until(
        lambda: wanted is not None and received[0] >= wanted, deadline)
    if done:
        return 0
    # Only a timeout ends the loop otherwise.
    if wanted is None and received[0] > 0:
        return 0
    took = f'{time.monotonic() - start:.1f} s'
    if wanted in (None, 1):
        raise InspectTimeoutError(f'timeout: no message on {topic} within {took}')
    raise InspectTimeoutError(
        f'timeout: {received[0]} of {wanted} messages on {topic} within {took}')


def _cmd_hz(session, args) -> int:
    from neuroarm_ros.inspect.errors import InspectTimeoutError
    from neuroarm_ros.inspect.rate import format_rate_stats, RateStatistics
    deadline = _deadline(args.timeout)
    start = time.monotonic()
    topic, msg_type, qos = _subscription_setup(session, args)
    stats = RateStatistics(window=args.window)

    def on_message(_raw, info) -> None:
        if args.count is not None and stats.messages >= args.count:
            return
        stamp = info.get('received_timestamp') if isinstance(info, dict) else None
        stats.add(stamp if stamp else time.time_ns())

    session.node.create_subscription(msg_type, topic, on_message, qos, raw=True,
                                     event_callbacks=_event_callbacks(topic))
    next_report = [time.monotonic() + 1.0]
    printed = [None]

    def report() -> None:
        result = stats.stats()
        if result is None:
            print(f'waiting for messages on {topic} ...' if stats.messages == 0
                  else 'one message so far', file=sys.stderr, flush=True)
        else:
            print(format_rate_stats(result), flush=True)
        printed[0] = stats.messages

    def done() -> bool:
        if args.count is not None and stats.messages >= args.count:
            return True
        if time.monotonic() >= next_report[0]:
            next_report[0] += 1.0
            report()
        return False

    try:
        finished = session.spin_until(done, deadline)
    except KeyboardInterrupt:
        if stats.stats() is not None and printed[0] != stats.messages:
            report()
        raise
    if finished or (args.count is None and stats.stats() is not None):
        if printed[0] != stats.messages:
            report()
        return 0
    need = '2 messages' if args.count is None else f'{max(args.count, 2)} messages'
    raise InspectTimeoutError(
        f'timeout: {stats.messages} of {need} on {topic} within '
        f'{time.monotonic() - start:.1f} s')


def _cmd_goal(session, args) -> int:
    from geometry_msgs.msg import PointStamped
    from rclpy.duration import Duration

    from neuroarm_ros.inspect.errors import InspectError, InspectTimeoutError
    from neuroarm_ros.interface import RECORDER
    from neuroarm_ros.nodes.qos import GOAL_QOS

    topic = session.resolve(args.topic)
    if args.frame == 'shoulder' and topic.rsplit('/', 1)[-1] == 'goal':
        from neuroarm_ros.model import load_arm
        from neuroarm_ros.view.goals import goal_refusal
        refusal = goal_refusal(load_arm(), args.x, args.z)
        if refusal is not None:     # the posture network would refuse it: say why, send none
            raise InspectError(f'goal refused, not sent: {refusal}')
    # the goal's QoS from the interface table (latched, as the goal publisher offers it)
    pub = session.node.create_publisher(PointStamped, topic, GOAL_QOS)
    msg = PointStamped()
    msg.header.stamp = session.node.get_clock().now().to_msg()
    msg.header.frame_id = args.frame
    msg.point.x = args.x
    msg.point.y = 0.0
    msg.point.z = args.z
    pub.publish(msg)
    print(f'published goal x={args.x:g} z={args.z:g} m (frame {args.frame}) on {topic}',
          flush=True)
    if args.keep:
        print('offering it to late subscribers until Ctrl-C', file=sys.stderr, flush=True)
        session.spin_until(lambda: False, _deadline(args.timeout))
        return 0

    wait = args.timeout if args.timeout is not None else GOAL_WAIT_S
    deadline = time.monotonic() + wait
    zero = Duration(seconds=0)
    state = {'seen': None, 'since': None, 'taken': 0}

    ns = args.namespace or '/'
    # The run's own listeners to a goal: the posture network, which acts on it, and the
    # recorder, which keeps it in the bag (a goal the bag lacks splits no reach there).
    listeners = ('posture_network', RECORDER)

    def graph_ready() -> bool:
        # Every subscription the graph lists is matched, and each of the run's listeners that
        # the graph shows in this namespace is among them.
        if pub.get_subscription_count() < session.node.count_subscribers(topic):
            return False
        present = {name for name, node_ns in session.node.get_node_names_and_namespaces()
                   if node_ns == ns and name in listeners}
        subscribed = {i.node_name for i in session.node.get_subscriptions_info_by_topic(topic)
                      if i.node_namespace == ns}
        return present <= subscribed

    def delivered() -> bool:
        # Every matched subscriber acknowledged, and for GOAL_QUIET_S neither a new subscriber
        # matched nor a new node appeared, so subscribers discovered at about the same time
        # (a recorder's participant answering later than the posture network's) all get the
        # goal before we exit.
        count = pub.get_subscription_count()
        nodes = len(session.node.get_node_names_and_namespaces())
        now = time.monotonic()
        if count > 0 and graph_ready() and pub.wait_for_all_acked(zero):
            if state['since'] is None or (count, nodes) != state['seen']:
                state['since'] = now
            state['seen'] = (count, nodes)
            state['taken'] = max(state['taken'], count)
            return now - state['since'] >= GOAL_QUIET_S
        state['since'] = None
        return count == 0 and state['taken'] > 0  # it took the goal and left

    if session.spin_until(delivered, deadline):
        n = state['taken']
        print(f'goal taken by {n} subscriber{"s" if n != 1 else ""}', flush=True)
        return 0
    count = pub.get_subscription_count()
    if count == 0:
        raise InspectTimeoutError(f'timeout: no subscriber on {topic} within {wait:g} s '
                                  f'({_domain_hint(args)})')
    raise InspectTimeoutError(
        f'timeout: {count} subscriber(s) on {topic} did not acknowledge the goal '
        f'within {wait:g} s')


_COMMANDS = {
    'topics': _cmd_topics,
    'echo': _cmd_echo,
    'hz': _cmd_hz,
    'goal': _cmd_goal,
}


def run(args: argparse.Namespace) -> int:
    """Run the chosen ``neuroarm inspect`` sub-command; return the exit status."""
    stop = _StopSignals()
    try:
        stop.install()          # first: a Ctrl-C from now on ends the inspector
        return _run(args, stop)
    except KeyboardInterrupt:
        return 130
    except _Terminated:
        return 143
    finally:
        stop.restore()


def _run(args: argparse.Namespace, stop: _StopSignals) -> int:
    prog = f'neuroarm inspect {args.inspect_command}'
    if getattr(args, 'once', False) and getattr(args, 'count', None) is not None:
        print(f'{prog}: error: give --once or --count, not both', file=sys.stderr)
        return 2
    try:
        from neuroarm_ros.inspect.errors import InspectError, UnknownFieldError
        from neuroarm_ros.inspect.graph import Session
    except ImportError as exc:
        print(f'{prog}: error: rclpy is needed: {exc}', file=sys.stderr)
        return 1
    try:
        network = net.network_from_args(args)
    except net.NetworkError as exc:
        print(f'{prog}: error: {exc}', file=sys.stderr)
        return 2
    for note in net.apply(network):
        print(f'{prog}: note: {note}', file=sys.stderr)
    try:
        with Session(namespace=args.namespace, domain_id=args.domain,
                     network=network, interrupted=stop.requested) as session:
            return _COMMANDS[args.inspect_command](session, args)
    except InspectError as exc:
        print(f'{prog}: error: {exc}', file=sys.stderr)
        return 2 if isinstance(exc, UnknownFieldError) else 1
    except ValueError as exc:
        print(f'{prog}: error: {exc}', file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130
    except _Terminated:
        return 143
    except BrokenPipeError:
        # The reader went away (e.g. `| head`): stop quietly.
        try:
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, sys.stdout.fileno())
        except OSError:
            pass
        return 0
