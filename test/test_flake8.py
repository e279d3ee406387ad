# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""flake8 over the package, the tests, the launch files and setup.py, via ament_flake8.

The configuration is setup.cfg's ``[flake8]`` section: ament_flake8's own (line length 99,
single quotes, google import order) with neuroarm_ros as the application package and
Google docstrings.
"""

from __future__ import annotations

from pathlib import Path

from ament_flake8.main import main_with_errors
import pytest

__all__: list[str] = []

ROOT = Path(__file__).resolve().parents[1]
CHECKED = ('neuroarm_ros', 'test', 'launch', 'setup.py')


@pytest.mark.slow
@pytest.mark.flake8
@pytest.mark.linter
def test_flake8(monkeypatch: pytest.MonkeyPatch) -> None:
    """No flake8 error with the configuration in setup.cfg."""
    # ament_flake8 honours AMENT_IGNORE below the working directory: run from the repo root.
    monkeypatch.chdir(ROOT)
    paths = [str(ROOT / p) for p in CHECKED if (ROOT / p).exists()]
    rc, errors = main_with_errors(argv=['--config', str(ROOT / 'setup.cfg'), *paths])
    assert rc == 0, f'Found {len(errors)} code style errors / warnings:\n' + '\n'.join(errors)
