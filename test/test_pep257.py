# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""pep257 (pydocstyle) over the package, the tests, the launch files and setup.py.

ament_pep257's default ("ament") selection enforces numpy-style sections and the summary on
the second line; this project writes Google docstrings, so the check uses pydocstyle's
``google`` convention. The package must have docstrings (D100-D104, D106) except on magic
methods and ``__init__`` (D105, D107: the class docstring documents the arguments); test
functions are named for what they check and need none (D103 is off for test/).
"""

from __future__ import annotations

from pathlib import Path

from ament_pep257.main import main
import pytest

__all__: list[str] = []

ROOT = Path(__file__).resolve().parents[1]
CHECKED = ('neuroarm_ros', 'launch', 'setup.py')


@pytest.mark.linter
@pytest.mark.pep257
def test_pep257() -> None:
    """No docstring style error under the Google convention."""
    paths = [str(ROOT / p) for p in CHECKED if (ROOT / p).exists()]
    rc = main(argv=[*paths, '--convention', 'google', '--add-ignore', 'D105', 'D107'])
    assert rc == 0, 'Found code style errors / warnings'


@pytest.mark.linter
@pytest.mark.pep257
def test_pep257_tests() -> None:
    """The tests' docstrings follow the same style; test functions may go without one."""
    rc = main(argv=[str(ROOT / 'test'), '--convention', 'google',
                    '--add-ignore', 'D103', 'D105', 'D107'])
    assert rc == 0, 'Found code style errors / warnings'
