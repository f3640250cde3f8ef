"""Clip selection for --quick."""

import pytest

from singingbot.benchmarking.selection import spread_indices
from singingbot.errors import ConfigError


def test_one_clip_per_style_languages_rotating():
    idx = spread_indices(4, 5, 4)
    assert idx == [0, 6, 12, 18]
    assert [i % 5 for i in idx] == [0, 1, 2, 3]  # languages
    assert [(i // 5) % 4 for i in idx] == [0, 1, 2, 3]  # styles


def test_second_round_and_limit():
    idx = spread_indices(8, 5, 4)
    assert idx == [0, 6, 12, 18, 21, 27, 33, 39]
    assert sorted((i // 5) % 4 for i in idx) == [0, 0, 1, 1, 2, 2, 3, 3]
    with pytest.raises(ConfigError, match="--n-clips 50: a 40-clip corpus spreads to at most"):
        spread_indices(50, 5, 4)
