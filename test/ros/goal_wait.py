"""Waiting for an action's result, for the rostest nodes.

actionlib's Python SimpleActionClient drops every transition of a goal that arrives before its send_goal has stored the
goal's handle (it logs "Got a transition callback on a goal handle that we're not tracking"). A goal that the node
answers at once, a refusal or a trajectory of one waypoint, can be answered within that window: the goal is done, and
wait_for_result waits to its timeout. The goal handle's own state machine takes every message; wait_done waits on it.
"""
import time

from actionlib.action_client import CommState

POLL = 0.005  # [s]


def wait_done(client, timeout):
    """Whether the goal that client (a SimpleActionClient) sent last is done within timeout [s]. Its get_state and
    get_result then answer for that goal."""
    deadline = time.time() + timeout
    while True:
        handle = client.gh
        if handle is not None and handle.get_comm_state() == CommState.DONE:
            return True
        if time.time() >= deadline:
            return False
        time.sleep(POLL)
