#!/usr/bin/env python3
"""Drives the QEMU lockstep image (ftskill-netduinoplus2-lockstep.elf) over its link, as a host would.

QEMU runs the image with USART1 (the console) on stdio and USART2 (the link) on a unix socket this
script connects to; -icount shift=0. The session (drivers/lockstep/lockstep.hpp is the protocol):
  K          a whole cell record (CellParameters defaults, firmware/app/cell_config.hpp, by hand)
  2000 ticks at 1 ms, each after one zero gauge sample (6 channels): the first half as long G
             samples and @ ticks, the second half as short g samples and + ticks (answered @)
  2 ticks    each after one ROBOT_HEARTBEAT (0x1A1) frame
  Q, a tick 1 us back, a second K: each refused (E01, E03, E06)
  X
Checks: the SLCAN opening (C, S6, O) comes first; every tick is answered, in order, with its own
time; no E line during the ticks; FT_HEARTBEAT (0x701) every 100 ms and FT_WRENCH_FORCE /
FT_WRENCH_TORQUE (0x281 / 0x291) every 10 ms of tick time; the refusals; X answered; QEMU exits 0;
the console report shows about 2000 F/T samples, one tare, no fault, the two robot frames
received and the lockstep summary (3 errors).

  lockstep_smoke.py --qemu qemu-system-arm --elf IMAGE [--ticks 2000] [--work DIR]
Standard library only. Exit status 0 on success, 1 with a message on the first failed check.
"""
import argparse
import os
import re
import socket
import struct
import subprocess
import sys
import tempfile
import threading
import time

FT_HEARTBEAT = 0x701
FT_WRENCH_FORCE = 0x281
FT_WRENCH_TORQUE = 0x291
ROBOT_HEARTBEAT = 0x1A1


class Failure(Exception):
    pass


def cell_record():
    """The K payload for CellParameters{}: "08" + 8 words of 8 hex digits (floats as IEEE-754 bits)."""
    def f(x):
        return struct.unpack("<I", struct.pack("<f", x))[0]
    words = [f(0.0), f(0.05), 300, 300, 400, f(0.0), f(0.0), 1]
    return "%02X" % len(words) + "".join("%08X" % w for w in words)


def sample_line(seq, channels=6):
    return "G%08X%04X%X" % (seq, 0, channels) + "%08X" % 0 * channels


# The short sample of six zero counts (its sequence: the previous sample's + 1) and the short tick
# (1000 us after the previous one).
SHORT_ZERO_SAMPLE = "g" + "0" * 24
NEXT_TICK = "+"


class Link:
    def __init__(self, path, timeout_s):
        deadline = time.monotonic() + timeout_s
        while True:
            try:
                self.sock = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
                self.sock.connect(path)
                break
            except OSError:
                self.sock.close()
                if time.monotonic() > deadline:
                    raise Failure("cannot connect to the link socket " + path)
                time.sleep(0.05)
        self.buf = b""

    def send(self, text):
        self.sock.sendall(text.encode("ascii"))

    def line(self, timeout_s):
        """The next line the board wrote, without its '\\r'."""
        self.sock.settimeout(timeout_s)
        while b"\r" not in self.buf:
            try:
                chunk = self.sock.recv(4096)
            except socket.timeout:
                raise Failure("no answer from the board within %.0f s (so far: %r)" % (timeout_s, self.buf[-80:]))
            if not chunk:
                raise Failure("the board closed the link (so far: %r)" % self.buf[-80:])
            self.buf += chunk
        line, self.buf = self.buf.split(b"\r", 1)
        return line.decode("ascii", "replace")


def check_period(name, times, period_us, latest_start_us, last_us):
    """One frame every period_us of tick time, the first by latest_start_us, none missing to last_us."""
    if len(times) < 2:
        raise Failure("%s: %d frames, want one every %d us" % (name, len(times), period_us))
    if times[0] > latest_start_us:
        raise Failure("%s: first frame at %d us, want by %d us" % (name, times[0], latest_start_us))
    gaps = sorted({b - a for a, b in zip(times, times[1:])})
    if gaps != [period_us]:
        raise Failure("%s: gaps %s us between frames, want only %d" % (name, gaps[:8], period_us))
    if last_us - times[-1] >= period_us:
        raise Failure("%s: last frame at %d us, the session ran to %d us" % (name, times[-1], last_us))


def run(args, work):
    sock_path = os.path.join(work, "link.sock")
    if os.path.exists(sock_path):
        os.remove(sock_path)
    cmd = [args.qemu, "-M", "netduinoplus2", "-nographic", "-monitor", "none", "-serial", "stdio",
           "-chardev", "socket,id=link,path=%s,server=on,wait=on" % sock_path, "-serial", "chardev:link",
           "-icount", "shift=0", "-semihosting-config", "enable=on,target=native", "-kernel", args.elf]
    qemu = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    console = []
    reader = threading.Thread(target=lambda: console.append(qemu.stdout.read()), daemon=True)
    reader.start()
    errors = []
    err_reader = threading.Thread(target=lambda: errors.append(qemu.stderr.read()), daemon=True)
    err_reader.start()

    def console_text():
        reader.join(timeout=5)
        return console[0].decode("ascii", "replace") if console else ""

    try:
        link = Link(sock_path, 20)
        started = time.monotonic()
        opening = [link.line(20) for _ in range(3)]
        if opening != ["C", "S6", "O"]:
            raise Failure("the board did not open its SLCAN channel first: %r" % opening)
        link.send("K" + cell_record() + "\r")

        frames = {}          # id -> [tick time]
        robot_ticks = 2
        t_us = 0
        half_at = started
        for k in range(1, args.ticks + robot_ticks + 1):
            t_us = k * 1000
            if k == args.ticks // 2 + 1:
                half_at = time.monotonic()
            short = args.ticks // 2 < k <= args.ticks
            if short:
                out = SHORT_ZERO_SAMPLE + "\r"
            elif k <= args.ticks:
                out = sample_line(k - 1) + "\r"
            else:
                out = "t%03X2%02X%02X\r" % (ROBOT_HEARTBEAT, 1, k & 0xFF)  # ready, alive counter
            link.send(out + (NEXT_TICK if short else "@%016X" % t_us) + "\r")
            while True:
                line = link.line(20)
                if line.startswith("@"):
                    if line != "@%016X" % t_us:
                        raise Failure("tick %d (t=%d us) answered with %r" % (k, t_us, line))
                    break
                if line.startswith("E"):
                    raise Failure("the board refused a line at tick %d: %r" % (k, line))
                m = re.fullmatch(r"t([0-9A-F]{3})([0-8])([0-9A-F]*)", line)
                if not m or len(m.group(3)) != 2 * int(m.group(2)):
                    raise Failure("unexpected line from the board at tick %d: %r" % (k, line))
                frames.setdefault(int(m.group(1), 16), []).append(t_us)
        elapsed = time.monotonic() - started
        short_s = time.monotonic() - half_at
        long_s = half_at - started
        # Refused lines are answered at once with E and the session goes on.
        for bad, code in (("Q", "E01"), ("@%016X" % (t_us - 1), "E03"), ("K" + cell_record(), "E06")):
            link.send(bad + "\r")
            answer = link.line(20)
            if answer != code:
                raise Failure("%r answered with %r, want %r" % (bad, answer, code))
        link.send("X\r")
        if link.line(20) != "X":
            raise Failure("X not answered with X")
        rc = qemu.wait(timeout=20)
        text = console_text()
        if rc != 0:
            raise Failure("QEMU exit status %d (want 0)" % rc)
    except Failure:
        qemu.kill()
        qemu.wait()
        sys.stdout.write(console_text())
        sys.stdout.write((errors[0] if errors else b"").decode("ascii", "replace"))
        raise
    sys.stdout.write(text)

    last = args.ticks * 1000
    # The heartbeat runs from the first tick; the wrench telemetry once the boot tare has averaged
    # its samples (a few hundred milliseconds).
    check_period("FT_HEARTBEAT", [t for t in frames.get(FT_HEARTBEAT, []) if t <= last], 100000, 100000, last)
    check_period("FT_WRENCH_FORCE", [t for t in frames.get(FT_WRENCH_FORCE, []) if t <= last], 10000, 500000, last)
    check_period("FT_WRENCH_TORQUE", [t for t in frames.get(FT_WRENCH_TORQUE, []) if t <= last], 10000, 500000, last)

    m = re.search(r"ft samples=(\d+) valid=(\d+) faulted=(\d+) tares=(\d+)", text)
    if not m:
        raise Failure("no ft counters in the console report")
    samples, faulted, tares = int(m.group(1)), int(m.group(3)), int(m.group(4))
    if abs(samples - args.ticks) > 5 or faulted != 0 or tares != 1:
        raise Failure("ft samples=%d faulted=%d tares=%d, want about %d, 0, 1" % (samples, faulted, tares, args.ticks))
    m = re.search(r"link tx=(\d+) rx=(\d+)", text)
    if not m or int(m.group(2)) != robot_ticks:
        raise Failure("the board did not receive the %d robot heartbeats: %s" % (robot_ticks, m.group(0) if m else "no link line"))
    if "skill mode=idle zone=none fault=none " not in text:
        raise Failure("the controller is not idle and fault-free")
    want = "lockstep complete ticks=%d samples=%d frame_lines=%d errors=3" % (args.ticks + robot_ticks, args.ticks, robot_ticks)
    if want not in text:
        raise Failure("no summary line %r on the console" % want)
    if not re.search(r"stack used=\d+ of \d+", text):
        raise Failure("no stack high-water mark")
    counts = ", ".join("0x%03X: %d from %d us" % (i, len(v), v[0]) for i, v in sorted(frames.items()))
    half = args.ticks // 2
    print("lockstep session: %d ticks in %.1f s (%.0f ticks/s; long G/@ %.0f ticks/s, short g/+ %.0f ticks/s); "
          "frames by id: %s" % (args.ticks + robot_ticks, elapsed, (args.ticks + robot_ticks) / elapsed,
                                half / long_s if long_s > 0 else 0, (args.ticks - half) / short_s if short_s > 0 else 0,
                                counts))


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--qemu", default="qemu-system-arm")
    p.add_argument("--elf", required=True)
    p.add_argument("--ticks", type=int, default=2000)
    p.add_argument("--work", help="directory for the link socket (default: a temporary one)")
    args = p.parse_args()
    try:
        if args.work:
            os.makedirs(args.work, exist_ok=True)
            run(args, args.work)
        else:
            with tempfile.TemporaryDirectory(prefix="ftskill-lockstep-") as work:
                run(args, work)
    except Failure as e:
        print("FAIL: %s" % e)
        return 1
    print("PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main())
