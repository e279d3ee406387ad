# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The processes of ``neuroarm run``: the watchdog, and nodes forked from a preloaded process."""

from __future__ import annotations

import io
import os
import signal
import subprocess
import sys
import time

from neuroarm_ros.cli import supervisor
from neuroarm_ros.cli.reporter import Reporter
from neuroarm_ros.cli.supervisor import Child, Watchdog

__all__: list[str] = []

#: Prints 'up' once its SIGINT handler is set (ignored, or exit 7), then waits.
CHILD = r"""
import signal, sys, time
if sys.argv[1] == 'ignore':
    signal.signal(signal.SIGINT, signal.SIG_IGN)
else:
    signal.signal(signal.SIGINT, lambda *_: sys.exit(7))
print('up', flush=True)
time.sleep(60)
"""


def _child(name: str, how: str, out: io.StringIO) -> Child:
    return Child(name, [sys.executable, '-c', CHILD, how], {}, Reporter(out))


def test_the_watchdog_interrupts_its_groups_and_kills_what_stays():
    out = io.StringIO()
    polite, stubborn = _child('polite', 'exit', out), _child('stubborn', 'ignore', out)
    watchdog = Watchdog()
    try:
        for child in (polite, stubborn):
            watchdog.watch(child)
        # both handlers set before the pipe closes
        deadline = time.monotonic() + 30.0
        while out.getvalue().count('up') < 2 and time.monotonic() < deadline:
            time.sleep(0.02)
        assert out.getvalue().count('up') == 2, out.getvalue()
        watchdog.close()
        assert polite.proc.wait(timeout=10.0) == 7
        assert stubborn.proc.wait(timeout=10.0) == -signal.SIGKILL
        assert watchdog.proc.returncode == 0
    finally:
        for child in (polite, stubborn):
            if child.proc.poll() is None:
                child.proc.kill()
                child.proc.wait()
            child.join_output()


#: A node module for the fork test: reports what it was given and what it holds.
FORKEE = r"""
import os, sys
def main():
    fds = sorted(os.readlink(f'/proc/self/fd/{fd}') for fd in os.listdir('/proc/self/fd')
                 if int(fd) > 2 and os.path.exists(f'/proc/self/fd/{fd}'))
    title = open('/proc/self/cmdline', 'rb').read().split(b'\0')[0].decode().split()
    print('title', title[2], 'pid', os.getpid(), 'pgid', os.getpgid(0), 'argv', *sys.argv[1:],
          'env', os.environ.get('FORKEE_VALUE'), 'fds', *fds)
    return 5
"""

#: In a fresh process (the test process may hold Fast DDS threads, where nothing forks):
#: preload the forkee, fork it beside a pipe of this process's, relay its line.
FORK_SCRIPT = r"""
import io, os, sys, time
sys.path.insert(0, sys.argv[1])
from neuroarm_ros.cli import supervisor
from neuroarm_ros.cli.reporter import Reporter
assert supervisor.can_fork()
supervisor.preload(['forkee'])
read, write = os.pipe()                      # close-on-exec: the child must not hold it
out = io.StringIO()
[child] = supervisor.start_children(
    [('forkee', [sys.executable, '-m', 'forkee', '--ros-args', '-p', 'x:=1'])],
    {'FORKEE_VALUE': 'given'}, Reporter(out))
code = child.proc.wait(timeout=60.0)
child.join_output()
print('forked', child.forked, 'code', code, 'pipe', os.readlink(f'/proc/self/fd/{write}'))
print(out.getvalue().strip())
supervisor.start_ros('error').try_shutdown()
print('after rclpy', supervisor.can_fork())
"""


def test_a_forked_node_runs_its_main_in_a_session_of_its_own(tmp_path):
    (tmp_path / 'forkee.py').write_text(FORKEE)
    env = {k: v for k, v in os.environ.items() if k != supervisor.FORK_ENV}
    proc = subprocess.run([sys.executable, '-c', FORK_SCRIPT, str(tmp_path)], env=env,
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.splitlines()
    head, relayed, after = lines[0].split(), lines[1].split(), lines[-1]
    assert head[:4] == ['forked', 'True', 'code', '5']
    pipe = head[5]
    assert relayed[0] == '[forkee]'
    fields = relayed[1:]
    assert fields[fields.index('title') + 1] == 'forkee'        # ps shows the node
    assert fields[fields.index('pid') + 1] == fields[fields.index('pgid') + 1]
    assert fields[fields.index('argv') + 1:fields.index('env')] == ['--ros-args', '-p',
                                                                    'x:=1']
    assert fields[fields.index('env') + 1] == 'given'
    assert pipe not in fields[fields.index('fds') + 1:]     # what exec would close is closed
    assert after == 'after rclpy False'                     # no fork once rclpy ran here


#: A zygote node module: once the file FORKEE_GO exists (the zygote has gone), reports its
#: parent and session, then exits (status 3) or, given ``wait``, waits to be killed.
ZYGOTE_NODE = r"""
import os, sys, time
def main():
    deadline = time.monotonic() + 60
    while not os.path.exists(os.environ['FORKEE_GO']) and time.monotonic() < deadline:
        time.sleep(0.01)
    print('node', os.getpid(), 'ppid', os.getppid(), 'sid', os.getsid(0),
          'env', os.environ.get('FORKEE_VALUE'), 'argv', *sys.argv[1:], flush=True)
    if sys.argv[1:] == ['wait']:
        time.sleep(120)
    return 3
"""

#: In a fresh process: a zygote preloads the module; this process makes its "plan", then
#: has the zygote fork two nodes; one exits, one is killed; both are reaped here.
ZYGOTE_SCRIPT = r"""
import io, os, signal, sys
sys.path.insert(0, sys.argv[1])
from neuroarm_ros.cli import supervisor
from neuroarm_ros.cli.reporter import Reporter
zygote = supervisor.Zygote(['zygote_node'])
zpid = zygote.pid
out = io.StringIO()
done, waiting = zygote.start_children(
    [('done', [sys.executable, '-m', 'zygote_node', 'x']),
     ('waiting', [sys.executable, '-m', 'zygote_node', 'wait'])],
    {'FORKEE_VALUE': 'given', 'FORKEE_GO': sys.argv[1] + '/go'}, Reporter(out))
print('zygote gone', not os.path.exists(f'/proc/{zpid}'))
open(sys.argv[1] + '/go', 'w').close()
print('again', zygote.start_children([('x', [sys.executable, '-m', 'zygote_node'])], {},
                                     Reporter(out)))
print('done', done.forked, done.proc.wait(timeout=60.0))
import time
deadline = time.monotonic() + 60.0     # killed once it has reported, however late it ran
while '[waiting]' not in out.getvalue() and time.monotonic() < deadline:
    time.sleep(0.01)
waiting.signal(signal.SIGKILL)
print('killed', waiting.proc.wait(timeout=60.0))
for child in (done, waiting):
    child.join_output()
    print('reaped', not os.path.exists(f'/proc/{child.proc.pid}'))
print('me', os.getpid())
print(out.getvalue().strip())
zygote.close()
"""


def test_a_zygote_forks_the_nodes_and_this_process_reaps_them(tmp_path):
    """The zygote's nodes run their main as forked ones do, and become this process's."""
    (tmp_path / 'zygote_node.py').write_text(ZYGOTE_NODE)
    env = {k: v for k, v in os.environ.items() if k != supervisor.FORK_ENV}
    proc = subprocess.run([sys.executable, '-c', ZYGOTE_SCRIPT, str(tmp_path)], env=env,
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.splitlines()
    assert lines[0] == 'zygote gone True'            # it forked them and exited
    assert lines[1] == 'again None'                  # one use only: the caller starts them
    assert lines[2] == 'done True 3'                 # the node's own exit status
    assert lines[3] == f'killed {-signal.SIGKILL}'
    assert lines[4:6] == ['reaped True', 'reaped True']     # no zombie left
    me = lines[6].split()[1]
    nodes = {line.split()[0]: line.split()[1:] for line in lines[7:]}
    assert set(nodes) == {'[done]', '[waiting]'}
    for name, fields in nodes.items():
        pid = fields[1]
        assert fields[fields.index('ppid') + 1] == me, fields    # this process's child
        assert fields[fields.index('sid') + 1] == pid             # a session of its own
        assert fields[fields.index('env') + 1] == 'given'
    assert nodes['[done]'][-1] == 'x' and nodes['[waiting]'][-1] == 'wait'


#: A zygote closed unused (a run whose arguments were refused) leaves no process.
UNUSED_SCRIPT = r"""
import os, sys
from neuroarm_ros.cli import supervisor
zygote = supervisor.Zygote([])
pid = zygote.pid
zygote.close()
print('gone', not os.path.exists(f'/proc/{pid}'))
"""


def test_an_unused_zygote_is_ended_and_reaped():
    env = {k: v for k, v in os.environ.items() if k != supervisor.FORK_ENV}
    proc = subprocess.run([sys.executable, '-c', UNUSED_SCRIPT], env=env,
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.split() == ['gone', 'True']
