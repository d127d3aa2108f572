"""Processes of ROS, started and stopped by their ids: a free port and a master of one's own, a
launch on it and everything it started, and what each process costs.  The tests, the benches and
the scripts use these; no rospy here (a process that joins the graph does that itself).

    python -m dron_path.ros.launching     # prints a free loopback port (make mission's master)
"""

import os
import signal
import socket
import subprocess
import tempfile
import time
from contextlib import contextmanager
from pathlib import Path

TICKS = os.sysconf("SC_CLK_TCK")
# A port handed to a master is claimed here (a file named by it, holding the claimer's pid) until the
# master is gone, so that two runs on one host, even of two Dask workers, never take the same port
# in the moment between the kernel's choice and the master's bind.
PORT_CLAIMS = Path(tempfile.gettempdir()) / "dron_path-ports"


def free_port():
    """A TCP port free on loopback now (the kernel's choice): a master of one's own goes there."""
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def _alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


@contextmanager
def claimed_port(attempts=200):
    """A free loopback port claimed for this process on this host until leaving (PORT_CLAIMS); a
    claim whose process is gone (a worker killed) is taken over.  Yields the port."""
    PORT_CLAIMS.mkdir(exist_ok=True)
    for _ in range(attempts):
        port = free_port()
        claim = PORT_CLAIMS / str(port)
        try:
            descriptor = os.open(claim, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
        except FileExistsError:
            try:
                owner = int(claim.read_text().split()[0])
            except (OSError, ValueError, IndexError):
                continue  # being written: taken
            if not _alive(owner):
                claim.unlink(missing_ok=True)  # the next attempt may take it
            continue
        with os.fdopen(descriptor, "w") as stream:
            stream.write(f"{os.getpid()}\n")
        try:
            yield port
        finally:
            claim.unlink(missing_ok=True)
        return
    raise RuntimeError(f"no free port could be claimed in {attempts} tries ({PORT_CLAIMS})")


def port_open(port, host="127.0.0.1"):
    """Whether something listens on ``host:port`` (a master that is up)."""
    with socket.socket() as probe:
        return probe.connect_ex((host, port)) == 0


def wait_for_port(port, timeout, host="127.0.0.1"):
    """Wait until ``port`` listens; False when ``timeout`` [s] passed first."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if port_open(port, host):
            return True
        time.sleep(0.05)
    return False


def master_env(port, env=None):
    """``env`` (default os.environ) pointing ROS at a master on loopback ``port``, every node bound to loopback."""
    return dict(os.environ if env is None else env, ROS_MASTER_URI=f"http://127.0.0.1:{port}", ROS_IP="127.0.0.1")


@contextmanager
def own_master(timeout=20.0):
    """A rosmaster of its own on a free loopback port, stopped (by its pid) on leaving; yields its port."""
    port = free_port()
    master = subprocess.Popen(["rosmaster", "--core", "-p", str(port)], env=master_env(port),
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        if not wait_for_port(port, timeout):
            raise RuntimeError(f"rosmaster did not listen on port {port} within {timeout:g} s")
        yield port
    finally:
        master.terminate()
        try:
            master.wait(10)
        except subprocess.TimeoutExpired:
            master.kill()
            master.wait()


def process_tree(pid):
    """``pid`` and every process below it."""
    tree, todo = [], [pid]
    while todo:
        current = todo.pop()
        tree.append(current)
        for children in Path(f"/proc/{current}/task").glob("*/children"):
            try:
                todo += [int(child) for child in children.read_text().split()]
            except OSError:
                pass
    return tree


def cpu_seconds(pid):
    """User + system CPU seconds of ``pid`` so far (None once it is gone)."""
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except OSError:
        return None
    return (int(fields[11]) + int(fields[12])) / TICKS  # utime, stime (fields 14 and 15)


def process_name(pid):
    """A ROS node's name (its __name:= argument), or the program's."""
    try:
        argv = Path(f"/proc/{pid}/cmdline").read_bytes().decode(errors="replace").split("\0")
    except OSError:
        return None
    for argument in argv:
        if argument.startswith("__name:="):
            return argument[len("__name:="):]
    for program in ("rosmaster", "roslaunch"):
        if any(Path(argument).name == program for argument in argv[:2]):
            return program
    return Path(argv[0]).name if argv and argv[0] else None


def start_launch(port, arguments, log):
    """roslaunch dron_path mission.launch ``arguments`` on its own master at ``port`` (loopback), its
    output copied to ``log``; this process's ROS environment points at that master too.
    Returns (launch, the copier); stop them with ``stop_launch``."""
    env = master_env(port)
    launch = subprocess.Popen(["roslaunch", "-p", str(port), "dron_path", "mission.launch", *arguments], env=env,
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, start_new_session=True)
    os.environ["ROS_MASTER_URI"], os.environ["ROS_IP"] = env["ROS_MASTER_URI"], env["ROS_IP"]
    return launch, subprocess.Popen(["tee", str(log)], stdin=launch.stdout, stdout=subprocess.DEVNULL)


def stop_process_group(process, grace=30.0):
    """Ctrl-C ``process``'s process group if it still runs (SIGKILL to the group after ``grace``
    [s]), then SIGKILL whatever it started that outlived it (a master left behind by a launch that
    died starting).  ``process`` must have been started with ``start_new_session``."""
    started = process_tree(process.pid)[1:]
    if process.poll() is None:
        try:
            os.killpg(process.pid, signal.SIGINT)
            process.wait(grace)
        except subprocess.TimeoutExpired:
            os.killpg(process.pid, signal.SIGKILL)
            process.wait()
        except ProcessLookupError:
            pass
    for pid in started:
        try:
            os.kill(pid, signal.SIGKILL)
        except ProcessLookupError:
            pass


def stop_launch(launch, copier):
    """``stop_process_group`` the launch, then its copier."""
    stop_process_group(launch)
    copier.wait(10)


if __name__ == "__main__":
    print(free_port())
