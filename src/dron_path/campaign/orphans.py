"""``python -m dron_path.campaign.orphans <program> [arguments]``: run a program that stops when its
parent dies, whatever kills the parent.

A campaign's run is a process tree under a Dask worker; a worker killed with kill -9 runs no
clean-up, and its children would fly on, holding a master's port and the machine's cores.  Linux's
parent-death signal (prctl PR_SET_PDEATHSIG) sends the program SIGINT when its parent goes: to
roslaunch, Ctrl-C, which stops every node it started and its master.  It survives the exec.
"""

import ctypes
import os
import signal
import sys

PR_SET_PDEATHSIG = 1
PARENT = "DRON_PATH_PARENT_PID"  # the parent's pid, set by the caller: a parent already gone is seen


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if not argv:
        sys.exit("usage: python -m dron_path.campaign.orphans <program> [arguments]")
    parent = int(os.environ.pop(PARENT, "0") or 0)
    libc = ctypes.CDLL(None, use_errno=True)
    if libc.prctl(PR_SET_PDEATHSIG, int(signal.SIGINT), 0, 0, 0) != 0:
        sys.exit(f"orphans: prctl(PR_SET_PDEATHSIG) failed: {os.strerror(ctypes.get_errno())}")
    if parent and os.getppid() != parent:  # the parent died before the signal was armed
        sys.exit("orphans: the parent is gone")
    # an ignored signal stays ignored across exec, and the embedded cluster's worker ignores SIGINT
    # (dron_path.campaign.engine.IgnoreInterrupt): the program must hear its Ctrl-C and its parent's death
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    os.execvp(argv[0], argv)


if __name__ == "__main__":
    main()
