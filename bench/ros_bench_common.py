"""What the ROS benchmarks share: a master of their own on a free port, the planner launched on it, a wait for
something to come up."""
import contextlib
import os
import signal
import socket
import subprocess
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


def stop(process, timeout):
    """SIGINT to a roscore or roslaunch still running (they shut their children down on it), and wait for it."""
    if process is not None and process.poll() is None:
        process.send_signal(signal.SIGINT)
        process.wait(timeout=timeout)


def launch_planner(env, *launch_args):
    """`roslaunch mscr_planner planner.launch ARGS...` on the benchmark's master, its output discarded."""
    return subprocess.Popen(['roslaunch', 'mscr_planner', 'planner.launch'] + list(launch_args),
                            stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)


@contextlib.contextmanager
def own_master(name):
    """A ROS master of the benchmark's own on a free port (a roscore already running is left alone), this process a
    node `name` on it; yields the environment that points at it, and shuts the master down at the end."""
    import rosgraph
    import rospy
    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI='http://localhost:%d' % port, ROS_HOSTNAME='localhost')
    os.environ.update(env)
    core = subprocess.Popen(['roscore', '-p', str(port)], stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, env=env)
    try:
        wait_for('the ROS master', lambda: rosgraph.Master('/' + name).is_online(), 30)
        rospy.init_node(name, anonymous=True, disable_signals=True)
        yield env
    finally:
        stop(core, 30)
