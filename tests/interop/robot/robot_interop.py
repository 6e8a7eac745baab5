#!/usr/bin/python3
"""The robot-side reference (tools/robot/ftskill_robot.py) against the host build.

Run by ctest (tests/interop/robot/CMakeLists.txt) with Debian's /usr/bin/python3:
  robot_interop.py CHECK --ftskill BIN --source DIR --work DIR
CHECK: dbc_reader | cli | insertion | stop_command | motion_failed | ack_timeout | heartbeat_lost |
       strategy_refused
Exit 0 when the check holds; otherwise the first difference is printed and the exit status is 1.

The bus checks start tools/robot/slcan_bus.py (two SLCAN adapters on ptys, one bus), then
`ftskill run --clock realtime --can slcan:PTY --ft zero` (the board core with a quiet sensor: it tares,
and an insertion goes straight down to its depth in free space, FT_STOP 'insertion complete'), then the
robot script on the other pty, and assert on the script's JSON log, the board's console and its --json.
"""
import argparse
import json
import os
import random
import subprocess
import sys
import time

# The robot's heartbeat in the bus checks: 25 ms, not the recommended 50, so that a busy machine
# (two cores) cannot starve the script for the board's 100 ms supervision time. The tare wait:
# 1 s, not 0.4, since `ftskill run` in real time on a loaded machine misses sample periods and its
# 256-sample tare window then lasts longer (an insert command during the tare abandons it).
HEARTBEAT_MS = "25"
TARE_MS = "1000"


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def expect(cond, msg):
    if not cond:
        fail(msg)


def robot_module(args):
    sys.path.insert(0, os.path.join(args.source, "tools", "robot"))
    import ftskill_robot
    return ftskill_robot


def script(args):
    return os.path.join(args.source, "tools", "robot", "ftskill_robot.py")


# --------------------------------------------------------------------------------------------

def check_dbc_reader(args):
    """The script's DBC reader agrees with canmatrix on every message and signal, its codec with
    canmatrix on random values, and its E2E frames with `ftskill can encode` (the firmware codec)."""
    import canmatrix.formats
    fr = robot_module(args)
    path = os.path.join(args.source, "docs", "ftskill.dbc")
    ours = fr.Dbc.read(path)
    theirs = canmatrix.formats.loadp_flat(path)
    expect(sorted(ours.by_name) == sorted(f.name for f in theirs.frames),
           "messages: ours %s, canmatrix %s" % (sorted(ours.by_name), sorted(f.name for f in theirs.frames)))
    for t in theirs.frames:
        m = ours.by_name[t.name]
        expect((m.frame_id, m.dlc) == (t.arbitration_id.id, t.size), "%s id/dlc differ" % t.name)
        expect([s.name for s in m.signals] == [s.name for s in t.signals], "%s signal names differ" % t.name)
        for s, ts in zip(m.signals, t.signals):
            mine = (s.start, s.length, s.signed, s.factor, s.offset, s.minimum, s.maximum, s.unit, s.values)
            want = (ts.start_bit, ts.size, ts.is_signed, float(ts.factor), float(ts.offset), float(ts.min),
                    float(ts.max), ts.unit, dict(ts.values))
            expect(ts.is_little_endian and mine == want, "%s.%s: ours %r, canmatrix %r" % (t.name, s.name, mine, want))
        for attr in ("GenMsgCycleTime", "VersionOneLength"):
            if t.attributes.get(attr) is not None:
                expect(str(m.attributes.get(attr)) == str(t.attributes[attr]), "%s %s differs" % (t.name, attr))
    rnd = random.Random(7)
    rounds = 0
    for t in theirs.frames:
        m = ours.by_name[t.name]
        mux = m.multiplexor()
        mux_values = sorted({s.mux for s in m.signals if isinstance(s.mux, int)}) if mux else [None]
        for i in range(200):
            raw = {}
            value = mux_values[i % len(mux_values)]
            for s in m.signals:
                if not m.present(s, value):
                    continue
                if s is mux:
                    raw[s.name] = value
                    continue
                lo, hi = s.raw_range()
                lo = max(lo, int(round((s.minimum - s.offset) / s.factor)))
                hi = min(hi, int(round((s.maximum - s.offset) / s.factor)))
                raw[s.name] = rnd.randint(lo, hi)
            data = m.encode(raw)
            dec = t.decode(bytearray(data))
            expect({k: v.raw_value for k, v in dec.items()} == raw, "%s: canmatrix decodes %r from our %s" %
                   (t.name, {k: v.raw_value for k, v in dec.items()}, data.hex()))
            expect(m.decode(data) == raw, "%s: our round trip of %r" % (t.name, raw))
            rounds += 1
    # Version-1 FT_HEARTBEAT: 4 bytes, the first three signals only.
    hb = ours.message("FT_HEARTBEAT")
    expect(hb.lengths() == {4, 8} and sorted(hb.decode(bytes([5, 0, 7, 0]))) == ["Mode", "NmtState", "UptimeS"],
           "FT_HEARTBEAT version 1 (4 bytes) not read: lengths %r" % hb.lengths())
    # E2E: the profile 1 check vector, then frames against the firmware's codec.
    for what, got, want in fr.e2e_check_vectors():
        expect(got == want, "CRC of %s: 0x%02X, want 0x%02X" % (what, got, want))

    class Capture:
        def __init__(self):
            self.frames = []

        def send(self, msg):
            self.frames.append(msg)

    compared = 0
    for node in (1, 7, 15):
        cap = Capture()
        robot = fr.Robot(cap, ours, node=node, out=False)
        for counter in range(17):  # past the wrap 14 -> 0
            cmd, option, argument = [(2, 1, 12000), (8, 3, 0), (5, 0, 0), (4, 0, 0)][counter % 4]
            name = ours.value_name("ROBOT_COMMAND", "Command", cmd)
            robot.command(name, option, argument)
            want = run([args.ftskill, "can", "encode", "ROBOT_COMMAND", "Command=%d" % cmd, "Option=%d" % option,
                        "Argument=%d" % argument, "Counter=%d" % (counter % 15), "--node", str(node)]).strip()
            got = "%03X#%s" % (cap.frames[-1].arbitration_id, bytes(cap.frames[-1].data).hex().upper())
            expect(got == want, "node %d ROBOT_COMMAND %s counter %d: script %s, ftskill can encode %s" %
                   (node, name, counter % 15, got, want))
            compared += 1
        robot.heartbeat()
        robot.ack(513, "failed")
        want_hb = run([args.ftskill, "can", "encode", "ROBOT_HEARTBEAT", "RobotState=1", "Alive=0", "--node", str(node)])
        want_ack = run([args.ftskill, "can", "encode", "ROBOT_MOTION_ACK", "Sequence=513", "Result=1", "--node", str(node)])
        for f, want in zip(cap.frames[-2:], (want_hb, want_ack)):
            got = "%03X#%s" % (f.arbitration_id, bytes(f.data).hex().upper())
            expect(got == want.strip(), "node %d: script %s, ftskill can encode %s" % (node, got, want.strip()))
            compared += 1
        # Board frames from the firmware's encoder pass the script's E2E check and decode as sent.
        import can
        for counter, (prim, phase, step, seq) in enumerate([(5, 1, 100, 1), (8, 0, 250, 2), (7, 3, 100, 3)]):
            text = run([args.ftskill, "can", "encode", "FT_MOTION", "Primitive=%d" % prim, "Phase=%d" % phase,
                        "Step=%d" % step, "Sequence=%d" % seq, "Counter=%d" % counter, "--node", str(node)]).strip()
            ident, data = text.split("#")
            got = robot.receive(can.Message(arbitration_id=int(ident, 16), data=bytes.fromhex(data), is_extended_id=False))
            expect(got is not None and got[1]["Primitive"] == prim and got[1]["Step"] == step and got[1]["Sequence"] == seq,
                   "node %d: the script refused or misread the board's %s: %r %r" % (node, text, got, robot.log["e2e"]))
            compared += 1
        bad = bytearray(bytes.fromhex(data))
        bad[6] ^= 1
        expect(robot.receive(can.Message(arbitration_id=int(ident, 16), data=bytes(bad), is_extended_id=False)) is None
               and robot.log["e2e"]["FT_MOTION"]["bad_crc"] == 1, "node %d: a corrupted FT_MOTION was accepted" % node)
        again = robot.receive(can.Message(arbitration_id=int(ident, 16), data=bytes.fromhex(data), is_extended_id=False))
        expect(again is None and robot.log["e2e"]["FT_MOTION"]["repeated"] == 1,
               "node %d: a repeated FT_MOTION counter was accepted" % node)
    # A version-1 board's FT_HEARTBEAT (DLC 4) reads as protocol version 1, no strategy.
    import can
    robot = fr.Robot(Capture(), ours, node=1, out=False)
    got = robot.receive(can.Message(arbitration_id=0x701, data=bytes([5, 0, 9, 0]), is_extended_id=False))
    expect(got is not None, "a 4-byte FT_HEARTBEAT was refused: %r" % robot.log["refused"])
    robot._common(got[0], got[1], 4)
    b = robot.log["board"]
    expect((b["protocol_version"], b["strategy"], b["uptime_s"]) == (1, None, 9), "version-1 heartbeat read as %r" % b)
    print("DBC reader agrees with canmatrix on %d messages (%d random round trips); %d frames equal to or accepted "
          "from `ftskill can encode`; E2E check vector ok" % (len(theirs.frames), rounds, compared))


def check_cli(args):
    """--help on every option; a bad option exits non-zero naming it."""
    fr = robot_module(args)
    ap = fr.parser()
    r = subprocess.run([sys.executable, script(args), "--help"], capture_output=True, text=True)
    expect(r.returncode == 0, "--help exited %d" % r.returncode)
    options = [a for a in ap._actions if a.option_strings]
    for a in options:
        expect(a.help and a.help.strip(), "%s has no help" % a.option_strings[0])
        expect(a.option_strings[-1] in r.stdout, "--help does not show %s" % a.option_strings[-1])
    bad = [
        (["--bogus"], 2, "--bogus"),
        (["--interface", "can0", "--channel", "x"], 2, "argument --interface"),
        (["--interface", "slcan", "--channel", "x", "--node", "16"], 2, "argument --node"),
        (["--interface", "slcan", "--channel", "x", "--node", "one"], 2, "argument --node"),
        (["--interface", "slcan", "--channel", "x", "--bitrate", "123"], 2, "argument --bitrate"),
        (["--interface", "slcan", "--channel", "x", "--fail-motion", "0"], 2, "argument --fail-motion"),
        (["--interface", "slcan", "--channel", "x", "--ack-delay-ms", "-1"], 2, "argument --ack-delay-ms"),
        (["--interface", "slcan", "--channel", "x", "--chamfer", "round"], 2, "argument --chamfer"),
        (["--interface", "slcan", "--channel", "x", "--strategy", "256"], 2, "argument --strategy"),
        (["--interface", "slcan", "--channel", "x", "--fail-motion", "2", "--ignore-motion", "2"], 2,
         "argument --ignore-motion"),
        (["--interface", "slcan"], 2, "--channel"),
        (["--channel", "x"], 2, "--interface"),
        (["--interface", "slcan", "--channel", "x", "--dbc", os.path.join(args.work, "none.dbc")], 3, "--dbc"),
        (["--interface", "slcan", "--channel", os.path.join(args.work, "no-such-tty")], 4, "--channel"),
    ]
    os.makedirs(args.work, exist_ok=True)
    for argv, rc, text in bad:
        r = subprocess.run([sys.executable, script(args)] + argv, capture_output=True, text=True, timeout=30)
        expect(r.returncode == rc and text in r.stderr, "%s: exit %d (want %d), stderr %r does not name %s" %
               (" ".join(argv), r.returncode, rc, r.stderr, text))
    r = subprocess.run([sys.executable, script(args), "--self-test"], capture_output=True, text=True)
    expect(r.returncode == 0 and r.stdout.count(" ok") == 2, "--self-test: %d %s" % (r.returncode, r.stdout))
    print("--help shows %d options, each with its help; %d bad command lines refused naming the option" %
          (len(options), len(bad)))


# --------------------------------------------------------------------------------------------
# Against `ftskill run` over ptys.

def run(cmd, **kw):
    r = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if r.returncode != 0:
        fail("%s exited %d\n%s%s" % (" ".join(cmd), r.returncode, r.stdout, r.stderr))
    return r.stdout


class Session:
    """slcan_bus.py + `ftskill run` on one pty, the robot script on the other."""

    def __init__(self, args, tag, board_s):
        os.makedirs(args.work, exist_ok=True)
        self.args, self.tag = args, tag
        w = lambda name: os.path.join(args.work, "%s_%s" % (tag, name))
        self.board_link, self.robot_link = w("board"), w("robot")
        self.bus_log, self.run_json, self.robot_json = w("bus.log"), w("run.json"), w("robot.json")
        for f in (self.run_json, self.robot_json):
            if os.path.exists(f):
                os.unlink(f)
        self.bus = subprocess.Popen([sys.executable, os.path.join(args.source, "tools", "robot", "slcan_bus.py"),
                                     "--link", self.board_link, "--link", self.robot_link, "--capture", self.bus_log,
                                     "--duration", str(board_s + 20)], stdout=subprocess.PIPE, text=True)
        lines = [self.bus.stdout.readline() for _ in range(3)]
        if lines[-1].strip() != "slcan-bus ready":
            self.bus.kill()
            fail("slcan_bus.py did not start: %r" % lines)
        self.board = subprocess.Popen([args.ftskill, "run", "--clock", "realtime", "--duration", str(board_s),
                                       "--can", "slcan:" + self.board_link, "--ft", "zero", "--json", self.run_json],
                                      stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)

    def robot(self, *options):
        cmd = [sys.executable, script(self.args), "--interface", "slcan", "--channel", self.robot_link,
               "--heartbeat-ms", HEARTBEAT_MS, "--tare-ms", TARE_MS, "--json", self.robot_json] + list(options)
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=45)
        self.robot_out = r.stdout + r.stderr
        log = json.load(open(self.robot_json)) if os.path.exists(self.robot_json) else None
        return r.returncode, log

    def finish(self):
        try:
            out, _ = self.board.communicate(timeout=30)
        except subprocess.TimeoutExpired:
            self.board.kill()
            out, _ = self.board.communicate()
        self.bus.terminate()
        self.bus.communicate(timeout=10)
        self.board_out = out
        board = json.load(open(self.run_json)) if os.path.exists(self.run_json) else None
        if self.board.returncode != 0 or board is None:
            fail("ftskill run exited %d without its JSON:\n%s" % (self.board.returncode, out[-3000:]))
        return board

    def show(self):
        return "\n--- robot ---\n%s\n--- board (last lines) ---\n%s" % (
            getattr(self, "robot_out", "")[-4000:], "\n".join(getattr(self, "board_out", "").splitlines()[-16:]))


def last_counter(text, prefix, key):
    """The value of key=N on the last console line starting with prefix (the board's report)."""
    lines = [l for l in text.splitlines() if l.startswith(prefix)]
    for token in (lines[-1].split() if lines else []):
        if token.startswith(key + "="):
            return token.split("=", 1)[1]
    return None


def common_asserts(s, log, motions=True):
    why = s.show()
    expect(log["board"]["protocol_version"] == 2, "FT_HEARTBEAT protocol version %r%s" % (log["board"]["protocol_version"], why))
    expect(log["board"]["nmt_state"] == "operational", "board NMT state %r%s" % (log["board"]["nmt_state"], why))
    expect(log["e2e"]["all_ok"] and (not motions or log["e2e"]["FT_MOTION"]["ok"] >= 1), "E2E: %r%s" % (log["e2e"], why))
    expect(not log["refused"], "frames refused: %r%s" % (log["refused"], why))
    expect(last_counter(s.board_out, "link ", "rx_rejected") == "0", "the board refused frames of the robot%s" % why)
    sent = log["frames_sent"]
    expect(sent.get("ROBOT_HEARTBEAT", 0) >= 10, "heartbeats sent: %r%s" % (sent, why))


def insertion_asserts(s, log, stop_reason, duplicate_stop=False):
    why = s.show()
    common_asserts(s, log)
    expect(log["strategy"]["selected"] and log["strategy"]["reported"] == "neural network",
           "strategy: %r%s" % (log["strategy"], why))
    expect(log["tare"]["sent"] and last_counter(s.board_out, "ft ", "tares") == "2",
           "tare: %r, the board's tares=%r (start-up + ours)%s" % (log["tare"], last_counter(s.board_out, "ft ", "tares"), why))
    expect(log["stop"] is not None and log["stop"]["reason"] == stop_reason,
           "stop %r, want reason %r%s" % (log["stop"], stop_reason, why))
    # One FT_STOP a cause; but a ROBOT_COMMAND stop during an insertion gets two on this build:
    # BoardLink answers the command with FT_STOP at once, then the strategy's stop request (the
    # controller was moving) queues a second one (docs/robot-reference.md, "Known behaviour").
    stops = log["stops"]
    expect(all(x["reason"] == stop_reason for x in stops) and (len(stops) == 1 or (duplicate_stop and len(stops) == 2)),
           "FT_STOP frames: %r%s" % (stops, why))
    expect(log["e2e"]["FT_STOP"]["ok"] == len(stops), "FT_STOP E2E %r%s" % (log["e2e"], why))
    n = log["motions_received"]
    expect(n >= 1 and [m["sequence"] for m in log["motions"]] == list(range(1, n + 1)),
           "motion sequences %r%s" % ([m["sequence"] for m in log["motions"]], why))
    # LastSequence is the last sequence the board gave out: a motion queued but purged by the stop
    # (never on the bus) counts too (BoardLink::queue_stop; docs/robot-reference.md, "Known behaviour").
    expect(log["stop"]["last_sequence"] - log["motions"][-1]["sequence"] in (0, 1), "last sequence %r vs motions%s" %
           (log["stop"], why))
    expect(log["progress"]["frames"] >= 1 and log["progress"]["refused"] == 0, "FT_PROGRESS %r%s" % (log["progress"], why))


def bus_run(args, tag, board_s, strategy, *options, want_rc=0):
    """One run of the script (--strategy and options) against `ftskill run` (board_s seconds of it):
    (session, log, board JSON, what to print on a failure). Fails unless the script exited want_rc
    with its JSON log."""
    s = Session(args, tag, board_s)
    rc, log = s.robot("--strategy", strategy, *options)
    board = s.finish()
    why = s.show()
    expect(rc == want_rc and log and log["ok"] == (want_rc == 0),
           "robot exit %d (want %d), result %r%s" % (rc, want_rc, log and log["result"], why))
    return s, log, board, why


def check_insertion(args):
    s, log, board, why = bus_run(args, "insertion", 7, "0", "--depth-um", "2000", "--duration", "20")
    insertion_asserts(s, log, "insertion complete")
    n = log["motions_received"]
    expect(log["motions_acknowledged"] == n and all(m["ack"] == "done" for m in log["motions"]),
           "not every motion acknowledged done: %d of %d%s" % (log["motions_acknowledged"], n, why))
    expect(all(m["primitive"] == "Z-" and m["phase"] == "insertion" and m["step"] == 100 for m in log["motions"]),
           "free-space insertion should be Z- 100 um steps: %r%s" % (log["motions"][:3], why))
    expect(n == 20, "depth 2000 um in 100 um steps: %d motions%s" % (n, why))
    p = log["progress"]
    expect((p["motions"], p["z_minus_motions"], p["alignment_motions"]) == (n, n, 0), "FT_PROGRESS %r%s" % (p, why))
    c = board["controller"]
    expect((c["motions"], c["z_minus_motions"]) == (n, n), "board's controller %r vs %d motions%s" % (c, n, why))
    expect(log["retries"] == 0 and not log["faults"], "retries %d, faults %r%s" % (log["retries"], log["faults"], why))
    print("strategy %s (FT_HEARTBEAT v%d), tare, insert: %d motions acknowledged, FT_STOP '%s', FT_PROGRESS %d/%d, "
          "E2E ok on %d FT_MOTION + %d FT_STOP" % (log["strategy"]["reported"], log["board"]["protocol_version"], n,
                                                  log["stop"]["reason"], p["motions"], p["z_minus_motions"],
                                                  log["e2e"]["FT_MOTION"]["ok"], log["e2e"]["FT_STOP"]["ok"]))


def check_stop_command(args):
    s, log, board, why = bus_run(args, "stop_command", 6, "0", "--stop-after-motions", "5", "--duration", "20")
    insertion_asserts(s, log, "robot command", duplicate_stop=True)
    expect([c["command"] for c in log["commands"]] == ["select strategy", "tare", "insert", "stop"],
           "commands %r%s" % (log["commands"], why))
    expect(log["motions_acknowledged"] == 5 and log["progress"]["motions"] in (5, 6),
           "acknowledged %d, FT_PROGRESS %r%s" % (log["motions_acknowledged"], log["progress"], why))
    expect(not log["faults"], "a stop command is no fault: %r%s" % (log["faults"], why))
    print("stop command after 5 motions: FT_STOP '%s' (last motion %d; %d FT_STOP frames), no FT_FAULT" %
          (log["stop"]["reason"], log["stop"]["last_sequence"], len(log["stops"])))


def check_motion_failed(args):
    s, log, board, why = bus_run(args, "motion_failed", 6, "0", "--fail-motion", "3", "--duration", "20")
    insertion_asserts(s, log, "fault")
    expect([m["ack"] for m in log["motions"]] == ["done", "done", "failed"], "acks %r%s" % (
        [m["ack"] for m in log["motions"]], why))
    expect(log["stop"]["fault_code"] == "motion failed", "stop %r%s" % (log["stop"], why))
    expect([(f["name"], f["data"]) for f in log["faults"]] == [("motion failed", 3)], "faults %r%s" % (log["faults"], why))
    print("motion 3 acknowledged 'failed': FT_STOP '%s' (%s), FT_FAULT '%s' data %d" % (
        log["stop"]["reason"], log["stop"]["fault_code"], log["faults"][0]["name"], log["faults"][0]["data"]))


def check_ack_timeout(args):
    s, log, board, why = bus_run(args, "ack_timeout", 7, "0", "--ignore-motion", "2", "--duration", "20")
    insertion_asserts(s, log, "ack timeout")
    expect([m["ack"] for m in log["motions"]] == ["done", "none"], "acks %r%s" % ([m["ack"] for m in log["motions"]], why))
    expect(log["retries"] == 3 and log["e2e"]["FT_MOTION"]["ok"] == 5,
           "retries %d (want 3: the board's configured retries, each with a new counter), FT_MOTION frames %r%s" %
           (log["retries"], log["e2e"]["FT_MOTION"], why))
    expect([(f["name"], f["data"]) for f in log["faults"]] == [("ack timeout", 2)], "faults %r%s" % (log["faults"], why))
    print("motion 2 not acknowledged: 3 retries with the same sequence, then FT_STOP '%s' and FT_FAULT '%s' data %d" %
          (log["stop"]["reason"], log["faults"][0]["name"], log["faults"][0]["data"]))


def check_heartbeat_lost(args):
    s, log, board, why = bus_run(args, "heartbeat_lost", 6, "0", "--heartbeat-off-after-motions", "2", "--duration", "20")
    insertion_asserts(s, log, "heartbeat lost")
    expect(log["heartbeat_stopped_at"] is not None, "heartbeat never stopped%s" % why)
    delay = log["stop"]["t"] - log["heartbeat_stopped_at"]
    # Supervision 100 ms after the last heartbeat (sent up to 25 ms before it stopped), plus the bus.
    expect(0.05 <= delay <= 0.5, "FT_STOP %.3f s after the heartbeat stopped%s" % (delay, why))
    expect(log["faults"] and log["faults"][0]["name"] == "heartbeat lost" and log["faults"][0]["emcy"] == "0x8130",
           "faults %r%s" % (log["faults"], why))
    print("heartbeat off after 2 motions: FT_STOP '%s' %.0f ms later, FT_FAULT '%s' (EMCY %s, %d ms since the last)" %
          (log["stop"]["reason"], delay * 1000, log["faults"][0]["name"], log["faults"][0]["emcy"],
           log["faults"][0]["data"]))


def check_strategy_refused(args):
    s, log, board, why = bus_run(args, "strategy_refused", 4, "1", "--duration", "20", want_rc=1)
    expect("not confirmed" in log["result"], "result %r%s" % (log["result"], why))
    common_asserts(s, log, motions=False)
    expect(log["strategy"]["requested_name"] == "contact formation" and log["strategy"]["reported"] == "neural network"
           and log["strategy"]["selected"] is False, "strategy %r%s" % (log["strategy"], why))
    expect([c["command"] for c in log["commands"]] == ["select strategy"] and log["motions_received"] == 0,
           "after a refused selection the robot must not go on: %r%s" % (log["commands"], why))
    print("strategy 1 (contact formation) is not offered: FT_HEARTBEAT still reports '%s', the robot stops "
          "(exit 1: %s)" % (log["strategy"]["reported"], log["result"]))


def main():
    checks = {name[len("check_"):]: f for name, f in globals().items() if name.startswith("check_")}
    ap = argparse.ArgumentParser(description="The robot-side reference against the host build.")
    ap.add_argument("check", choices=sorted(checks))
    for option in ("--ftskill", "--source", "--work"):
        ap.add_argument(option, required=True)
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    t = time.monotonic()
    checks[a.check](a)
    print("%s: %.1f s" % (a.check, time.monotonic() - t))


if __name__ == "__main__":
    main()
