"""Prints a TCP port that is free on the loopback interface (for a private ROS master)."""
import socket

with socket.socket() as probe:
    probe.bind(("127.0.0.1", 0))
    print(probe.getsockname()[1])
