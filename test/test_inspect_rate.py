# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""Unit tests of the rate statistics behind ``neuroarm inspect hz`` (no ROS)."""

from __future__ import annotations

import numpy as np
import pytest

from neuroarm_ros.inspect.rate import format_rate_stats, RateStatistics

__all__: list[str] = []


def _feed(stats: RateStatistics, times_s) -> None:
    for t in times_s:
        stats.add(int(round(t * 1e9)))


def test_constant_rate_has_no_spread():
    """Exactly 20 ms periods: 50 Hz, no deviation."""
    stats = RateStatistics()
    _feed(stats, [1.0 + 0.02 * k for k in range(51)])
    result = stats.stats()
    assert result.rate_hz == pytest.approx(50.0, rel=1e-9)
    assert result.mean_s == pytest.approx(0.02, rel=1e-9)
    assert result.min_s == pytest.approx(0.02, rel=1e-9)
    assert result.max_s == pytest.approx(0.02, rel=1e-9)
    assert result.std_s == pytest.approx(0.0, abs=1e-12)
    assert result.jitter_s == pytest.approx(0.0, abs=1e-12)
    assert result.window == 50
    assert result.messages == 51


def test_statistics_equal_numpy_on_jittered_periods():
    """Every statistic equals numpy on the same periods."""
    rng = np.random.default_rng(4)
    periods = 0.005 + rng.normal(0.0, 0.0004, size=400)
    times = np.concatenate([[10.0], 10.0 + np.cumsum(periods)])
    stats = RateStatistics()
    _feed(stats, times)
    result = stats.stats()
    p = np.diff(np.round(times * 1e9)) * 1e-9
    assert result.mean_s == pytest.approx(p.mean(), rel=1e-12)
    assert result.rate_hz == pytest.approx(1.0 / p.mean(), rel=1e-12)
    assert result.std_s == pytest.approx(p.std(ddof=0), rel=1e-9)
    assert result.min_s == pytest.approx(p.min(), rel=1e-12)
    assert result.max_s == pytest.approx(p.max(), rel=1e-12)
    assert result.jitter_s == pytest.approx(np.abs(p - p.mean()).max(), rel=1e-9)
    assert 180.0 < result.rate_hz < 220.0


def test_window_keeps_only_the_latest_periods():
    """Only the last N periods count."""
    stats = RateStatistics(window=5)
    times = [0.01 * k for k in range(11)]                 # ten periods of 10 ms
    times += [times[-1] + 0.02 * k for k in range(1, 6)]  # then five of 20 ms
    _feed(stats, times)
    result = stats.stats()
    assert result.window == 5
    assert result.mean_s == pytest.approx(0.02, rel=1e-9)
    assert result.messages == 16


def test_fewer_than_two_messages_give_no_statistics():
    """No period yet: no statistics."""
    stats = RateStatistics()
    assert stats.stats() is None
    stats.add(1_000_000_000)
    assert stats.stats() is None
    assert stats.messages == 1


def test_time_going_back_restarts_the_window():
    """A clock jump back restarts the statistics."""
    stats = RateStatistics()
    _feed(stats, [5.0, 5.1, 5.2])
    stats.add(1_000_000_000)  # clock jumped back to 1 s
    assert stats.resets == 1
    assert stats.messages == 1
    assert stats.stats() is None
    stats.add(1_500_000_000)
    assert stats.stats().mean_s == pytest.approx(0.5)


@pytest.mark.parametrize('window', [0, -3, 1.5, True, '10'])
def test_bad_window_is_refused(window):
    """A window that is no positive integer is refused."""
    with pytest.raises(ValueError, match='window must be a positive integer'):
        RateStatistics(window=window)


def test_format_matches_ros2_topic_hz_layout():
    """The text has ros2 topic hz's two-line layout."""
    stats = RateStatistics()
    _feed(stats, [0.0, 0.019, 0.040, 0.060])
    text = format_rate_stats(stats.stats())
    first, second = text.split('\n')
    assert first == 'average rate: 50.000'
    assert second.startswith('\tmin: 0.019s max: 0.021s std dev: ')
    assert second.endswith('window: 3')
    assert 'jitter: 0.00100s' in second
