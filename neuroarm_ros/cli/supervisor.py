# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The processes of ``neuroarm run``: starting, watching and stopping them.

Each node runs as a :class:`Child` in a session (process group) of its own, in the
environment of :func:`child_env`, its output relayed line by line. A node process is either
a new interpreter (``python -m neuroarm_ros.nodes.<name>``), or forked by a :class:`Zygote`
(``neuroarm run``: a process that preloads while the run makes its plan), or, where
:func:`can_fork`, a fork of this process after :func:`preload` imported rclpy, numpy, numba
and the node modules and loaded the compiled steps once for all of them:
:func:`start_children` forks them all before any relay thread starts, and before this
process starts rclpy (no middleware thread exists to be lost in a fork). A forked node
runs the module's ``main`` as ``-m`` would, with the descriptors an exec would keep (0-2),
and never returns into this process's code.
:func:`stop_children` sends SIGINT to every group, then SIGKILL after :data:`STOP_GRACE` to
what is left; a :class:`Watchdog` process kills the groups if this process dies without doing so.
:func:`start_ros` starts rclpy in this process (for the run's own node, and the nodes of
``--in-process``), and :class:`StopSignals` turns SIGINT / SIGTERM into a request to stop.
``neuroarm bench graph`` starts and stops its processes with these too.
"""

from __future__ import annotations

import array
import collections
import fcntl
import importlib
import importlib.util
import io
import json
import os
from pathlib import Path
import signal
import socket
import subprocess
import sys
import threading
import time
from typing import TYPE_CHECKING
import warnings

from neuroarm_ros import interface
from neuroarm_ros import network as net
from neuroarm_ros import phases

if TYPE_CHECKING:
    from neuroarm_ros.cli.reporter import Reporter

__all__ = ['can_fork', 'check_boundary', 'Child', 'child_env', 'FORK_ENV', 'preload',
           'recorder_available', 'start_children', 'start_ros', 'RECORDER_STOP_GRACE',
           'STOP_GRACE', 'stop_children', 'StopSignals', 'Watchdog', 'Zygote']

#: The environment variable that turns forking off: ``0`` starts every node as a new
#: interpreter (``neuroarm bench startup`` compares the two).
FORK_ENV = 'NEUROARM_FORK'
#: Whether rclpy was started in this process (:func:`start_ros`): no fork after that.
_ros_started = False
#: The node modules :func:`preload` imported.
_preloaded: set[str] = set()

#: Seconds between SIGINT and SIGKILL when stopping the children: a node waits up to 2 s
#: for its last messages to be acknowledged (``nodes.common.FLUSH_TIMEOUT``); the recorder
#: takes what is in flight (up to 3 s) and then closes its bag, which it must not lose.
STOP_GRACE = 3.0
RECORDER_STOP_GRACE = 8.0

_WATCHDOG = r"""
import os, signal, sys, time
groups = []
for line in sys.stdin:
    line = line.strip()
    if line.isdigit():
        groups.append(int(line))
def alive(pgid):
    try:
        os.killpg(pgid, 0)
    except OSError:
        return False
    return True
for pgid in groups:
    try:
        os.killpg(pgid, signal.SIGINT)
    except OSError:
        pass
deadline = time.monotonic() + 1.0
while time.monotonic() < deadline and any(alive(pgid) for pgid in groups):
    time.sleep(0.02)
for pgid in groups:
    try:
        os.killpg(pgid, signal.SIGKILL)
    except OSError:
        pass
"""


class _Forked:
    """The part of :class:`subprocess.Popen` the supervisor uses, for a forked node."""

    def __init__(self, argv: list[str], pid: int, stdout):
        self.args = argv
        self.pid = pid
        self.stdout = stdout
        self.returncode: int | None = None

    def poll(self) -> int | None:
        if self.returncode is None:
            try:
                pid, status = os.waitpid(self.pid, os.WNOHANG)
            except ChildProcessError:
                pid, status = self.pid, 255 << 8
            if pid:
                self.returncode = os.waitstatus_to_exitcode(status)
        return self.returncode

    def wait(self, timeout: float | None = None) -> int:
        deadline = None if timeout is None else time.monotonic() + timeout
        while self.poll() is None:
            if deadline is not None and time.monotonic() >= deadline:
                raise subprocess.TimeoutExpired(self.args, timeout)
            time.sleep(0.005)
        return self.returncode

    def kill(self) -> None:
        try:
            os.kill(self.pid, signal.SIGKILL)
        except OSError:
            pass


def can_fork() -> bool:
    """Whether node processes may be forked from this one.

    Not once rclpy was started here (:func:`start_ros`, or any Fast DDS thread alive: the
    child would miss the middleware's threads and hold what they held), and not with
    ``NEUROARM_FORK=0``.
    """
    return (hasattr(os, 'fork') and not _ros_started
            and os.environ.get(FORK_ENV, '1').strip() != '0' and not _middleware_threads())


def _middleware_threads() -> list[str]:
    """The names of this process's Fast DDS threads (``dds.*``; one outlives its context)."""
    names = []
    try:
        tasks = os.listdir('/proc/self/task')
    except OSError:
        return ['unknown']           # cannot tell: do not fork
    for task in tasks:
        try:
            with open(f'/proc/self/task/{task}/comm') as comm:
                name = comm.read().strip()
        except OSError:
            continue                 # the thread ended
        if name.startswith('dds.'):
            names.append(name)
    return names


def preload(modules, who: str = 'run') -> float:
    """Import rclpy and ``modules`` and load the compiled steps, for forked nodes to share.

    Returns the seconds it took. A no-op where :func:`can_fork` is false. Its phases are
    marked as ``who``'s (:mod:`neuroarm_ros.phases`).
    """
    if not can_fork():
        return 0.0
    start = time.perf_counter()
    import rclpy  # noqa: F401
    from rclpy import experimental  # noqa: F401  (the EventsExecutor)

    from neuroarm_ros.model import backend, load_arm
    phases.mark(who, 'preload_rclpy')
    for module in modules:
        importlib.import_module(module)
        _preloaded.add(module)
    phases.mark(who, 'preload_nodes')
    _load_type_support(modules)
    phases.mark(who, 'preload_type_support')
    arm = load_arm()
    arm.reachable((0.0, 0.0))        # the workspace raster, shared (model.arm caches it)
    phases.mark(who, 'preload_arm')
    if backend.default() == 'compiled':
        backend.warm_up(arm)
    return time.perf_counter() - start


def _load_type_support(modules) -> None:
    """Load the C type support of every message and service the nodes and rclpy's own use.

    A node loads it at its first publisher, subscription or service of a type (70-80 ms
    a process, most of it importing rosidl_generator_py); loaded here, before the forks, it
    is loaded once for all of them. Loading starts no thread.
    """
    from rclpy.type_support import check_for_type_support
    owners = [*modules, 'rclpy.parameter_service', 'rclpy.type_description_service',
              'rclpy.time_source', 'rcl_interfaces.msg']
    seen = set()
    for name in owners:
        try:
            module = importlib.import_module(name)
        except ImportError:
            continue
        for value in vars(module).values():
            if (isinstance(value, type) and value not in seen
                    and hasattr(type(value), '__import_type_support__')):
                seen.add(value)
                try:
                    check_for_type_support(value)
                except (AttributeError, ImportError, TypeError):
                    pass         # the node loads it itself, as without a preload


def _fork(argv: list[str], env: dict) -> _Forked:
    """Fork ``argv`` = ``[python, -m, module, *args]``; the child runs ``module.main()``."""
    module = argv[2]
    read, write = os.pipe()
    for stream in (sys.stdout, sys.stderr):
        stream.flush()
    with warnings.catch_warnings():
        # tracing's listener threads (lttng-ust, loaded with rclpy) are the only others
        warnings.simplefilter('ignore', DeprecationWarning)
        pid = os.fork()
    if pid == 0:                            # pragma: no cover - the child
        code = 1
        try:
            os.setsid()
            null = os.open(os.devnull, os.O_RDONLY)
            os.dup2(null, 0)
            os.dup2(write, 1)
            os.dup2(write, 2)
            _close_what_exec_would()
            sys.stdin = open(0, closefd=False)
            sys.stdout = io.TextIOWrapper(open(1, 'wb', closefd=False), line_buffering=True,
                                          write_through=True)
            sys.stderr = io.TextIOWrapper(open(2, 'wb', closefd=False), line_buffering=True,
                                          write_through=True, errors='backslashreplace')
            for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGPIPE):
                signal.signal(sig, signal.SIG_DFL)
            os.environ.clear()
            os.environ.update(env)
            main = importlib.import_module(module).main
            sys.argv = [sys.modules[module].__file__, *argv[3:]]
            _set_title(argv)
            code = main()
        except SystemExit as exc:
            code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
            if not isinstance(exc.code, (int, type(None))):
                print(exc.code, file=sys.stderr)
        except BaseException:
            import traceback
            traceback.print_exc()
            code = 1
        finally:
            try:
                sys.stdout.flush()
                sys.stderr.flush()
            finally:
                os._exit(code if isinstance(code, int) else 0)
    os.close(write)
    return _Forked(argv, pid, open(read, 'r', buffering=1, errors='replace'))


def _set_title(argv: list[str]) -> None:
    """Show ``argv`` as this process's command line and its module as its name.

    The name (``comm``, what top shows) is the module's last part, e.g. ``plant``; the
    command line (``ps``, ``/proc/PID/cmdline``) is ``argv`` written over this process's
    own, as far as that reaches (the environment after it is left as it is).
    """
    import ctypes
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(15, argv[2].rsplit('.', 1)[-1][:15].encode(), 0, 0, 0)   # PR_SET_NAME
        with open('/proc/self/stat', 'rb') as stat:
            fields = stat.read().rsplit(b')', 1)[1].split()
        start, end = int(fields[45]), int(fields[46])      # arg_start, arg_end (48, 49)
        title = ' '.join(['python', *argv[1:]]).encode()[:end - start - 1]
        ctypes.memmove(start, title + bytes(end - start - len(title)), end - start)
    except (OSError, AttributeError, IndexError, ValueError):
        pass                 # a title is a convenience: the node runs without one


def _close_what_exec_would() -> None:
    """Close the descriptors above 2 marked close-on-exec (a pipe to another child, ...)."""
    for name in os.listdir('/proc/self/fd'):
        fd = int(name)
        if fd > 2:
            try:
                if fcntl.fcntl(fd, fcntl.F_GETFD) & fcntl.FD_CLOEXEC:
                    os.close(fd)
            except OSError:
                pass


class Child:
    """A node process in a session of its own; its output relayed line by line."""

    def __init__(self, name: str, argv: list[str], env: dict, reporter: Reporter,
                 fork: bool = False, relay: bool = True, proc: _Forked | None = None):
        """Start ``argv``; each line it prints goes to ``reporter.line`` as ``[name] line``.

        Args:
            name: the node's name, prefixed to its lines.
            argv: the command; ``[python, -m, module, ...]`` for a node.
            env: the child's whole environment.
            reporter: where its lines go.
            fork: fork this process for ``argv`` = ``[python, -m, module, ...]`` where
                :func:`can_fork` and ``module`` was preloaded (:func:`preload`).
            relay: start relaying the output now (else :meth:`start_relay`).
            proc: the node forked already (by a :class:`Zygote`): watch and relay it.
        """
        self.name = name
        self.forked = proc is not None or (
            fork and len(argv) > 2 and argv[1] == '-m' and argv[2] in _preloaded
            and can_fork())
        if proc is not None:
            self.proc = proc
        elif self.forked:
            self.proc = _fork(argv, env)
        else:
            self.proc = subprocess.Popen(
                argv, env=env, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                stderr=subprocess.STDOUT, start_new_session=True, text=True, bufsize=1)
        self.tail: collections.deque[str] = collections.deque(maxlen=20)
        self._reporter = reporter
        self._thread = threading.Thread(target=self._relay, daemon=True)
        if relay:
            self._thread.start()

    def start_relay(self) -> None:
        """Start relaying the child's output (once)."""
        if not self._thread.is_alive() and self._thread.ident is None:
            self._thread.start()

    def _relay(self) -> None:
        for line in self.proc.stdout:
            line = line.rstrip('\n')
            self.tail.append(line)
            self._reporter.line(f'[{self.name}] {line}')

    @property
    def pgid(self) -> int:
        """The process group (= pid, a session leader)."""
        return self.proc.pid

    def signal(self, sig: int) -> None:
        """Signal the child's whole process group."""
        try:
            os.killpg(self.pgid, sig)
        except OSError:
            pass

    def join_output(self) -> None:
        """Wait for the relay of the child's last lines."""
        if self._thread.ident is not None:
            self._thread.join(timeout=0.5)


def start_children(specs: list[tuple[str, list[str]]], env: dict, reporter: Reporter,
                   fork: bool = True) -> list[Child]:
    """Start ``(name, argv)`` children, forked where possible, then relay their output.

    Every fork happens before any relay thread of these children runs.
    """
    children: list[Child] = []
    try:
        for name, argv in specs:
            children.append(Child(name, argv, env, reporter, fork=fork, relay=False))
    finally:
        for child in children:
            child.start_relay()
    return children


#: prctl(2) option: orphaned descendants are re-parented to this process, not to init.
_PR_SET_CHILD_SUBREAPER = 36


class Zygote:
    """A process forked at the start of a run that preloads the nodes and forks them on request.

    ``neuroarm run`` makes it as soon as its verb is known (``cli.run`` imports little),
    before it checks its arguments, loads the model and makes its own node, so that the
    preload (:func:`preload`: rclpy, the node modules, the model, numba's compiled steps)
    runs meanwhile, on the other core. Once the plan is made, :meth:`request` sends it the
    nodes' command lines and environment, and :meth:`start_children` takes the nodes once
    the run's own node is made; the zygote forks each
    node as :func:`_fork` does (a session of its own, ``module.main()`` run as ``-m`` would)
    and sends back their pids and output pipes (descriptors over a Unix socket), then exits.
    This process is the nodes' subreaper (``PR_SET_CHILD_SUBREAPER``): once the zygote has
    exited they are its children, watched, signalled and reaped as forked ones are. The
    zygote is in a session of its own (a Ctrl-C at the terminal is this process's to handle)
    and ends by itself when this process goes before asking (end of file on its socket).
    """

    def __init__(self, modules):
        """Fork the zygote; it preloads ``modules`` at once.

        Raises:
            OSError: no fork, no Unix socket or no subreaper here.
        """
        import ctypes
        libc = ctypes.CDLL(None, use_errno=True)
        if libc.prctl(_PR_SET_CHILD_SUBREAPER, 1, 0, 0, 0) != 0:
            raise OSError(ctypes.get_errno(), 'prctl(PR_SET_CHILD_SUBREAPER)')
        self._sock, theirs = socket.socketpair(socket.AF_UNIX, socket.SOCK_SEQPACKET)
        for stream in (sys.stdout, sys.stderr):
            stream.flush()
        with warnings.catch_warnings():
            # numpy's BLAS threads (pthread_atfork-safe) are the only others this early
            warnings.simplefilter('ignore', DeprecationWarning)
            pid = os.fork()
        if pid == 0:                        # pragma: no cover - the zygote
            self._sock.close()
            _zygote(theirs, list(modules))
        theirs.close()
        self.pid = pid
        self._done = False
        self._asked: list[list[str]] | None = None

    def request(self, specs: list[tuple[str, list[str]]], env: dict) -> bool:
        """Ask the zygote to fork ``(name, argv)`` nodes in ``env`` as soon as it has preloaded.

        Returns at once (False if the zygote is gone); :meth:`start_children` with the same
        ``specs`` takes the nodes. Meanwhile this process makes its own node: the plant's
        start gate waits for it as for every subscriber it counts.
        """
        if self._done or self._asked is not None:
            return False
        self._asked = [argv for _, argv in specs]
        try:
            self._sock.sendall(json.dumps({'argvs': self._asked, 'env': dict(env)}).encode())
        except OSError:
            self._done = True
            self._reap()
            return False
        return True

    def start_children(self, specs: list[tuple[str, list[str]]], env: dict,
                       reporter: Reporter) -> list[Child] | None:
        """Have the zygote fork ``(name, argv)`` nodes in ``env``; relay their output.

        Sends the request unless :meth:`request` did (with these ``specs``), then waits for
        the zygote's answer.

        Returns:
            The children, or None if the zygote could not (it died, or was used already):
            the caller starts them itself then.
        """
        if self._asked is None:
            self.request(specs, env)
        if self._done:
            return None
        self._done = True
        try:
            data, fds, _, _ = socket.recv_fds(self._sock, 1 << 16, len(specs))
            pids = json.loads(data) if data else None
        except (OSError, ValueError):
            pids, fds = None, []
        finally:
            self._reap()
        if not pids or len(pids) != len(specs) or len(fds) != len(specs):
            for pid in pids or []:
                _kill_group(pid)
            for fd in fds:
                os.close(fd)
            return None
        children = [Child(name, argv, env, reporter, relay=False,
                          proc=_Forked(argv, pid, open(fd, 'r', buffering=1,
                                                       errors='replace')))
                    for (name, argv), pid, fd in zip(specs, pids, fds)]
        for child in children:
            child.start_relay()
        return children

    def close(self) -> None:
        """End the zygote if it is still there (a run that started no node)."""
        self._done = True
        self._sock.close()
        self._reap(kill=True)

    def _reap(self, kill: bool = False) -> None:
        if self.pid is None:
            return
        try:
            if kill:
                os.kill(self.pid, signal.SIGKILL)
            os.waitpid(self.pid, 0)
        except OSError:
            pass
        self.pid = None


def _kill_group(pgid: int) -> None:
    try:
        os.killpg(pgid, signal.SIGKILL)
    except OSError:
        pass


def _zygote(sock: socket.socket, modules: list[str]) -> None:  # pragma: no cover - forked
    """The zygote's life: preload, fork the nodes asked for, send their pids and pipes, exit.

    If the pids cannot be sent (the run is gone), the nodes are killed.
    """
    code = 1
    procs: list[_Forked] = []
    try:
        os.setsid()
        try:
            preload(modules, 'zygote')
        except Exception:  # noqa: BLE001 - a node imports what it needs itself then
            pass
        phases.mark('zygote', 'preloaded')
        data = sock.recv(1 << 22)
        if data:
            request = json.loads(data)
            for argv in request['argvs']:
                procs.append(_fork(argv, request['env']))
            fds = [proc.stdout.fileno() for proc in procs]
            sock.sendmsg([json.dumps([proc.pid for proc in procs]).encode()],
                         [(socket.SOL_SOCKET, socket.SCM_RIGHTS, array.array('i', fds))])
        code = 0
    except BaseException:  # noqa: B036 - whatever happens, never return into the run's code
        for proc in procs:
            _kill_group(proc.pid)
    finally:
        os._exit(code)


class Watchdog:
    """A process that kills the watched groups if this one dies without stopping them.

    It reads process group ids from a pipe; when the pipe closes (this process stopped its
    children and called :meth:`close`, or died), it sends SIGINT to each, then SIGKILL to
    those still there after a second (at once if none is: a clean stop does not wait).
    """

    def __init__(self):
        """Start the watchdog process, in a session of its own."""
        self.proc = subprocess.Popen([sys.executable, '-c', _WATCHDOG], stdin=subprocess.PIPE,
                                     text=True, start_new_session=True)

    def watch(self, child: Child) -> None:
        """Add ``child``'s process group."""
        self.proc.stdin.write(f'{child.pgid}\n')
        self.proc.stdin.flush()

    def close(self) -> None:
        """Close the pipe and wait for the watchdog to finish."""
        self.proc.stdin.close()
        self.proc.wait(timeout=3.0)


def child_env(network: net.Network = net.DEFAULT_NETWORK) -> dict:
    """The environment of a child: this one in ``network``'s, unbuffered, this tree first."""
    env = net.environment(network).applied_to(os.environ)
    env['PYTHONUNBUFFERED'] = '1'
    root = str(Path(__file__).resolve().parents[2])
    env['PYTHONPATH'] = root + (os.pathsep + env['PYTHONPATH'] if env.get('PYTHONPATH') else '')
    return env


def stop_children(children: list[Child]) -> None:
    """SIGINT to every group, SIGKILL after STOP_GRACE (the recorder's: longer) to the rest."""
    live = [c for c in children if c.proc.poll() is None]
    for child in live:
        child.signal(signal.SIGINT)
    start = time.monotonic()
    for child in live:
        grace = RECORDER_STOP_GRACE if child.name == interface.RECORDER else STOP_GRACE
        try:
            child.proc.wait(timeout=max(start + grace - time.monotonic(), 0.01))
        except subprocess.TimeoutExpired:
            pass
    for child in children:
        if child.proc.poll() is None:
            child.signal(signal.SIGKILL)
            child.proc.wait(timeout=1.0)
        else:
            child.signal(signal.SIGKILL)   # grandchildren, if any
        child.join_output()


def start_ros(log_level: str):
    """An rclpy context of its own, initialised at ``log_level``, without signal handlers."""
    import rclpy
    from rclpy.context import Context
    from rclpy.signals import SignalHandlerOptions
    global _ros_started
    _ros_started = True
    context = Context()
    rclpy.init(args=['--ros-args', '--log-level', log_level], context=context,
               signal_handler_options=SignalHandlerOptions.NO)
    return context


def check_boundary(network: net.Network, reporter: Reporter) -> None:
    """Warn if, in localhost mode, this process has a socket bound beyond loopback.

    Checked once its first node exists. The children share its environment; a socket on
    another address means the Fast DDS profile did not take (a user's configuration, a
    damaged profile file).
    """
    if network.mode != 'localhost':
        return
    try:
        outside = net.non_loopback(net.bound_sockets(os.getpid()))
    except OSError:
        return
    if outside:
        shown = ', '.join(f'{s.address}:{s.port}' for s in outside[:3])
        reporter.line(f'neuroarm run: warning: sockets bound beyond loopback ({shown}): '
                      'the graph may be reachable from other hosts (see SECURITY.md)')


def recorder_available() -> bool:
    """Whether the bag recorder's module is installed."""
    return importlib.util.find_spec(interface.RECORDER_NODE.module) is not None


class StopSignals:
    """Records SIGINT / SIGTERM instead of raising, until :meth:`restore`."""

    def __init__(self):
        """Install the handlers."""
        self.signum = 0
        self._old = {}
        for sig in (signal.SIGINT, signal.SIGTERM):
            self._old[sig] = signal.signal(sig, self._handler)

    def _handler(self, signum, _frame) -> None:
        self.signum = signum

    def exit_status(self) -> int:
        """128 + the signal number if one came, else 0."""
        return 128 + self.signum if self.signum else 0

    def restore(self) -> None:
        """Put the previous handlers back."""
        for sig, handler in self._old.items():
            signal.signal(sig, handler)
