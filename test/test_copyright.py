# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""Every Python file carries the project's copyright and SPDX license header.

ament_copyright is not installable from PyPI, so this is our own check of the one header
the project uses::

    # Copyright 2026 The neuroarm_ros authors
    # SPDX-License-Identifier: Apache-2.0

as the first two lines (after an optional ``#!`` line).
"""

from __future__ import annotations

from pathlib import Path
import re

import pytest

__all__: list[str] = []

ROOT = Path(__file__).resolve().parents[1]
CHECKED_DIRS = ('neuroarm_ros', 'test', 'launch')
CHECKED_FILES = ('setup.py',)

COPYRIGHT = re.compile(r'# Copyright (\d{4})(-\d{4})? The neuroarm_ros authors')
SPDX = '# SPDX-License-Identifier: Apache-2.0'


def header_problem(text: str) -> str | None:
    """Return what is wrong with the header of a Python source, or None if it is right.

    Args:
        text: the file's content.

    Returns:
        A one-line description of the problem, or None.
    """
    lines = text.splitlines()
    if lines and lines[0].startswith('#!'):
        lines = lines[1:]
    if not lines or not COPYRIGHT.fullmatch(lines[0]):
        return "first line is not '# Copyright <year> The neuroarm_ros authors'"
    if len(lines) < 2 or lines[1] != SPDX:
        return f"second line is not '{SPDX}'"
    return None


def python_files() -> list[Path]:
    """Return the Python files the header applies to, sorted."""
    files = [ROOT / name for name in CHECKED_FILES]
    for folder in CHECKED_DIRS:
        files += (ROOT / folder).rglob('*.py')
    return sorted(
        f for f in files
        if f.is_file() and not any(p.startswith(('.', '_')) and p != '__init__.py'
                                   for p in f.relative_to(ROOT).parts))


@pytest.mark.copyright
@pytest.mark.linter
def test_copyright() -> None:
    """Each checked file starts with the copyright and SPDX lines."""
    files = python_files()
    assert ROOT / 'setup.py' in files and Path(__file__).resolve() in files
    problems = [f'{f.relative_to(ROOT)}: {p}' for f in files
                if (p := header_problem(f.read_text(encoding='utf-8')))]
    assert not problems, 'Files without the license header:\n' + '\n'.join(problems)


@pytest.mark.linter
@pytest.mark.parametrize(('text', 'ok'), [
    (f'# Copyright 2026 The neuroarm_ros authors\n{SPDX}\n"""Doc."""\n', True),
    (f'#!/usr/bin/env python3\n# Copyright 2026 The neuroarm_ros authors\n{SPDX}\n', True),
    (f'# Copyright 2025-2026 The neuroarm_ros authors\n{SPDX}\n', True),
    (f'"""Doc."""\n# Copyright 2026 The neuroarm_ros authors\n{SPDX}\n', False),
    ('# Copyright 2026 The neuroarm_ros authors\n# SPDX-License-Identifier: MIT\n', False),
    ('# Copyright 2026 Someone else\n# SPDX-License-Identifier: Apache-2.0\n', False),
    ('# Copyright 2026 The neuroarm_ros authors\n', False),
    ('', False),
])
def test_header_check(text: str, ok: bool) -> None:
    """The header check accepts the project header and refuses anything else."""
    assert (header_problem(text) is None) == ok
