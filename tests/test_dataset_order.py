"""The order a chunk's commands are held in: a nearest-neighbour chain; the pairs file maps rows back."""

import functools

import numpy as np
import pytest

from singingbot.dataset import build_dataset, load_pairs, save_pairs
from singingbot.dataset.collect import chunk_commands
from singingbot.dataset.fake import FakeRig
from singingbot.dataset.order import chain_order, ramp_lengths, ramp_seconds, visiting_order
from singingbot.dataset.pairs import PairedData
from singingbot.errors import ConfigError, TrackFormatError
from singingbot.motor_layout import default_layout

FAKE = functools.partial(FakeRig)


def test_ramp_seconds_are_range_over_rated_speed():
    ramp = ramp_seconds()
    names = default_layout().motor_names
    assert ramp.shape == (32,)
    assert ramp[names.index("neck_yaw")] == pytest.approx(120 / 240)  # 120 degrees at 240 degrees/s
    assert ramp[names.index("jaw_open")] == pytest.approx(90 / 400)
    assert ramp[names.index("brow_inner_up_l")] == pytest.approx(60 / 600)


def test_chain_on_a_line_visits_in_sorted_order():
    # one motor moves, from a start at 0: the nearest unvisited point is always the next larger one
    xs = np.array([0.7, 0.1, 0.9, 0.4, 0.25])
    commands = np.zeros((5, 3))
    commands[:, 1] = xs
    order = chain_order(commands, np.zeros(3), np.array([1.0, 2.0, 1.0]))
    np.testing.assert_array_equal(order, np.argsort(xs))
    # the ramp into each command is |step| * 2 s: total 2 * 0.9
    assert ramp_lengths(commands[order], np.zeros(3), np.array([1.0, 2.0, 1.0])).sum() == pytest.approx(1.8)


def test_chain_weights_motors_by_their_ramp():
    # two candidates from the start: 0.3 away on a slow motor (ramp 1 s) or 0.5 away on a fast one (0.1 s)
    commands = np.array([[0.3, 0.0], [0.0, 0.5]])
    np.testing.assert_array_equal(chain_order(commands, np.zeros(2), np.array([1.0, 0.1])), [1, 0])
    np.testing.assert_array_equal(chain_order(commands, np.zeros(2), np.array([1.0, 1.0])), [0, 1])


def test_chain_ties_go_to_the_lower_index():
    commands = np.array([[0.5, 0.5], [0.2, 0.2], [0.5, 0.5], [0.2, 0.2]])
    np.testing.assert_array_equal(chain_order(commands, np.zeros(2), np.ones(2)), [1, 3, 0, 2])


def test_chain_of_a_chunk_is_a_deterministic_permutation_with_shorter_ramps():
    layout = default_layout()
    commands = chunk_commands(0, 0, 100)
    order = visiting_order(commands, "chain")
    assert order.dtype == np.int64
    np.testing.assert_array_equal(np.sort(order), np.arange(100))
    np.testing.assert_array_equal(order, visiting_order(chunk_commands(0, 0, 100), "chain"))
    assert not np.array_equal(order, visiting_order(chunk_commands(0, 1, 100), "chain"))
    ramp = ramp_seconds()
    generated = ramp_lengths(commands, layout.rest, ramp)
    chained = ramp_lengths(commands[order], layout.rest, ramp)
    # a random jump over the neck's range ramps ~0.2 s on average; the chain's nearest neighbour about half that
    assert 0.15 < generated.mean() < 0.3
    assert chained.mean() < 0.6 * generated.mean()
    np.testing.assert_array_equal(visiting_order(commands, "generated"), np.arange(100))


def test_visiting_order_names_the_choices():
    with pytest.raises(ValueError, match=r"^order 'nearest': expected one of chain, generated$"):
        visiting_order(np.zeros((2, 32)), "nearest")


def test_pairs_rows_map_back_to_the_generated_commands(tmp_path):
    data = build_dataset(45, tmp_path / "p.npz", FAKE, workers=1, seed=3, chunk_size=10, order="chain", quiet=True)
    generated = np.vstack([chunk_commands(3, i, min(10, 45 - 10 * i)) for i in range(5)])
    np.testing.assert_array_equal(np.sort(data.command_index), np.arange(45))
    np.testing.assert_array_equal(data.motors, generated[data.command_index])
    np.testing.assert_array_equal(data.motors[np.argsort(data.command_index)], generated)
    # each chunk keeps its own rows, in its chain's order
    for i in range(5):
        rows = data.command_index[10 * i : 10 * i + 10]
        want = 10 * i + visiting_order(chunk_commands(3, i, min(10, 45 - 10 * i)), "chain")
        np.testing.assert_array_equal(rows, want)
    assert not np.array_equal(data.command_index, np.arange(45))
    saved = load_pairs(tmp_path / "p.npz")
    np.testing.assert_array_equal(saved.command_index, data.command_index)
    np.testing.assert_array_equal(saved.motors, data.motors)
    kept = saved.only_detected()
    np.testing.assert_array_equal(kept.command_index, data.command_index[data.detected])
    np.testing.assert_array_equal(kept.motors, generated[kept.command_index])


def test_generated_order_stores_the_commands_as_drawn(tmp_path):
    data = build_dataset(25, tmp_path / "p.npz", FAKE, workers=1, seed=3, chunk_size=10, quiet=True)  # the default
    assert data.meta["plan"]["order"] == "generated"
    np.testing.assert_array_equal(data.command_index, np.arange(25))
    np.testing.assert_array_equal(
        data.motors, np.vstack([chunk_commands(3, i, min(10, 25 - 10 * i)) for i in range(3)])
    )
    chained = build_dataset(25, tmp_path / "c.npz", FAKE, workers=1, seed=3, chunk_size=10, order="chain", quiet=True)
    # the same pairs, in another order (the fake face depends on the command alone)
    back = np.argsort(chained.command_index)
    np.testing.assert_array_equal(chained.motors[back], data.motors)
    np.testing.assert_array_equal(chained.weights[back], data.weights)


def test_resume_with_another_order_is_refused(tmp_path):
    build_dataset(20, tmp_path / "p.npz", FAKE, workers=1, seed=1, chunk_size=10, order="chain", quiet=True)
    with pytest.raises(ConfigError, match=r"different plan \(order 'chain' -> 'generated'\)"):
        build_dataset(20, tmp_path / "p.npz", FAKE, workers=1, seed=1, chunk_size=10, resume=True, quiet=True)
    with pytest.raises(ConfigError, match=r"^dataset --order 'random': expected one of chain, generated$"):
        build_dataset(20, tmp_path / "q.npz", FAKE, workers=1, order="random", quiet=True)


def test_chunks_of_a_plan_without_an_order_were_held_as_drawn(tmp_path):
    import json

    build_dataset(20, tmp_path / "p.npz", FAKE, workers=1, seed=1, chunk_size=10, order="generated", quiet=True)
    plan_file = tmp_path / "p.chunks" / "plan.json"
    plan = json.loads(plan_file.read_text())
    del plan["order"]  # as written before the order was part of the plan
    plan_file.write_text(json.dumps(plan))
    again = build_dataset(20, tmp_path / "p.npz", FAKE, workers=1, seed=1, chunk_size=10, resume=True, quiet=True)
    assert again.meta["chunks_resumed"] == 2
    with pytest.raises(ConfigError, match=r"different plan \(order 'generated' -> 'chain'\)"):
        build_dataset(
            20, tmp_path / "p.npz", FAKE, workers=1, seed=1, chunk_size=10, order="chain", resume=True, quiet=True
        )


def test_pairs_file_without_or_with_a_bad_command_index(tmp_path):
    d = PairedData(np.zeros((2, 32)), np.zeros((2, 52)), np.zeros((2, 3)), [True, False], [1.0, 0.0])
    save_pairs(d, tmp_path / "old.npz")
    assert load_pairs(tmp_path / "old.npz").command_index is None
    with np.load(tmp_path / "old.npz") as z:
        arrays = dict(z)
    np.savez(tmp_path / "bad.npz", **arrays, command_index=np.array([0.0, 1.0]))
    with pytest.raises(
        TrackFormatError, match=r"array 'command_index' is float64 of shape \(2,\), expected int \(2,\)$"
    ):
        load_pairs(tmp_path / "bad.npz")
