#!/usr/bin/python3
"""Converts a candump log into pcap or pcapng with LINKTYPE_CAN_SOCKETCAN (227), LINUX_SLL (113)
or LINUX_SLL2 (276), written here from the format specifications (not by the code under test),
optionally cut short.

  log_to_pcap.py IN.log OUT [--format pcap|pcapng] [--big-endian] [--nanoseconds] [--truncate N]
                 [--link 227|113|276] [--id-order network|host]
  log_to_pcap.py IN.log OUT.txt --text2pcap      hex dump for `text2pcap -l 227 -t "%s.%f"`
--id-order host writes the SocketCAN id word in the file's own byte order (as some writers do);
network (the default) big-endian as the specification says. Cooked (SLL) packets carry ETH_P_CAN
(0x000C) or, for CAN FD frames, ETH_P_CANFD (0x000D); frames whose log line ends in " T" are
written as outgoing (packet type 4).
"""
import argparse
import re
import struct

LINE = re.compile(r"^\((\d+)\.(\d+)\)\s+(\S+)\s+([0-9A-Fa-f]+)#(#?)([0-9A-Fa-fR.]*)(\s+[RT])?")


def frames(path):
    for line in open(path):
        m = LINE.match(line)
        if not m:
            continue
        sec, frac, _iface, cid, fd, data, direction = m.groups()
        frac = (frac + "000000000")[:9]
        word = int(cid, 16)
        if len(cid) == 8 and not word & 0x20000000:
            word |= 0x80000000
        flags = 0
        if data.startswith("R"):
            word |= 0x40000000
            payload = b""
            n = int(data[1:]) if len(data) > 1 else 0
        else:
            if fd:
                flags = 0x04 | int(data[0], 16)
                data = data[1:]
            payload = bytes.fromhex(data.replace(".", ""))
            n = len(payload)
        rec = struct.pack(">IBBBB", word, n, flags, 0, 0) + payload
        if not fd:
            rec += bytes(16 - len(rec))
        yield int(sec), int(frac), rec, bool(fd), (direction or "").strip() == "T"


def linked(rec, fd, outgoing, link, e, host_order):
    """The packet of one frame for `link`; the id word swapped to the file's order `e` if host_order."""
    if host_order:
        rec = struct.pack(e + "I", struct.unpack(">I", rec[:4])[0]) + rec[4:]
    proto = 0x000D if fd else 0x000C
    ptype = 4 if outgoing else 0
    if link == 113:
        return struct.pack(">HHH8sH", ptype, 280, 0, bytes(8), proto) + rec
    if link == 276:
        return struct.pack(">HHIHBB8s", proto, 0, 3, 280, ptype, 0, bytes(8)) + rec
    return rec


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("inp")
    ap.add_argument("out")
    ap.add_argument("--format", default="pcap")
    ap.add_argument("--big-endian", action="store_true")
    ap.add_argument("--nanoseconds", action="store_true")
    ap.add_argument("--truncate", type=int, default=0)
    ap.add_argument("--text2pcap", action="store_true")
    ap.add_argument("--link", type=int, default=227, choices=(227, 113, 276))
    ap.add_argument("--id-order", default="network", choices=("network", "host"))
    a = ap.parse_args()
    if a.text2pcap:
        with open(a.out, "w") as f:
            for sec, ns, rec, _fd, _out in frames(a.inp):
                f.write("%d.%06d\n" % (sec, ns // 1000))
                for off in range(0, len(rec), 16):
                    f.write("%06x %s\n" % (off, " ".join("%02x" % b for b in rec[off:off + 16])))
        return
    e = ">" if a.big_endian else "<"
    host = a.id_order == "host"
    out = bytearray()
    if a.format == "pcap":
        magic = 0xA1B23C4D if a.nanoseconds else 0xA1B2C3D4
        out += struct.pack(e + "IHHiIII", magic, 2, 4, 0, 0, 65535, a.link)
        for sec, ns, rec, fd, outgoing in frames(a.inp):
            rec = linked(rec, fd, outgoing, a.link, e, host)
            frac = ns if a.nanoseconds else ns // 1000
            out += struct.pack(e + "IIII", sec, frac, len(rec), len(rec)) + rec
    else:
        def block(t, body):
            body += bytes((4 - len(body) % 4) % 4)
            return struct.pack(e + "II", t, len(body) + 12) + body + struct.pack(e + "I", len(body) + 12)
        out += block(0x0A0D0D0A, struct.pack(e + "IHHq", 0x1A2B3C4D, 1, 0, -1))
        opts = struct.pack(e + "HH", 9, 1) + bytes([9, 0, 0, 0]) + struct.pack(e + "HH", 0, 0)
        out += block(1, struct.pack(e + "HHI", a.link, 0, 0) + opts)
        for sec, ns, rec, fd, outgoing in frames(a.inp):
            rec = linked(rec, fd, outgoing, a.link, e, host)
            ts = sec * 1000000000 + ns
            out += block(6, struct.pack(e + "IIIII", 0, ts >> 32, ts & 0xFFFFFFFF, len(rec), len(rec)) + rec)
    if a.truncate:
        out = out[:-a.truncate]
    with open(a.out, "wb") as f:
        f.write(out)


if __name__ == "__main__":
    main()
