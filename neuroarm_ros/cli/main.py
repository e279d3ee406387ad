# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""Entry point of ``neuroarm``: dispatches to one module a verb.

Each verb module under ``neuroarm_ros.cli`` offers ``HELP`` (one line),
``add_arguments(parser)`` and ``run(args) -> int`` (the exit status).
Verb modules are imported only when their verb is used, so ``neuroarm
analyze`` works where rclpy is not installed.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys

from neuroarm_ros import phases
from neuroarm_ros.cli.args import one_line_errors

__all__ = ['main', 'VERBS']

#: verb name -> module under neuroarm_ros.cli, in the order ``--help`` lists them.
VERBS = {
    'run': 'run',
    'reference': 'reference',
    'analyze': 'analyze',
    'inspect': 'inspect',
    'view': 'view',
    'bag': 'bag',
    'bench': 'bench',
    'fidelity': 'fidelity',
    'sweep': 'sweep',
    'fit': 'fit',
}


def _version() -> str:
    from importlib.metadata import PackageNotFoundError, version
    try:
        return version('neuroarm_ros')
    except PackageNotFoundError:
        return 'unknown (not installed)'


def _build_parser(argv: list[str]) -> tuple[argparse.ArgumentParser, dict]:
    parser = argparse.ArgumentParser(
        prog='neuroarm',
        description='Simulate, record and analyse the Ogihara & Yamazaki arm model.')
    parser.add_argument('--version', action='version', version=f'neuroarm {_version()}')
    sub = parser.add_subparsers(dest='verb', metavar='VERB')
    sub.required = True
    modules = {}
    wanted = next((a for a in argv if not a.startswith('-')), None)
    for verb, modname in VERBS.items():
        if wanted in VERBS and verb != wanted:
            # Only import the verb in use; others get a bare entry for --help.
            sub.add_parser(verb)
            continue
        try:
            module = importlib.import_module(f'neuroarm_ros.cli.{modname}')
        except ImportError as exc:
            if wanted == verb:
                raise SystemExit(f'neuroarm {verb}: cannot start: {exc}') from None
            sub.add_parser(verb, help=f'(unavailable: {exc})')
            continue
        verb_parser = sub.add_parser(verb, help=module.HELP, description=module.HELP)
        module.add_arguments(verb_parser)
        modules[verb] = module
    one_line_errors(parser)
    return parser, modules


def main(argv: list[str] | None = None) -> int:
    """Run ``neuroarm``; return the exit status.

    Without ``argv`` (the process's own command line) a verb whose module sets
    ``EXIT_AT_ONCE`` ends the process as soon as it returns, its output flushed: finalising
    the interpreter (rclpy, Fast DDS, numba and llvm torn down) does nothing such a verb
    needs and took 1-4 s after ``neuroarm run`` had printed its verdict.
    """
    own = argv is None
    argv = sys.argv[1:] if argv is None else list(argv)
    phases.mark('run', 'main')
    module = None
    try:       # a Ctrl-C while the verb's module loads is one too: 130, no traceback
        parser, modules = _build_parser(argv)
        args = parser.parse_args(argv)
        phases.mark('run', 'imported')
        module = modules[args.verb]
        status = int(module.run(args) or 0)
    except KeyboardInterrupt:
        status = 130
    if own and (module is None or getattr(module, 'EXIT_AT_ONCE', False)):
        for stream in (sys.stdout, sys.stderr):
            try:
                stream.flush()
            except (OSError, ValueError):
                pass
        phases.mark('run', 'exit')
        os._exit(status)
    return status


if __name__ == '__main__':
    sys.exit(main())
