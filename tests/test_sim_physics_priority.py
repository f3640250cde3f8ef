"""The real-time sim's physics process steps the live run under SCHED_FIFO (where permitted) and no longer after."""

import os
import threading

import pytest

from singingbot.robots.sim_physics import _live_priority
from singingbot.sim.head_config import SimHeadConfig


def test_the_default_is_below_performs_sender():
    from singingbot.perform.scheduler import SENDER_PRIORITY

    assert SimHeadConfig().physics_realtime_priority == 5 < SENDER_PRIORITY


def test_none_leaves_the_policy_alone():
    before = os.sched_getscheduler(0)
    with _live_priority(None):
        assert os.sched_getscheduler(0) == before
    assert os.sched_getscheduler(0) == before


@pytest.mark.skipif(not hasattr(os, "sched_setscheduler"), reason="no sched_setscheduler on this platform")
def test_the_live_loop_runs_under_sched_fifo_and_the_policy_is_restored():
    seen = {}

    def thread() -> None:  # a thread of its own, so the test process keeps its policy whatever happens
        before = os.sched_getscheduler(0)
        try:
            os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(5))
            os.sched_setscheduler(0, before, os.sched_param(0))
        except PermissionError:
            seen["skip"] = True
            return
        with _live_priority(5):
            seen["inside"] = (os.sched_getscheduler(0), os.sched_getparam(0).sched_priority)
        seen["after"] = os.sched_getscheduler(0)
        seen["before"] = before

    t = threading.Thread(target=thread)
    t.start()
    t.join()
    if seen.get("skip"):
        pytest.skip("SCHED_FIFO not permitted here")
    assert seen["inside"] == (os.SCHED_FIFO, 5)
    assert seen["after"] == seen["before"] == os.SCHED_OTHER
