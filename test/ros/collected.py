"""The messages of a topic as they come, for the rostest nodes: a subscriber that keeps every message, and waits for
one that a test accepts."""
import threading
import time

import rospy


class Collected(object):
    """The messages of a topic as they come."""

    def __init__(self, topic, kind):
        self.lock = threading.Lock()
        self.messages = []
        self.sub = rospy.Subscriber(topic, kind, self.take, queue_size=100)

    def take(self, msg):
        with self.lock:
            self.messages.append(msg)

    def count(self):
        with self.lock:
            return len(self.messages)

    def wait_beyond(self, start, timeout):
        """The first message after the first start ones, or None after timeout."""
        return self.wait_for(start, lambda m: True, timeout)

    def wait_for(self, start, accept, timeout, newest=False):
        """The first (newest: the last) message after the first start ones that accept takes, or None after timeout;
        the messages are looked at once more when the timeout has passed."""
        deadline = time.time() + timeout
        while True:
            with self.lock:
                seen = self.messages[start:]
            for m in reversed(seen) if newest else seen:
                if accept(m):
                    return m
            if time.time() >= deadline:
                return None
            time.sleep(0.02)
