#!/usr/bin/env python3
"""Writes a session file (ports/linux/sim/session.hpp) with only the long lockstep records, as
files were written before the short g sample and + tick existed: each g becomes the G it stands
for (sequence = the previous sample's + 1, status 0, 6 channels), each + the @ of the previous
tick's time + 1000 us. Every other line is copied.

  long_session.py IN OUT
Standard library only. Exit status 0, or 1 with a message for a g before any sample or a + before
any tick.
"""
import sys


def sextets(text):
    """A g line's 4-character count: 6 bits a character, '0' (0x30) .. 'o' (0x6F), two's complement."""
    v = 0
    for ch in text:
        d = ord(ch) - 0x30
        if not 0 <= d < 64:
            raise ValueError("character %r outside '0'..'o'" % ch)
        v = (v << 6) | d
    return v - (1 << 24) if v & 0x800000 else v


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 1
    last_seq = None
    last_tick = None
    out = []
    for n, line in enumerate(open(sys.argv[1]), 1):
        line = line.rstrip("\n")
        if line.startswith("G"):
            last_seq = int(line[1:9], 16)
        elif line.startswith("g"):
            if last_seq is None:
                print("%s:%d: a g before any G" % (sys.argv[1], n))
                return 1
            last_seq = (last_seq + 1) & 0xFFFFFFFF
            counts = [sextets(line[1 + 4 * c:5 + 4 * c]) for c in range(6)]
            line = "G%08X%04X6" % (last_seq, 0) + "".join("%08X" % (c & 0xFFFFFFFF) for c in counts)
        elif line.startswith("@"):
            last_tick = int(line[1:], 16)
        elif line == "+":
            if last_tick is None:
                print("%s:%d: a + before any @" % (sys.argv[1], n))
                return 1
            last_tick += 1000
            line = "@%016X" % last_tick
        out.append(line + "\n")
    with open(sys.argv[2], "w") as f:
        f.writelines(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
