# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""``neuroarm bench graph --across-hosts``: the graph split over two network namespaces."""

from __future__ import annotations

import json
import os
import sys
import tempfile

__all__ = ['across_hosts', 'Refused', 'REMOTE_NODES']


#: The nodes on the second "host" of --across-hosts.
REMOTE_NODES = 'posture_network,motoneuron_network,goal_publisher'


def across_hosts(args, log) -> dict:
    """The realtime measurement of the graph split over two namespaces (the package docstring)."""
    import subprocess
    from neuroarm_ros import netns
    reason = netns.unavailable_reason()
    if reason is not None:
        raise Refused(f'--across-hosts {reason}')
    params = tempfile.NamedTemporaryFile('w', suffix='.yaml', prefix='neuroarm-bench-')
    params.write('goal_publisher:\n  ros__parameters:\n    loop: true\n')
    params.flush()
    env = dict(os.environ, NEUROARM_EXECUTOR=args.executor, PYTHONUNBUFFERED='1')
    with params, netns.linked_namespaces('203.0.113.1', '203.0.113.2',
                                         delay_ms=args.link_delay or None) as link:
        log(f'across hosts: {link.ns_a} (plant, {link.addr_a}) <-> {link.ns_b} (networks, '
            f'{link.addr_b}), netem delay {args.link_delay:g} ms each way')
        remote = netns.popen(link.ns_b, [
            sys.executable, '-m', 'neuroarm_ros.cli.main', 'run', '--network', 'subnet',
            '--peers', link.addr_a, '--nodes', REMOTE_NODES, '--no-record', '--params',
            params.name, '--log-level', 'error'], env=env, stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL)
        try:
            inner = netns.popen(link.ns_a, [
                sys.executable, '-m', 'neuroarm_ros.cli.bench_graph', '--json',
                '--seconds', str(args.seconds), '--executor', args.executor,
                '--plant-side-of', link.addr_b], env=env, stdout=subprocess.PIPE,
                stderr=subprocess.PIPE, text=True)
            try:
                out, err = inner.communicate(timeout=args.seconds + 120)
            except subprocess.TimeoutExpired:
                inner.kill()
                raise RuntimeError('the plant side did not finish') from None
        finally:
            remote.terminate()
            try:
                remote.wait(timeout=5)
            except subprocess.TimeoutExpired:
                remote.kill()
    if inner.returncode != 0 or not out.strip():
        last = (err.strip().splitlines() or ['no output'])[-1]
        raise RuntimeError(f'plant side exited {inner.returncode}: {last}')
    result = json.loads(out.strip().splitlines()[-1])
    result['link_delay_ms'] = args.link_delay
    result['hops_across_link'] = 2
    # the loop latency is three hops, two of them across the link: what is left per hop
    result['per_hop_latency_p99_ms'] = result['latency_p99_ms'] / 3
    result['per_hop_processing_p50_ms'] = (result['latency_p50_ms'] - 2 * args.link_delay) / 3
    return result


class Refused(RuntimeError):
    """The measurement cannot run here (e.g. not root for network namespaces)."""
