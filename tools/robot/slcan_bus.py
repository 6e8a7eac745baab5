#!/usr/bin/python3
"""slcan_bus: a virtual CAN bus with SLCAN adapters on ptys, for a board and a robot without hardware.

`ftskill run --can slcan:DEVICE` and python-can's slcan interface are both the host end of a Lawicel
SLCAN adapter: each needs an adapter, and two adapters on one bus is what a real cell with two
USB-CAN sticks looks like. This script is that, in one process: every --link PATH gets a pty
(PATH a symlink to its slave), served as a Lawicel adapter (Sn, O, C, t/T/r/R, V, N, F, Z0/Z1, as
drivers/slcan's SlcanAdapter answers them); a frame transmitted on one open port is received on
every other open port. No bit timing, arbitration or error frames: frames arrive in the order sent.

  slcan_bus.py --link /tmp/board --link /tmp/robot [--capture bus.log] [--duration S]
  ftskill run --clock realtime --can slcan:/tmp/board ... &
  ftskill_robot.py --interface slcan --channel /tmp/robot ...

Prints "slcan-bus link=PATH pty=SLAVE" per port, then "slcan-bus ready", and at the end one line of
counts. Runs until SIGTERM/SIGINT or --duration. --capture writes every frame as a candump log
line (interface slcan0), readable by `ftskill can decode` and `ftskill capture`.
Exit status: 0 after a normal end, 2 bad command line, 4 a pty or the capture cannot be made.
"""
import argparse
import os
import select
import signal
import sys
import time
import tty

BITRATE_CODES = "012345678"


class Port:
    def __init__(self, link):
        self.master, self.slave = os.openpty()
        tty.setraw(self.slave)
        os.set_blocking(self.master, False)
        self.slave_path = os.ttyname(self.slave)
        self.link = link
        if os.path.lexists(link):
            os.unlink(link)
        os.symlink(self.slave_path, link)
        self.open = False
        self.pending = b""
        self.out = b""
        self.commands = self.refused = self.frames_in = self.frames_out = 0

    def close(self):
        for fd in (self.master, self.slave):
            try:
                os.close(fd)
            except OSError:
                pass
        try:
            if os.path.islink(self.link) and os.readlink(self.link) == self.slave_path:
                os.unlink(self.link)
        except OSError:
            pass


def parse_frame(line):
    """(id, extended, remote, data) of a t/T/r/R line, or None when malformed."""
    kind = line[:1]
    n = 8 if kind in "TR" else 3
    try:
        ident = int(line[1:1 + n], 16)
        dlc = int(line[1 + n:2 + n])
    except ValueError:
        return None
    if len(line[1:1 + n]) != n or not 0 <= dlc <= 8 or ident >= (1 << (29 if n == 8 else 11)):
        return None
    data = b""
    if kind in "tT":
        hexdata = line[2 + n:2 + n + 2 * dlc]
        if len(hexdata) != 2 * dlc or len(line) not in (2 + n + 2 * dlc, 2 + n + 2 * dlc + 4):
            return None
        try:
            data = bytes.fromhex(hexdata)
        except ValueError:
            return None
    return ident, n == 8, kind in "rR", dlc, data


def frame_line(ident, extended, remote, dlc, data):
    kind = ("R" if extended else "r") if remote else ("T" if extended else "t")
    return ("%s%0*X%d%s\r" % (kind, 8 if extended else 3, ident, dlc, data.hex().upper())).encode()


class Bus:
    def __init__(self, links, capture=None):
        self.ports = [Port(link) for link in links]
        self.capture = capture
        self.t0 = time.time()
        self.frames = 0

    def command(self, port, line):
        port.commands += 1
        c = line[:1]
        if c in ("t", "T", "r", "R"):
            f = parse_frame(line) if port.open else None
            if f is None:
                port.refused += 1
                return b"\a"
            port.frames_in += 1
            self.deliver(port, f)
            return b"Z\r" if c in "TR" else b"z\r"
        if c == "S" and len(line) == 2 and line[1] in BITRATE_CODES:
            return b"\r" if not port.open else b"\a"
        if line == "O":
            if port.open:
                return b"\a"
            port.open = True
            return b"\r"
        if line == "C":
            port.open = False
            return b"\r"
        if line == "V":
            return b"V1013\r"
        if line == "N":
            return b"NFT01\r"
        if line == "F":
            return b"F00\r"
        if line in ("Z0", "Z1"):
            return b"\r"
        port.refused += 1
        return b"\a"

    def deliver(self, source, f):
        self.frames += 1
        if self.capture:
            ident, extended, remote, dlc, data = f
            text = ("%08X" if extended else "%03X") % ident + ("#R%d" % dlc if remote else "#" + data.hex().upper())
            self.capture.write("(%.6f) slcan0 %s\n" % (time.time(), text))
        line = frame_line(*f)
        for p in self.ports:
            if p is not source and p.open:
                p.out += line
                p.frames_out += 1

    def service(self, timeout):
        fds = [p.master for p in self.ports]
        writers = [p.master for p in self.ports if p.out]
        try:
            readable, writable, _ = select.select(fds, writers, [], timeout)
        except InterruptedError:
            return
        for p in self.ports:
            if p.master in readable:
                try:
                    chunk = os.read(p.master, 4096)
                except (BlockingIOError, OSError):
                    chunk = b""
                p.pending += chunk
                while True:
                    cut = [i for i in (p.pending.find(b"\r"), p.pending.find(b"\n")) if i >= 0]
                    if not cut:
                        break
                    i = min(cut)
                    line, p.pending = p.pending[:i].decode("ascii", "replace").strip(), p.pending[i + 1:]
                    if line:
                        p.out += self.command(p, line)
                if len(p.pending) > 64:  # a line longer than any SLCAN command: drop it
                    p.pending = b""
                    p.refused += 1
        for p in self.ports:
            if p.out:
                try:
                    n = os.write(p.master, p.out)
                    p.out = p.out[n:]
                except (BlockingIOError, OSError):
                    if len(p.out) > 1 << 20:  # nobody reads this port: do not grow without bound
                        p.out = b""


def main(argv=None):
    ap = argparse.ArgumentParser(prog="slcan_bus.py",
                                 description="A virtual CAN bus with one Lawicel SLCAN adapter per pty.")
    ap.add_argument("--link", action="append", required=True, metavar="PATH",
                    help="make a port: a pty whose slave PATH links to (repeat: at least two)")
    ap.add_argument("--capture", metavar="FILE", help="write every frame to FILE as a candump log")
    ap.add_argument("--duration", type=float, default=0.0, metavar="SECONDS",
                    help="seconds to run (default: until SIGTERM or SIGINT)")
    a = ap.parse_args(argv)
    if len(a.link) < 2:
        ap.error("argument --link: a bus needs at least two ports")
    if a.duration < 0:
        ap.error("argument --duration: must not be negative")
    stop = []
    signal.signal(signal.SIGTERM, lambda *_: stop.append(1))
    signal.signal(signal.SIGINT, lambda *_: stop.append(1))
    try:
        capture = open(a.capture, "w") if a.capture else None
        bus = Bus(a.link, capture)
    except OSError as e:
        print("slcan_bus.py: %s" % e, file=sys.stderr)
        return 4
    for p in bus.ports:
        print("slcan-bus link=%s pty=%s" % (p.link, p.slave_path))
    print("slcan-bus ready", flush=True)
    end = time.monotonic() + a.duration if a.duration > 0 else None
    try:
        while not stop and (end is None or time.monotonic() < end):
            bus.service(0.01)
    finally:
        if capture:
            capture.close()
        print("slcan-bus frames=%d %s" % (bus.frames, " ".join(
            "%s:commands=%d,refused=%d,in=%d,out=%d" % (os.path.basename(p.link), p.commands, p.refused,
                                                          p.frames_in, p.frames_out) for p in bus.ports)),
              flush=True)
        for p in bus.ports:
            p.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
