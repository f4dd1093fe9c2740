#!/usr/bin/env python3
"""Runs a command with its standard error on a pseudo-terminal, as a person
at a terminal would see it, and writes the bytes it drew there to a file.

  on_terminal.py DRAWN_FILE COLUMNS COMMAND ARGS...

Standard output goes where this script's goes. Exits with the command's status.
"""
import fcntl
import os
import pty
import select
import struct
import subprocess
import sys
import termios


def main():
    drawn_path, columns, command = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
    master, slave = pty.openpty()
    fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 24, columns, 0, 0))
    process = subprocess.Popen(command, stdin=subprocess.DEVNULL, stderr=slave)
    os.close(slave)
    drawn = bytearray()
    while True:
        ready, _, _ = select.select([master], [], [], 0.2)
        if ready:
            try:
                chunk = os.read(master, 65536)
            except OSError:  # the command closed the terminal
                chunk = b""
            if not chunk:
                break
            drawn += chunk
        elif process.poll() is not None:
            break
    status = process.wait()
    with open(drawn_path, "wb") as f:
        f.write(bytes(drawn))
    sys.exit(status)


if __name__ == "__main__":
    main()
