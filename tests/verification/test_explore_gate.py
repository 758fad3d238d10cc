"""The explorer's admission of page loads (porolube.explore.server.Gate), without a server.

At most ``max_building`` pages are built at once and ``max_waiting`` more wait for a slot;
beyond that, or past ``max_sessions`` tabs, a page load is shed at once; a page load whose
client left while it waited is dropped before anything is built; a waiting one that gets
no slot within ``max_wait_s`` is shed.  (The real server under load:
test_explore_load.py, in the full suite.)
"""
from __future__ import annotations

import asyncio

from porolube.explore.server import Gate


def test_build_wait_and_shed():
    async def scenario():
        gate = Gate(max_building=2, max_waiting=1, max_sessions=10, max_wait_s=5.0)
        assert await gate.enter(lambda: False) and await gate.enter(lambda: False)  # two build
        waiting = asyncio.ensure_future(gate.enter(lambda: False))  # one waits for a slot
        await asyncio.sleep(0)
        assert gate.waiting == 1
        assert not await gate.enter(lambda: False) and gate.shed == 1  # no room to wait: shed at once
        gate.built(kept=True)  # a page is built: its slot goes to the waiting one
        assert await waiting and gate.building == 2 and gate.live == 1
        gate.built(kept=False)
        gate.built(kept=True)
        assert (gate.building, gate.live, gate.waiting) == (0, 2, 0)
        gate.ended()
        assert gate.live == 1
    asyncio.run(scenario())


def test_a_client_that_left_while_waiting_is_dropped_and_the_tab_cap_holds():
    async def scenario():
        gate = Gate(max_building=1, max_waiting=4, max_sessions=3, max_wait_s=5.0)
        assert await gate.enter(lambda: False)
        left = {"now": False}
        waiting = asyncio.ensure_future(gate.enter(lambda: left["now"]))
        await asyncio.sleep(0)
        left["now"] = True
        gate.built(kept=True)
        assert not await waiting and gate.dropped == 1 and gate.building == 0  # nothing built for it
        assert await gate.enter(lambda: False)
        gate.built(kept=True)
        assert gate.live == 2
        assert await gate.enter(lambda: False)  # the third tab
        assert not await gate.enter(lambda: False) and gate.shed == 1  # a fourth: over the cap
    asyncio.run(scenario())


def test_a_wait_past_the_limit_is_shed():
    async def scenario():
        gate = Gate(max_building=1, max_waiting=2, max_sessions=10, max_wait_s=0.05)
        assert await gate.enter(lambda: False)
        assert not await gate.enter(lambda: False) and gate.shed == 1 and gate.waiting == 0
    asyncio.run(scenario())
