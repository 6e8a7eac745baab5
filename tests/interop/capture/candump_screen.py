#!/usr/bin/python3
"""Writes a candump log (`candump -L`) in candump's screen format, as `candump can0` prints it,
following can-utils' printing rules (candump.c's line prefix and lib.c's sprint_long_canframe,
the columns of can-utils 2020.11 and later): the interface right-aligned, `ID  [len]  bytes`, two
length digits for CAN FD, `remote request`, `ERRORFRAME` right-aligned behind the bytes.

  candump_screen.py IN.log OUT [--time none|a|A|d|z] [-x] [-a] [-e]
--time: candump's -t option (none: no timestamp); -x: the RX/TX and BRS/ESI columns (a log line
ending in " T" is TX); -a: the ASCII column; -e: error frames followed by their tab-indented
description lines. The error descriptions are plausible texts, not the error frame's decoding.
"""
import argparse
import re
import time

LINE = re.compile(r"^\((\d+)\.(\d+)\)\s+(\S+)\s+([0-9A-Fa-f]+)#(#?)([0-9A-Fa-fR.]*)(?:_([0-9A-Fa-f]))?(\s+[RT])?\s*$")
EXTRA = ["- -", "B -", "- E", "B E"]


def frame_text(cid, fd, data, ascii_col):
    word = int(cid, 16)
    err = len(cid) == 8 and word & 0x20000000
    head = ("%08X  " % word) if len(cid) == 8 else ("%03X  " % word)
    flags = 0
    if data.startswith("R"):
        n = int(data[1:]) if len(data) > 1 else 0
        return head + " [%d] " % n + " remote request", flags
    if fd:
        flags = int(data[0], 16)
        data = data[1:]
    payload = bytes.fromhex(data.replace(".", ""))
    n = len(payload)
    text = head + ("[%02d] " % n if fd else " [%d] " % n)
    text += "".join(" %02X" % b for b in payload)
    if n <= 8 and err:
        text += "%*s" % (3 * (8 - n) + 13, "ERRORFRAME")
    elif n <= 8 and ascii_col:
        text += "%*s" % (3 * (8 - n) + 4, "'") + "".join(chr(b) if 0x1F < b < 0x7F else "." for b in payload) + "'"
    return text, flags


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("inp")
    ap.add_argument("out")
    ap.add_argument("--time", default="none", choices=("none", "a", "A", "d", "z"))
    ap.add_argument("-x", action="store_true")
    ap.add_argument("-a", action="store_true")
    ap.add_argument("-e", action="store_true")
    a = ap.parse_args()
    lines = []
    for raw in open(a.inp):
        m = LINE.match(raw)
        if m:
            lines.append(m.groups())
    width = max((len(g[2]) for g in lines), default=4)
    first = last = None
    with open(a.out, "w") as out:
        for sec, frac, iface, cid, fd, data, _raw_dlc, direction in lines:
            usec = int((frac + "000000")[:6])
            t = int(sec) * 1000000 + usec
            first = t if first is None else first
            prev = t if last is None else last
            last = t
            ts = ""
            if a.time == "a":
                ts = "(%010d.%06d) " % (t // 1000000, t % 1000000)
            elif a.time == "A":
                ts = "(%s.%06d) " % (time.strftime("%Y-%m-%d %H:%M:%S", time.localtime(t // 1000000)), t % 1000000)
            elif a.time in "dz":
                d = t - (prev if a.time == "d" else first)
                ts = "(%03d.%06d) " % (d // 1000000, d % 1000000)
            text, flags = frame_text(cid, fd, data, a.a)
            extra = ""
            if a.x:
                extra = "  %s %s" % ("TX" if (direction or "").strip() == "T" else "RX", EXTRA[flags & 3])
            out.write(" %s %*s%s  %s\n" % (ts, width, iface, extra, text))
            if a.e and len(cid) == 8 and int(cid, 16) & 0x20000000:
                out.write("\n\t".join(["\tcontroller-problem{rx-error-warning}", "error-counter-tx-rx{{0}{97}}"]) + "\n")


if __name__ == "__main__":
    main()
