#!/usr/bin/python3
"""Frames of the cell's other nodes for the DBC files in tests/data/capture/bus, mixed into a
session of ours: what `interop.capture.bus_dbc_canmatrix` feeds to `ftskill capture --bus-dbc`.

  bus_frames.py SESSION.log OUT.log [--per-message N] [--seed S]
Writes OUT.log (candump -L) and OUT.log.json: per bus message (by id) the frames written, the
wrong-length and remote ones among them, and the unknown frames added. Payloads are random bytes
except where a value must be chosen: multiplexor switches (so every page and service appears,
and some values no signal is defined for), IEEE floats (finite values), CAN FD lengths. The
layouts below are written from the DBC files by hand (byte positions), not read by the code under
test nor by canmatrix.
"""
import argparse
import json
import random
import re
import struct

LINE = re.compile(r"^\((\d+)\.(\d+)\)")


def payloads(rng):
    """(id, extended, length, fd, maker) for every bus message the capture carries."""
    def rnd(n):
        return bytearray(rng.getrandbits(8) for _ in range(n))

    def floats(n, fmt, where):
        def make():
            d = rnd(n)
            for off, kind in where:
                v = rng.uniform(-1e4, 1e4) if rng.random() < 0.8 else rng.choice([0.0, -0.0, 1e-30, 3.5e30])
                d[off:off + (4 if kind == "f" else 8)] = struct.pack("<" + kind, v)
            return d
        return make

    def uds():
        d = rnd(8)
        d[1] = rng.choice([0x62, 0x62, 0x62, 0x7F, 0x50])
        did = rng.choice([0xF152, 0xF100, 0xF101, 0xF103, 0xF190, 0xF192, 0xF191, 0x1234])
        d[2], d[3] = did >> 8, did & 0xFF
        return d

    def io_page():
        d = rnd(8)
        d[0] = (d[0] & 0xF0) | rng.randrange(0, 10)  # pages 8 and 9 define no signals
        return d

    return [
        (0x1D0, False, 8, False, lambda: rnd(8)),   # WHEEL_SPEEDS (vehicle.dbc; uds_mux.dbc's clash loses)
        (0x260, False, 8, False, lambda: rnd(8)),   # STEERING_SENSORS
        (0x325, False, 8, False, lambda: rnd(8)),   # ENGINE_DATA
        (0x7E8, False, 8, False, uds),              # UDS_RESPONSE, extended multiplexing
        (0x510, False, 8, False, io_page),          # IO_MODULE_PAGES, simple multiplexing
        (0x0CF00400, True, 8, False, lambda: rnd(8)),  # EEC1
        (0x18FEF100, True, 8, False, lambda: rnd(8)),  # CCVS1
        (0x18FEEE00, True, 8, False, lambda: rnd(8)),  # ET1
        (0x18FF1080, True, 8, False, lambda: rnd(8)),  # GRIPPER_STATE
        (0x0A9, False, 8, False, floats(8, "f", [(0, "f"), (4, "f")])),  # Get_Encoder_Estimates
        (0x0AC, False, 8, False, floats(8, "f", [(0, "f")])),            # Set_Input_Pos
        (0x0B4, False, 8, False, floats(8, "f", [(0, "f"), (4, "f")])),  # Get_Iq
        (0x0B7, False, 8, False, floats(8, "f", [(0, "f"), (4, "f")])),  # Get_Bus_Voltage_Current
        (0x0BE, False, 8, False, floats(8, "d", [(0, "d")])),            # Get_Temperature (double)
        (0x410, False, 64, True, floats(64, "f", [(26, "f")])),          # CAMERA_OBJECTS
        (0x18FF4080, True, 32, True, floats(32, "f", [(16, "f")])),      # GRIPPER_FD_STATUS
        (0x411, False, 32, True, lambda: rnd(32)),  # SKIN_TAXELS
    ]


def line(t_ns, cid, ext, data, fd, remote=0):
    ident = ("%08X" % cid) if ext else ("%03X" % cid)
    if remote:
        body = "R%d" % remote
    elif fd:
        body = "#1" + data.hex().upper()
    else:
        body = data.hex().upper()
    return "(%d.%06d) can0 %s#%s\n" % (t_ns // 1000000000, (t_ns % 1000000000) // 1000, ident, body)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("session")
    ap.add_argument("out")
    ap.add_argument("--per-message", type=int, default=120)
    ap.add_argument("--seed", type=int, default=5)
    a = ap.parse_args()
    rng = random.Random(a.seed)
    ours = []
    for raw in open(a.session):
        m = LINE.match(raw)
        if m:
            ours.append(((int(m.group(1)) * 1000000 + int((m.group(2) + "000000")[:6])) * 1000, raw))
    t0, t1 = ours[0][0], ours[-1][0]
    bus = []
    truth = {"messages": {}, "unknown": 0}
    for cid, ext, n, fd, make in payloads(rng):
        key = ("0x%08X" % cid) if ext else ("0x%03X" % cid)
        e = truth["messages"][key] = {"frames": 0, "wrong_length": 0, "remote": 0}
        for i in range(a.per_message):
            t = rng.randrange(t0, t1) // 1000 * 1000
            data = make()
            if i % 40 == 7:  # a DLC error: the frame cut short
                data = data[:n - 4] if fd else data[:5]
                e["wrong_length"] += 1
            bus.append((t, line(t, cid, ext, data, fd)))
            e["frames"] += 1
        t = rng.randrange(t0, t1) // 1000 * 1000
        if not fd:
            bus.append((t, line(t, cid, ext, b"", False, remote=n)))
            e["frames"] += 1
            e["remote"] += 1
    for _ in range(5):
        t = rng.randrange(t0, t1) // 1000 * 1000
        bus.append((t, line(t, 0x555, False, bytes([1, 2]), False)))
        truth["unknown"] += 1
    merged = sorted(ours + bus, key=lambda x: x[0])  # stable: ours first on a tie
    with open(a.out, "w") as f:
        for _, text in merged:
            f.write(text)
    with open(a.out + ".json", "w") as f:
        json.dump(truth, f, indent=1)


if __name__ == "__main__":
    main()
