#!/usr/bin/python3
"""Interop checks of ftskill's CAN captures, DBC, dissector and SLCAN against tools we did not write.

Run by ctest (tests/interop/can/CMakeLists.txt) with Debian's /usr/bin/python3:
  can_interop.py CHECK --ftskill BIN --source DIR --work DIR
CHECK: python_can_log | canmatrix_dbc | log2long | tshark | python_can_slcan_echo | python_can_slcan_board
Exit 0 when the check holds; otherwise the first difference is printed and the exit status is 1.
"""
import argparse
import json
import os
import subprocess
import sys
import time


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def run(cmd, **kw):
    r = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if r.returncode != 0:
        fail("%s exited %d\n%s%s" % (" ".join(cmd), r.returncode, r.stdout, r.stderr))
    return r.stdout


def demo(args, suffix):
    path = os.path.join(args.work, "interop_demo" + suffix)
    run([args.ftskill, "can", "demo", "--capture", path])
    return path


def our_decode(args, log):
    js = log + ".json"
    run([args.ftskill, "can", "decode", log, "--json", js])
    with open(js) as f:
        return json.load(f)


def check_python_can_log(args):
    import can
    log = demo(args, ".log")
    ours = our_decode(args, log)["frames"]
    theirs = list(can.CanutilsLogReader(log))
    if len(theirs) != len(ours):
        fail("python-can read %d frames, ftskill wrote %d" % (len(theirs), len(ours)))
    lines = open(log).read().splitlines()
    for i, (msg, line) in enumerate(zip(theirs, lines)):
        stamp, channel, frame = line.split(" ")
        ident, data = frame.split("#")
        if msg.arbitration_id != int(ident, 16) or bytes(msg.data) != bytes.fromhex(data):
            fail("line %d: python-can read %s, the line says %s" % (i + 1, msg, line))
        if abs(msg.timestamp - float(stamp[1:-1])) > 1e-6 or msg.channel != channel:
            fail("line %d: timestamp/channel %r %r vs %s" % (i + 1, msg.timestamp, msg.channel, line))
        if msg.is_extended_id or msg.is_remote_frame or msg.dlc != len(data) // 2:
            fail("line %d: flags or dlc differ: %s" % (i + 1, msg))
    print("python-can read %d frames frame for frame" % len(theirs))


def check_canmatrix_dbc(args):
    import canmatrix.formats
    import can
    dbc = os.path.join(args.source, "docs", "ftskill.dbc")
    db = canmatrix.formats.loadp_flat(dbc)
    names = sorted(f.name for f in db.frames)
    expected = sorted(["FT_FAULT", "FT_STOP", "ROBOT_COMMAND", "FT_MOTION", "ROBOT_MOTION_ACK",
                       "ROBOT_TOOL_ORIENTATION", "FT_STATUS", "ROBOT_HEARTBEAT", "FT_PROGRESS", "FT_WRENCH_FORCE",
                       "FT_WRENCH_TORQUE", "FT_TRANSFER", "ROBOT_TRANSFER", "FT_HEARTBEAT", "ROBOT_POSE_XY",
                       "ROBOT_POSE_Z", "ROBOT_POSE_ROTATION", "FT_IDENTITY", "FT_MONITOR"])
    if names != expected:
        fail("canmatrix sees %s" % names)
    # canmatrix decodes every frame of the demo capture with our DBC; the raw values must equal
    # what ftskill's own decoder printed.
    log = demo(args, ".log")
    ours = our_decode(args, log)["frames"]
    by_id = {f.arbitration_id.id: f for f in db.frames}
    checked = 0
    for rec, msg in zip(ours, can.CanutilsLogReader(log)):
        frame = by_id.get(msg.arbitration_id)
        if frame is None:
            fail("id %03X not in the DBC" % msg.arbitration_id)
        decoded = frame.decode(bytearray(msg.data))
        for sig_name, value in decoded.items():
            if sig_name == "Crc":
                continue
            raw = value.raw_value
            if rec["fields"][sig_name] != raw:
                fail("%s.%s: canmatrix %r, ftskill %r (line %d)" % (frame.name, sig_name, raw, rec["fields"][sig_name], rec["line"]))
            checked += 1
    print("canmatrix loaded %d messages and agreed on %d signal values" % (len(names), checked))


def check_log2long(args):
    log = demo(args, ".log")
    out = subprocess.run(["log2long"], stdin=open(log), capture_output=True, text=True)
    if out.returncode != 0:
        fail("log2long exited %d: %s" % (out.returncode, out.stderr))
    got = [l for l in out.stdout.splitlines() if l.strip()]
    lines = open(log).read().splitlines()
    if len(got) != len(lines):
        fail("log2long printed %d lines for %d frames" % (len(got), len(lines)))
    for want, line in zip(lines, got):
        ident, data = want.split(" ")[2].split("#")
        tokens = line.split()
        # log2long: "(stamp) can0  101   [8]  C3 01 ..."
        if ident not in tokens or ("[%d]" % (len(data) // 2)) not in tokens:
            fail("log2long line %r does not show %s" % (line, want))
        hexbytes = [data[i:i + 2] for i in range(0, len(data), 2)]
        i = tokens.index("[%d]" % (len(data) // 2))
        if tokens[i + 1:i + 1 + len(hexbytes)] != hexbytes:
            fail("log2long bytes %r vs %s" % (line, want))
    print("log2long parsed %d lines" % len(got))


def tshark_fields(args, path):
    lua = os.path.join(args.source, "docs", "ftskill.lua")
    out = run(["tshark", "-X", "lua_script:" + lua, "-r", path, "-T", "fields", "-E", "separator=|",
               "-e", "ftskill.message", "-e", "ftskill.e2e", "-e", "ftskill.node"])
    return [l.split("|") for l in out.splitlines() if l.strip()]


def check_tshark(args):
    pcap = demo(args, ".pcap")
    log = demo(args, ".log")
    ours = our_decode(args, log)
    want = [f["message"] for f in ours["frames"]]
    e2e_kinds = {"FT_MOTION", "FT_STOP", "ROBOT_COMMAND", "ROBOT_POSE_XY", "ROBOT_POSE_Z", "ROBOT_POSE_ROTATION"}
    for path in (pcap, log):
        rows = tshark_fields(args, path)
        names = [r[0] for r in rows]
        if names != want:
            first = next(i for i in range(min(len(names), len(want)) + 1)
                         if i >= len(names) or i >= len(want) or names[i] != want[i])
            fail("%s: tshark names differ at frame %d (%d vs %d frames)" % (path, first + 1, len(names), len(want)))
        for i, r in enumerate(rows):
            if (r[1] == "ok") != (r[0] in e2e_kinds) or r[2] != "1":
                fail("%s frame %d: e2e=%r node=%r for %s" % (path, i + 1, r[1], r[2], r[0]))
    print("tshark named all %d frames in the pcap and the log; %d E2E checks ok" %
          (len(want), sum(1 for n in want if n in e2e_kinds)))


def start_adapter(args, mode, tag):
    link = os.path.join(args.work, "slcan_%s_link" % tag)
    cap = os.path.join(args.work, "slcan_%s.log" % tag)
    p = subprocess.Popen([args.ftskill, "can", "slcan-adapter", "--link", link, "--mode", mode,
                          "--duration", "30", "--capture", cap], stdout=subprocess.PIPE, text=True)
    first = p.stdout.readline()
    if not first.startswith("slcan-adapter pty="):
        p.kill()
        fail("adapter did not start: %r" % first)
    return p, link, cap


def stop_adapter(p):
    p.terminate()
    out, _ = p.communicate(timeout=10)
    return out


def check_python_can_slcan_echo(args):
    import can
    p, link, cap = start_adapter(args, "echo", "echo")
    try:
        bus = can.Bus(interface="slcan", channel=link, bitrate=500000, sleep_after_open=0.05)
        sent = []
        for i in range(50):
            data = bytes((i + k) & 0xFF for k in range(i % 9))
            msg = can.Message(arbitration_id=0x0A1 + (i % 3), data=data, is_extended_id=False)
            bus.send(msg)
            sent.append(msg)
        ext = can.Message(arbitration_id=0x1ABCDEF, data=b"\x01\x02", is_extended_id=True)
        bus.send(ext)
        sent.append(ext)
        got = []
        deadline = time.time() + 10
        while len(got) < len(sent) and time.time() < deadline:
            m = bus.recv(timeout=0.5)
            if m is not None:
                got.append(m)
        bus.shutdown()
    finally:
        summary = stop_adapter(p)
    if len(got) != len(sent):
        fail("sent %d frames over SLCAN, %d came back; adapter said %s" % (len(sent), len(got), summary))
    for a, b in zip(sent, got):
        if (a.arbitration_id, bytes(a.data), a.is_extended_id) != (b.arbitration_id, bytes(b.data), b.is_extended_id):
            fail("echo differs: sent %s got %s" % (a, b))
    lines = open(cap).read().splitlines()
    if len(lines) != 2 * len(sent):
        fail("capture has %d lines, expected %d" % (len(lines), 2 * len(sent)))
    print("python-can sent %d frames through our SLCAN adapter and read every echo; %s" % (len(sent), summary.strip()))


def check_python_can_slcan_board(args):
    import can
    import canmatrix.formats
    db = canmatrix.formats.loadp_flat(os.path.join(args.source, "docs", "ftskill.dbc"))
    p, link, cap = start_adapter(args, "board", "board")
    try:
        bus = can.Bus(interface="slcan", channel=link, bitrate=500000, sleep_after_open=0.05)
        seen = {}
        deadline = time.time() + 1.5
        alive = 0
        while time.time() < deadline:
            bus.send(can.Message(arbitration_id=0x1A1, data=bytes([1, alive & 0xFF]), is_extended_id=False))
            alive += 1
            end = time.time() + 0.04
            while time.time() < end:
                m = bus.recv(timeout=0.01)
                if m is None:
                    continue
                frame = db.frame_by_id(canmatrix.ArbitrationId(m.arbitration_id))
                if frame is not None:
                    seen.setdefault(frame.name, []).append(frame.decode(bytearray(m.data)))
        # Stop the heartbeat: the board must stop and fault within its 100 ms supervision.
        deadline = time.time() + 1.0
        while time.time() < deadline and "FT_FAULT" not in seen:
            m = bus.recv(timeout=0.05)
            if m is not None:
                frame = db.frame_by_id(canmatrix.ArbitrationId(m.arbitration_id))
                if frame is not None:
                    seen.setdefault(frame.name, []).append(frame.decode(bytearray(m.data)))
        bus.shutdown()
    finally:
        stop_adapter(p)
    for name in ("FT_HEARTBEAT", "FT_STOP", "FT_FAULT"):
        if name not in seen:
            fail("no %s from the board over SLCAN; saw %s" % (name, sorted(seen)))
    nmt = seen["FT_HEARTBEAT"][0]["NmtState"].raw_value
    code = seen["FT_FAULT"][0]["EmcyCode"].raw_value
    reason = seen["FT_STOP"][0]["Reason"].raw_value
    if nmt != 5 or code != 0x8130 or reason != 3:
        fail("heartbeat NMT %r, EMCY %04X, stop reason %r" % (nmt, code, reason))
    print("board over SLCAN: %d heartbeats, then FT_STOP (heartbeat lost) and FT_FAULT 0x8130" % len(seen["FT_HEARTBEAT"]))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("check")
    ap.add_argument("--ftskill", required=True)
    ap.add_argument("--source", required=True)
    ap.add_argument("--work", required=True)
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    checks = {
        "python_can_log": check_python_can_log,
        "canmatrix_dbc": check_canmatrix_dbc,
        "log2long": check_log2long,
        "tshark": check_tshark,
        "python_can_slcan_echo": check_python_can_slcan_echo,
        "python_can_slcan_board": check_python_can_slcan_board,
    }
    if a.check not in checks:
        fail("unknown check %s (one of %s)" % (a.check, ", ".join(checks)))
    checks[a.check](a)


if __name__ == "__main__":
    main()
