"""What the ROS benchmarks share: a free port for a master of their own, and a wait for something to come up."""
import os
import socket
import sys
import time


def free_port():
    """A TCP port free on localhost now, for a master that leaves any roscore already running alone."""
    with socket.socket() as s:
        s.bind(('localhost', 0))
        return s.getsockname()[1]


def wait_for(what, predicate, seconds, poll=0.1):
    """Poll predicate until it is true (an exception counts as not yet), or exit naming what did not come up."""
    deadline = time.time() + seconds
    while time.time() < deadline:
        try:
            if predicate():
                return
        except Exception:  # the master or the node is not up yet
            pass
        time.sleep(poll)
    name = os.path.splitext(os.path.basename(sys.argv[0]))[0]
    sys.exit('%s: %s did not come up within %g s' % (name, what, seconds))
