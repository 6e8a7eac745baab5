#!/usr/bin/python3
"""ftskill_robot: the robot controller's end of the ftskill CAN protocol, for integrators.

A python-can script (Debian python3-can) and importable module that drives an ftskill board over
SLCAN or SocketCAN the way a robot controller must (docs/robot-reference.md):

  - ROBOT_HEARTBEAT every 50 ms with the robot's state (1 ready, 2 moving while a motion runs);
  - ROBOT_COMMAND with AUTOSAR-profile-1-style E2E (CRC-8 0x1D, init 0, over the Data ID's low and
    high byte and bytes 1..7; counter 0..14): select strategy, tare, insert, stop;
  - every FT_MOTION acknowledged with ROBOT_MOTION_ACK (same sequence) after a configurable delay,
    or 'failed' on demand; a retry of an acknowledged motion is acknowledged again, not moved twice;
  - FT_MOTION and FT_STOP checked on reception (CRC and alive counter, as the board checks ours);
  - stops on FT_STOP and logs the run: motions, the stop reason by its DBC name, FT_FAULT codes,
    the FT_PROGRESS counts, the board's FT_HEARTBEAT protocol version and strategy.

It has no motion of its own: it prints what a robot would do with each FT_MOTION (primitive, step,
phase). Every frame is encoded and decoded from docs/ftskill.dbc (read by the small DBC reader
below: python3-cantools is not packaged for Debian 12, so the script needs python3-can only; the
test interop.robot.dbc_reader checks this reader against canmatrix).

  ftskill_robot.py --interface slcan --channel /dev/ttyACM0 --strategy 0 --json run.json
  ftskill_robot.py --interface socketcan --channel can0 --stop-after-motions 5

As a module:

  import can, ftskill_robot as fr
  dbc = fr.Dbc.read("docs/ftskill.dbc")
  plan = fr.Plan(strategy=0, stop_after_motions=5)
  with can.Bus(interface="slcan", channel="/dev/ttyACM0", bitrate=500000) as bus:
      log = fr.Robot(bus, dbc, node=1).run(plan)       # the same dict --json writes

Exit status: 0 the run went as planned (the board answered, the strategy was confirmed, an
insertion ended with FT_STOP); 1 it did not (the log's "result" says why); 2 a bad command line
(argparse names the option); 3 the DBC cannot be read; 4 the bus cannot be opened or the JSON
cannot be written.
"""
import argparse
import json
import os
import re
import sys
import time

__all__ = ["Dbc", "DbcError", "e2e_crc", "E2eCounter", "E2eCounterCheck", "Plan", "Robot", "main"]

DEFAULT_DBC = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "docs",
                                            "ftskill.dbc"))
DBC_NODE = 1  # the DBC lists node 1's identifiers (docs/can-protocol.md): base = id - 1


# --------------------------------------------------------------------------------------------
# The DBC: the subset docs/ftskill.dbc uses (little-endian signals, value tables, attributes).

class DbcError(Exception):
    pass


class Signal:
    def __init__(self, name, start, length, signed, factor, offset, minimum, maximum, unit, mux=None):
        self.name, self.start, self.length, self.signed = name, start, length, signed
        self.factor, self.offset, self.minimum, self.maximum, self.unit = factor, offset, minimum, maximum, unit
        self.values = {}  # raw -> name (VAL_)
        self.mux = mux    # None: always present; "M": the multiplexor; N: present when it holds N

    def extract(self, data):
        raw = int.from_bytes(bytes(data), "little") >> self.start & ((1 << self.length) - 1)
        if self.signed and raw >> (self.length - 1):
            raw -= 1 << self.length
        return raw

    def raw_range(self):
        lo, hi = (-(1 << (self.length - 1)), (1 << (self.length - 1)) - 1) if self.signed else (0, (1 << self.length) - 1)
        return lo, hi


class Message:
    def __init__(self, frame_id, name, dlc, sender):
        self.frame_id, self.name, self.dlc, self.sender = frame_id, name, dlc, sender
        self.signals = []
        self.attributes = {}
        self.comment = ""

    @property
    def base(self):
        return self.frame_id - DBC_NODE

    @property
    def e2e(self):
        """Protected (AUTOSAR profile 1 style) when the DBC gives it a Crc and a Counter."""
        names = {s.name for s in self.signals}
        return "Crc" in names and "Counter" in names

    def signal(self, name):
        for s in self.signals:
            if s.name == name:
                return s
        raise DbcError("%s has no signal %s" % (self.name, name))

    def lengths(self):
        """The DLCs a receiver takes: the DBC's, and VersionOneLength where the DBC gives one."""
        n = {self.dlc}
        if self.attributes.get("VersionOneLength"):
            n.add(int(self.attributes["VersionOneLength"]))
        return n

    def multiplexor(self):
        return next((s for s in self.signals if s.mux == "M"), None)

    def present(self, s, mux_value):
        """Whether signal s is in a frame whose multiplexor holds mux_value (simple multiplexing)."""
        return not isinstance(s.mux, int) or s.mux == mux_value

    def encode(self, raw):
        """Bytes from raw signal values (missing signals: 0). ValueError names a value out of range."""
        unknown = set(raw) - {s.name for s in self.signals}
        if unknown:
            raise ValueError("%s has no signal %s" % (self.name, ", ".join(sorted(unknown))))
        mux = self.multiplexor()
        mux_value = int(raw.get(mux.name, 0)) if mux else None
        word = 0
        for s in self.signals:
            if not self.present(s, mux_value):
                continue
            v = int(raw.get(s.name, 0))
            lo, hi = s.raw_range()
            phys = v * s.factor + s.offset
            if not lo <= v <= hi or not (s.minimum - 1e-9 <= phys <= s.maximum + 1e-9 or s.minimum == s.maximum):
                raise ValueError("%s.%s = %d is outside [%g, %g]" % (self.name, s.name, v, s.minimum, s.maximum))
            word |= (v & ((1 << s.length) - 1)) << s.start
        return word.to_bytes(self.dlc, "little")

    def decode(self, data):
        """Raw values of the signals that lie inside data (a version-1 FT_HEARTBEAT has 4 bytes)."""
        mux = self.multiplexor()
        mux_value = mux.extract(data) if mux and mux.start + mux.length <= 8 * len(data) else None
        return {s.name: s.extract(data) for s in self.signals
                if s.start + s.length <= 8 * len(data) and self.present(s, mux_value)}


class Dbc:
    """Messages of a DBC file by name and by base identifier (id = base + node id)."""

    _bo = re.compile(r"^BO_\s+(\d+)\s+(\w+)\s*:\s*(\d+)\s+(\w+)")
    _sg = re.compile(r'^SG_\s+(\w+)\s*(\S*)\s*:\s*(\d+)\|(\d+)@([01])([+-])\s*\(([^,]+),([^)]+)\)\s*'
                     r'\[([^|]+)\|([^\]]+)\]\s*"([^"]*)"')
    _val = re.compile(r'^VAL_\s+(\d+)\s+(\w+)\s+(.*);\s*$')
    _ba = re.compile(r'^BA_\s+"(\w+)"\s+BO_\s+(\d+)\s+([^;]+);')
    _cm = re.compile(r'^CM_\s+BO_\s+(\d+)\s+"([^"]*)"')

    def __init__(self):
        self.version = ""
        self.by_name = {}
        self.by_base = {}

    @classmethod
    def read(cls, path):
        try:
            with open(path, encoding="utf-8") as f:
                text = f.read()
        except OSError as e:
            raise DbcError("cannot read %s: %s" % (path, e.strerror))
        return cls.parse(text, path)

    @classmethod
    def parse(cls, text, where="DBC"):
        db = cls()
        by_id = {}
        current = None
        for no, line in enumerate(text.splitlines(), 1):
            s = line.strip()
            if s.startswith("VERSION"):
                db.version = s.split('"')[1] if '"' in s else ""
                continue
            m = cls._bo.match(s)
            if m:
                current = Message(int(m.group(1)), m.group(2), int(m.group(3)), m.group(4))
                by_id[current.frame_id] = current
                continue
            m = cls._sg.match(s)
            if m:
                if current is None:
                    raise DbcError("%s:%d: a signal outside a message" % (where, no))
                marker, mux = m.group(2), None
                if marker == "M":
                    mux = "M"
                elif re.match(r"^m\d+$", marker or ""):
                    mux = int(marker[1:])
                elif marker:
                    raise DbcError("%s:%d: extended multiplexing (%s) of %s: not supported" % (where, no, marker, m.group(1)))
                if m.group(5) != "1":
                    raise DbcError("%s:%d: %s is big-endian: the ftskill DBC is little-endian only" %
                                   (where, no, m.group(1)))
                current.signals.append(Signal(m.group(1), int(m.group(3)), int(m.group(4)), m.group(6) == "-",
                                              float(m.group(7)), float(m.group(8)), float(m.group(9)),
                                              float(m.group(10)), m.group(11), mux))
                continue
            if s.startswith("SG_"):
                raise DbcError("%s:%d: cannot read the signal line" % (where, no))
            if s:
                current = None  # a message's signals follow its BO_ line
            m = cls._val.match(s)
            if m:
                msg = by_id.get(int(m.group(1)))
                if msg is None:
                    raise DbcError("%s:%d: VAL_ for unknown message %s" % (where, no, m.group(1)))
                sig = msg.signal(m.group(2))
                for raw, name in re.findall(r'(-?\d+)\s+"([^"]*)"', m.group(3)):
                    sig.values[int(raw)] = name
                continue
            m = cls._ba.match(s)
            if m and int(m.group(2)) in by_id:
                by_id[int(m.group(2))].attributes[m.group(1)] = m.group(3).strip().strip('"')
                continue
            m = cls._cm.match(s)
            if m and int(m.group(1)) in by_id:
                by_id[int(m.group(1))].comment = m.group(2)
        if not by_id:
            raise DbcError("%s: no message (BO_) found" % where)
        for msg in by_id.values():
            db.by_name[msg.name] = msg
            db.by_base[msg.base] = msg
        return db

    def message(self, name):
        try:
            return self.by_name[name]
        except KeyError:
            raise DbcError("the DBC has no message %s" % name)

    def identify(self, frame_id, node):
        """The message a frame of this node carries, or None (another node, a foreign frame)."""
        return self.by_base.get(frame_id - node)

    def value_name(self, message, signal, raw):
        """The DBC's name of a coded value (VAL_), as docs/can-protocol.md spells it; else 'code N'."""
        return self.message(message).signal(signal).values.get(raw, "code %d" % raw)

    def value_of(self, message, signal, name):
        for raw, text in self.message(message).signal(signal).values.items():
            if text == name:
                return raw
        raise DbcError("%s.%s has no value named '%s'" % (message, signal, name))


# --------------------------------------------------------------------------------------------
# E2E, AUTOSAR profile 1 style (docs/can-protocol.md, "E2E protection"; firmware/proto/e2e.hpp).

def e2e_crc(data_id, data):
    """CRC-8 SAE J1850 (0x1D), init 0x00, no final XOR, over Data ID low, high, then data[1:]."""
    crc = 0
    for b in bytes([data_id & 0xFF, (data_id >> 8) & 0xFF]) + bytes(data[1:]):
        crc ^= b
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1D) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc


def e2e_check_vectors():
    """The profile 1 check vector of the protocol page: [(what, got, want)]."""
    out = []
    for counter, want in ((0, 0xCC), (1, 0x91)):
        data = bytearray(8)
        data[1] = counter
        out.append(("Data ID 0x123, zeros, counter %d" % counter, e2e_crc(0x123, data), want))
    return out


class E2eCounter:
    """Sender side: 0, 1, ..., 14, 0, ..."""

    def __init__(self):
        self.value = 0

    def next(self):
        c = self.value
        self.value = 0 if c == 14 else c + 1
        return c


class E2eCounterCheck:
    """Receiver side, as the board checks our commands: delta = (counter - last accepted) mod 15;
    the first frame is accepted, 0 is 'repeated', 1..max_delta 'ok' (delta > 1: 'ok, some lost'),
    anything else 'wrong sequence'; after sync_frames refused frames whose counters follow each
    other the next in-order one re-synchronises ('resync')."""

    ACCEPTED = ("initial", "ok", "ok, some lost", "resync")

    def __init__(self, max_delta=3, sync_frames=2):
        self.max_delta, self.sync_frames = max_delta, sync_frames
        self.reset()

    def reset(self):
        self.has_reference, self.last, self.last_seen, self.sync_run = False, 0, 0, 0

    def check(self, counter):
        if not self.has_reference:
            self.has_reference, self.last, self.sync_run = True, counter, 0
            return "initial"
        delta = (counter + 15 - self.last) % 15
        if 1 <= delta <= self.max_delta:
            self.last, self.sync_run = counter, 0
            return "ok" if delta == 1 else "ok, some lost"
        follows = self.sync_run > 0 and counter == (self.last_seen + 1) % 15
        self.sync_run = self.sync_run + 1 if follows else 1
        self.last_seen = counter
        if self.sync_run > self.sync_frames:
            self.last, self.sync_run = counter, 0
            return "resync"
        return "repeated" if delta == 0 else "wrong sequence"


# --------------------------------------------------------------------------------------------
# What a robot would do with a motion (docs/can-protocol.md, FT_MOTION).

_AXES = {"X": "X", "Y": "Y", "Z": "Z"}


def describe_motion(primitive, step):
    """'moves the tool 0.100 mm along -Z', 'rotates the tool 0.100 deg about +Z', ..."""
    if primitive.startswith("Rz"):
        return "rotates the tool %.3f deg about %sZ" % (step / 1000.0, primitive[2])
    parts = re.findall(r"([XYZ])([+-])", primitive)
    if not parts:
        return "does nothing (unknown primitive %s)" % primitive
    axes = " and ".join("%s%s" % (sign, _AXES[axis]) for axis, sign in parts)
    return "moves the tool %.3f mm along %s" % (step / 1000.0, axes)


# --------------------------------------------------------------------------------------------
# The run.

class Plan:
    """What the robot does in one run. Motion indices are 1-based, in the order of arrival."""

    def __init__(self, strategy=None, tare=True, tare_ms=400, insert=True, insert_option=0, depth_um=0,
                 ack_delay_ms=20.0, fail_motions=(), ignore_motions=(), stop_after_motions=None,
                 heartbeat_off_after_motions=None, heartbeat_period_ms=50.0, duration_s=30.0,
                 board_timeout_s=3.0, select_timeout_s=1.0, tail_ms=300, settle_ms=150):
        self.strategy, self.tare, self.tare_ms = strategy, tare, tare_ms
        self.insert, self.insert_option, self.depth_um = insert, insert_option, depth_um
        self.ack_delay_ms, self.fail_motions, self.ignore_motions = ack_delay_ms, set(fail_motions), set(ignore_motions)
        self.stop_after_motions, self.heartbeat_off_after_motions = stop_after_motions, heartbeat_off_after_motions
        self.heartbeat_period_ms, self.duration_s, self.board_timeout_s = heartbeat_period_ms, duration_s, board_timeout_s
        self.select_timeout_s, self.tail_ms, self.settle_ms = select_timeout_s, tail_ms, settle_ms


class RunFailed(Exception):
    pass


class Robot:
    """The robot's end of the link on a python-can bus. One caller; run() owns the bus while it runs."""

    def __init__(self, bus, dbc, node=1, out=None, clock=time.monotonic):
        if not 1 <= node <= 15:
            raise ValueError("node id %d: expected 1..15" % node)
        self.bus, self.dbc, self.node, self.clock = bus, dbc, node, clock
        self.out = out if out is not None else (lambda line: print(line, flush=True))
        self.command_counter = E2eCounter()
        self.checks = {m.name: E2eCounterCheck() for m in dbc.by_name.values() if m.e2e and m.sender != "ROBOT"}
        self.alive = 0
        self.heartbeat_on = True
        self.state = "ready"
        self.t0 = clock()
        self.log = self._new_log()

    # -- sending ---------------------------------------------------------------------------

    def _frame_id(self, name):
        return self.dbc.message(name).base + self.node

    def send(self, name, **raw):
        """Encode and send one robot frame; E2E messages get their counter and CRC here."""
        import can
        msg = self.dbc.message(name)
        fid = self._frame_id(name)
        if msg.e2e:
            raw["Counter"] = self.command_counter.next() if name == "ROBOT_COMMAND" else raw.get("Counter", 0)
            raw["Crc"] = 0
        data = bytearray(msg.encode(raw))
        if msg.e2e:
            data[0] = e2e_crc(fid, data)
        self.bus.send(can.Message(arbitration_id=fid, data=bytes(data), is_extended_id=False))
        self.log["frames_sent"][name] = self.log["frames_sent"].get(name, 0) + 1
        return bytes(data)

    def command(self, name, option=0, argument=0):
        """ROBOT_COMMAND by its DBC name ('select strategy', 'tare', 'insert', 'stop', ...)."""
        code = self.dbc.value_of("ROBOT_COMMAND", "Command", name)
        self.send("ROBOT_COMMAND", Command=code, Option=option, Argument=argument)
        self.log["commands"].append({"t": self.now(), "command": name, "option": option, "argument": argument})
        self.say("command %s option=%d argument=%d" % (name, option, argument))

    def heartbeat(self):
        state = self.dbc.value_of("ROBOT_HEARTBEAT", "RobotState", self.state)
        self.send("ROBOT_HEARTBEAT", RobotState=state, Alive=self.alive)
        self.alive = (self.alive + 1) & 0xFF
        self.log["heartbeats_sent"] += 1

    def ack(self, sequence, result):
        self.send("ROBOT_MOTION_ACK", Sequence=sequence,
                  Result=self.dbc.value_of("ROBOT_MOTION_ACK", "Result", result))

    # -- helpers ---------------------------------------------------------------------------

    def now(self):
        return round(self.clock() - self.t0, 4)

    def say(self, text):
        if self.out:
            self.out("%8.3f %s" % (self.now(), text))

    def _new_log(self):
        return {
            "node": self.node, "dbc_version": self.dbc.version,
            "board": {"heartbeats": 0, "protocol_version": None, "strategy": None, "strategy_id": None,
                      "nmt_state": None, "mode": None, "monitors": None, "configuration": None, "uptime_s": None},
            "strategy": {"requested": None, "selected": None, "reported": None},
            "tare": {"sent": False, "waited_ms": 0},
            "insert": None,
            "commands": [], "motions": [],
            "motions_received": 0, "motions_acknowledged": 0, "motions_failed": 0, "motions_ignored": 0,
            "retries": 0, "retries_reacknowledged": 0,
            "e2e": {"all_ok": True},
            "stop": None, "stops": [], "faults": [],
            "progress": {"frames": 0, "refused": 0, "motions": None, "alignment_motions": None,
                         "patterns_learned": None, "z_minus_motions": None},
            "status": {"frames": 0, "mode": None, "modes_seen": [], "zone": None, "fault_bits": 0},
            "wrench": {"force_frames": 0, "torque_frames": 0, "last_force_n": None, "last_torque_nm": None},
            "frames_received": {}, "frames_sent": {}, "refused": {}, "foreign_frames": 0,
            "heartbeats_sent": 0, "heartbeat_stopped_at": None,
            "result": None, "ok": False,
        }

    def _refuse(self, what):
        self.log["refused"][what] = self.log["refused"].get(what, 0) + 1

    def _e2e(self, name, kind):
        e = self.log["e2e"].setdefault(name, {"ok": 0, "bad_crc": 0, "repeated": 0, "wrong_sequence": 0, "lost": 0})
        if kind in e:
            e[kind] += 1
        if kind in ("bad_crc", "repeated", "wrong_sequence"):
            self.log["e2e"]["all_ok"] = False

    # -- receiving -------------------------------------------------------------------------

    def receive(self, frame):
        """Check and decode one received frame; returns (message name, raw fields) or None."""
        if frame.is_extended_id or frame.is_remote_frame or getattr(frame, "is_error_frame", False):
            self._refuse("extended, remote or error frame")
            return None
        msg = self.dbc.identify(frame.arbitration_id, self.node)
        if msg is None:
            self.log["foreign_frames"] += 1
            return None
        if msg.sender == "ROBOT":  # another robot on our node id, or our own frame echoed
            self._refuse("robot frame on the bus")
            return None
        data = bytes(frame.data)
        if len(data) not in msg.lengths():
            self._refuse("%s length %d" % (msg.name, len(data)))
            return None
        if msg.e2e:
            if e2e_crc(frame.arbitration_id, data) != data[0] or data[1] >> 4:
                self._e2e(msg.name, "bad_crc")
                self.say("REFUSED %s: CRC does not match" % msg.name)
                return None
            verdict = self.checks[msg.name].check(data[1] & 0x0F) if data[1] & 0x0F <= 14 else "wrong sequence"
            if verdict not in E2eCounterCheck.ACCEPTED:
                self._e2e(msg.name, verdict.replace(" ", "_"))
                self.say("REFUSED %s: counter %d %s" % (msg.name, data[1] & 0x0F, verdict))
                return None
            self._e2e(msg.name, "lost" if verdict == "ok, some lost" else "ok")
        fields = msg.decode(data)
        # A motion the robot cannot name is not executed (docs/can-protocol.md: anything else is
        # refused). Other frames keep an unknown code as 'code N': a stop is a stop whatever its reason.
        if msg.name == "FT_MOTION":
            for s in msg.signals:
                if s.values and fields[s.name] not in s.values:
                    self._refuse("%s.%s = %d" % (msg.name, s.name, fields[s.name]))
                    return None
        self.log["frames_received"][msg.name] = self.log["frames_received"].get(msg.name, 0) + 1
        return msg.name, fields

    def _on_board_heartbeat(self, f, dlc):
        b = self.log["board"]
        first = b["heartbeats"] == 0
        b["heartbeats"] += 1
        version = f["ProtocolVersion"] if dlc == 8 and "ProtocolVersion" in f else 1
        name = lambda sig, raw: self.dbc.value_name("FT_HEARTBEAT", sig, raw)
        b.update(protocol_version=version, nmt_state=name("NmtState", f["NmtState"]), mode=name("Mode", f["Mode"]),
                 uptime_s=f["UptimeS"])
        if version >= 2:
            b.update(strategy_id=f["Strategy"], strategy=name("Strategy", f["Strategy"]), monitors=f["Monitors"],
                     configuration=name("Configuration", f["Configuration"]))
        if first:
            self.say("board heartbeat: protocol version %d, %s, mode %s%s" % (
                version, b["nmt_state"], b["mode"],
                ", strategy %s, configuration %s" % (b["strategy"], b["configuration"]) if version >= 2 else ""))

    # -- the loop --------------------------------------------------------------------------

    def _pump(self, until, handle=None):
        """Receive until `until` (clock time), keeping the heartbeat and due acks going. `handle`
        gets (name, fields, dlc); a True return ends the wait early."""
        while True:
            t = self.clock()
            if self.heartbeat_on and t >= self._next_hb:
                self.heartbeat()
                self._next_hb = max(self._next_hb + self._hb_period, t + self._hb_period / 2)
            self._send_due_acks(t)
            if t >= until:
                return False
            wake = min(until, self._next_hb if self.heartbeat_on else until,
                       min((a[0] for a in self._pending), default=until))
            frame = self.bus.recv(timeout=max(0.0, min(wake - t, 0.02)))
            if frame is None:
                continue
            got = self.receive(frame)
            if got is None:
                continue
            name, fields = got
            if self._common(name, fields, len(frame.data)):
                continue
            if handle is not None and handle(name, fields, len(frame.data)):
                return True

    def _common(self, name, f, dlc):
        """Frames handled the same way in every phase. True when nothing more is to be done."""
        log = self.log
        if name == "FT_HEARTBEAT":
            self._on_board_heartbeat(f, dlc)
            return False
        if name == "FT_MOTION":
            self._on_motion(f)
            return False
        if name == "FT_STOP":
            self._on_stop(f)
            return False
        if name == "FT_FAULT":
            code = self.dbc.value_name("FT_FAULT", "FaultCode", f["FaultCode"])
            log["faults"].append({"t": self.now(), "code": f["FaultCode"], "name": code,
                                  "emcy": "0x%04X" % f["EmcyCode"], "error_register": f["ErrorRegister"],
                                  "data": f["FaultData"]})
            self.say("FT_FAULT %s (EMCY 0x%04X, data %d)" % (code, f["EmcyCode"], f["FaultData"]))
            return False
        if name == "FT_STATUS":
            s = log["status"]
            s["frames"] += 1
            mode = self.dbc.value_name("FT_STATUS", "Mode", f["Mode"])
            if mode != s["mode"]:
                s["modes_seen"].append(mode)
            s.update(mode=mode, zone=self.dbc.value_name("FT_STATUS", "Zone", f["Zone"]), progress_pct=f["Progress"] * 0.5,
                     pkb_entries=f["PkbCount"], ekb_categories=f["EkbCount"], fault_bits=f["FaultBits"])
            return True
        if name == "FT_PROGRESS":
            p = log["progress"]
            if f["Motions"] != f["AlignmentMotions"] + f["ZMinusMotions"]:
                p["refused"] += 1  # docs/can-protocol.md: motions = alignment + Z-, else refused
                return True
            p["frames"] += 1
            p.update(motions=f["Motions"], alignment_motions=f["AlignmentMotions"],
                     patterns_learned=f["PatternsLearned"], z_minus_motions=f["ZMinusMotions"])
            return True
        if name in ("FT_WRENCH_FORCE", "FT_WRENCH_TORQUE"):
            w = log["wrench"]
            msg = self.dbc.message(name)
            axes = [s for s in msg.signals if s.name != "Sample"]
            values = [round(f[s.name] * s.factor + s.offset, 3) for s in axes]
            if name == "FT_WRENCH_FORCE":
                w["force_frames"] += 1
                w["last_force_n"] = values
            else:
                w["torque_frames"] += 1
                w["last_torque_nm"] = values
            return True
        return False

    def _on_motion(self, f):
        log = self.log
        seq = f["Sequence"]
        primitive = self.dbc.value_name("FT_MOTION", "Primitive", f["Primitive"])
        phase = self.dbc.value_name("FT_MOTION", "Phase", f["Phase"])
        if self._stopped:
            self._refuse("FT_MOTION after FT_STOP")  # silence until our next command
            return
        pending = next((p for p in self._pending if p[1] == seq), None)
        if pending is not None:  # a retry of the motion we are executing: ack when it is done
            log["retries"] += 1
            return
        if self._last_done is not None and self._last_done[0] == seq:
            # A retry of the motion we already made (our ack was lost or late): ack again, do not move.
            log["retries"] += 1
            if self._last_done[1] is not None:
                log["retries_reacknowledged"] += 1
                self.ack(seq, self._last_done[1])
                self.say("motion %d again (a retry): acknowledged again (%s), not moved twice" % (seq, self._last_done[1]))
            return
        if self._pending:  # one motion at a time: a new one while one runs is refused
            self.ack(seq, "failed")
            log["motions_failed"] += 1
            self.say("motion %d while %d runs: failed" % (seq, self._pending[0][1]))
            return
        log["motions_received"] += 1
        index = log["motions_received"]
        record = {"index": index, "t": self.now(), "sequence": seq, "primitive": primitive, "phase": phase,
                  "step": f["Step"], "ack": None}
        log["motions"].append(record)
        what = describe_motion(primitive, f["Step"])
        unit = "mdeg" if primitive.startswith("Rz") else "um"
        if index in self._plan.ignore_motions:
            record["ack"] = "none"
            log["motions_ignored"] += 1
            self._last_done = (seq, None)
            self.say("motion %d: %s %d %s (%s): not acknowledged (as asked)" % (seq, primitive, f["Step"], unit, phase))
            return
        result = "failed" if index in self._plan.fail_motions else "done"
        self.state = "moving"
        self._pending.append((self.clock() + self._plan.ack_delay_ms / 1000.0, seq, result, record))
        self.say("motion %d: %s %d %s (%s): the robot %s" % (seq, primitive, f["Step"], unit, phase, what))

    def _send_due_acks(self, t):
        while self._pending and self._pending[0][0] <= t:
            _, seq, result, record = self._pending.pop(0)
            self.ack(seq, result)
            record["ack"] = result
            self._last_done = (seq, result)
            self.log["motions_acknowledged"] += 1
            if result == "failed":
                self.log["motions_failed"] += 1
            self.state = "ready"
            self.say("ack %d %s" % (seq, result))
            n = self.log["motions_acknowledged"]
            if self._plan.stop_after_motions is not None and n == self._plan.stop_after_motions and not self._stopped:
                self.command("stop")
            if self._plan.heartbeat_off_after_motions is not None and n == self._plan.heartbeat_off_after_motions:
                self.heartbeat_on = False
                self.log["heartbeat_stopped_at"] = self.now()
                self.say("heartbeat off (as asked): the board must stop within its supervision time")

    def _on_stop(self, f):
        reason = self.dbc.value_name("FT_STOP", "Reason", f["Reason"])
        code = self.dbc.value_name("FT_STOP", "FaultCode", f["FaultCode"])
        stop = {"t": self.now(), "reason": reason, "reason_code": f["Reason"], "fault_code": code,
                "last_sequence": f["LastSequence"]}
        self.log["stops"].append(stop)
        self.log["stop"] = stop
        self._stopped = True
        if self._pending:  # stop now: the move in progress ends where it is, it is not acknowledged
            for _, seq, _, record in self._pending:
                record["ack"] = "stopped"
            self._pending.clear()
        self.state = "ready"
        self.say("FT_STOP %s (fault code %s, last motion %d): the robot stops" % (reason, code, f["LastSequence"]))

    def run(self, plan):
        """One run of `plan`; returns the log (also when it fails: 'result' says why)."""
        self._plan = plan
        self._hb_period = plan.heartbeat_period_ms / 1000.0
        self._next_hb = self.clock()
        self._pending = []
        self._last_done = None
        self._stopped = False
        self.t0 = self.clock()
        log = self.log = self._new_log()
        try:
            self._run(plan)
            log["ok"] = True
            log["result"] = "ok"
        except RunFailed as e:
            log["result"] = str(e)
            self.say("FAILED: %s" % e)
        p = log["progress"]
        self.say("end: %s; motions %d received, %d acknowledged; stop %s; FT_PROGRESS motions=%s alignment=%s "
                 "z_minus=%s patterns=%s" % (log["result"], log["motions_received"], log["motions_acknowledged"],
                                              log["stop"]["reason"] if log["stop"] else "none", p["motions"],
                                              p["alignment_motions"], p["z_minus_motions"], p["patterns_learned"]))
        return log

    def _run(self, plan):
        log = self.log
        deadline = self.clock() + plan.duration_s
        # 1. The board: its heartbeat says it is there and which protocol version it speaks.
        if not self._pump(self.clock() + plan.board_timeout_s, lambda n, f, d: log["board"]["heartbeats"] > 0) \
                and log["board"]["heartbeats"] == 0:
            raise RunFailed("no FT_HEARTBEAT from node %d within %.1f s" % (self.node, plan.board_timeout_s))
        self._pump(self.clock() + plan.settle_ms / 1000.0)  # the board has armed its heartbeat supervision
        # 2. Strategy selection (version 2 only): confirmed by the board's heartbeat.
        if plan.strategy is not None:
            s = log["strategy"]
            s["requested"] = plan.strategy
            s["requested_name"] = self.dbc.value_name("FT_HEARTBEAT", "Strategy", plan.strategy)
            if log["board"]["protocol_version"] < 2:
                if plan.strategy != 0:
                    raise RunFailed("a version-1 board runs the neural network controller only; it has no strategy "
                                    "selection")
                s["selected"] = True
                s["reported"] = None
                self.say("version-1 board: strategy 0 is the only one, nothing to select")
            else:
                self.command("select strategy", option=plan.strategy)
                sent = self.clock()
                hb = [log["board"]["heartbeats"]]
                confirmed = self._pump(sent + plan.select_timeout_s,
                                       lambda n, f, d: n == "FT_HEARTBEAT" and log["board"]["heartbeats"] > hb[0] + 1
                                       and log["board"]["strategy_id"] == plan.strategy)
                s["reported"] = log["board"]["strategy"]
                s["reported_id"] = log["board"]["strategy_id"]
                s["selected"] = confirmed
                if not confirmed:
                    raise RunFailed("strategy %d (%s) not confirmed: FT_HEARTBEAT reports %s" % (
                        plan.strategy, s["requested_name"], log["board"]["strategy"]))
                self.say("strategy %s confirmed by FT_HEARTBEAT" % s["reported"])
        # 3. Tare, holding still (the board reports neither the tare nor a refusal on the bus).
        if plan.tare:
            self.command("tare")
            log["tare"] = {"sent": True, "waited_ms": plan.tare_ms}
            self._pump(self.clock() + plan.tare_ms / 1000.0)
        if not plan.insert:
            return
        # 4. The insertion: motions are acknowledged in _common until FT_STOP.
        self._stopped = False
        log["insert"] = {"option": plan.insert_option,
                         "option_name": ("detect chamfer", "chamfered", "chamferless")[plan.insert_option],
                         "depth_um": plan.depth_um, "t": None}
        self.command("insert", option=plan.insert_option, argument=plan.depth_um)
        log["insert"]["t"] = self.now()
        self._pump(deadline, lambda n, f, d: n == "FT_STOP")
        if not self._stopped:
            self.command("stop")
            self._pump(self.clock() + 1.0, lambda n, f, d: n == "FT_STOP")
            if not self._stopped:
                raise RunFailed("no FT_STOP within %.1f s of the insert command, nor after a stop command" %
                                plan.duration_s)
            log["stop"]["after_duration"] = True
        # 5. The status pair behind the stop (final FT_PROGRESS counts) and the FT_FAULT, if any.
        self._pump(self.clock() + plan.tail_ms / 1000.0)


# --------------------------------------------------------------------------------------------
# Command line.

SLCAN_BITRATES = (10000, 20000, 50000, 100000, 125000, 250000, 500000, 800000, 1000000)


def _ranged(lo, hi, kind=int):
    def parse(text):
        try:
            v = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError("'%s' is not a number" % text)
        if not lo <= v <= hi:
            raise argparse.ArgumentTypeError("%s is outside %s..%s" % (text, lo, hi))
        return v
    return parse


def parser():
    ap = argparse.ArgumentParser(
        prog="ftskill_robot.py",
        description="The robot controller's end of the ftskill CAN protocol (docs/robot-reference.md): heartbeat, "
                    "E2E commands, strategy selection, tare, insertion, motion acknowledgements; logs the run.",
        epilog="Exit status: 0 the run went as planned, 1 it did not (the log says why), 2 bad command line, "
               "3 unreadable DBC, 4 bus or JSON file cannot be opened.")
    bus = ap.add_argument_group("bus")
    bus.add_argument("--interface", choices=("slcan", "socketcan"),
                     help="python-can interface: slcan (a USB SLCAN adapter or a pty) or socketcan")
    bus.add_argument("--channel", help="slcan: the serial device or pty (/dev/ttyACM0); socketcan: the interface (can0)")
    bus.add_argument("--bitrate", type=int, choices=SLCAN_BITRATES, default=500000, metavar="BIT/S",
                     help="CAN bit rate the SLCAN adapter is set to (500000 or 1000000 on an ftskill bus; "
                          "socketcan: set with ip link) (default %(default)s)")
    bus.add_argument("--node", type=_ranged(1, 15), default=1, help="the board's node id 1..15 (default %(default)s)")
    bus.add_argument("--dbc", default=DEFAULT_DBC, help="the protocol's DBC (default: docs/ftskill.dbc of this tree)")
    run = ap.add_argument_group("what the robot does")
    run.add_argument("--strategy", type=_ranged(0, 255), metavar="ID",
                     help="select this strategy first (ROBOT_COMMAND select strategy, option = id; FT_HEARTBEAT must "
                          "report it): 0 neural network, 1 contact formation, 2 rigid impedance, 3 fuzzy stiffness, "
                          "4 stiffness policy")
    run.add_argument("--no-tare", action="store_true", help="do not send ROBOT_COMMAND tare before the insertion")
    run.add_argument("--tare-ms", type=_ranged(0, 60000), default=400,
                     help="time the robot holds still after the tare command (the board averages 256 samples, "
                          "0.26 s at 1 kHz) (default %(default)s)")
    run.add_argument("--no-insert", action="store_true",
                     help="only heartbeat, strategy selection and tare: no insert command")
    run.add_argument("--chamfer", choices=("detect", "chamfered", "chamferless"), default="detect",
                     help="insert option: detect the chamfer at first contact, or say which (default %(default)s)")
    run.add_argument("--depth-um", type=_ranged(0, 4294967295), default=0,
                     help="insertion target depth in micrometres, 0 = the board's configured depth (default 0)")
    run.add_argument("--ack-delay-ms", type=_ranged(0.0, 60000.0, float), default=20.0,
                     help="time the robot takes to execute a motion before ROBOT_MOTION_ACK; the board waits 200 ms "
                          "(3 retries) (default %(default)s)")
    run.add_argument("--fail-motion", type=_ranged(1, 1000000), action="append", default=[], metavar="N",
                     help="acknowledge the N-th motion 'failed' (repeatable)")
    run.add_argument("--ignore-motion", type=_ranged(1, 1000000), action="append", default=[], metavar="N",
                     help="never acknowledge the N-th motion: the board retries it, then stops with 'ack timeout'")
    run.add_argument("--stop-after-motions", type=_ranged(1, 1000000), metavar="N",
                     help="send ROBOT_COMMAND stop after acknowledging N motions")
    run.add_argument("--heartbeat-off-after-motions", type=_ranged(0, 1000000), metavar="N",
                     help="stop sending ROBOT_HEARTBEAT after acknowledging N motions (the board stops: "
                          "'heartbeat lost')")
    run.add_argument("--heartbeat-ms", type=_ranged(1.0, 1000.0, float), default=50.0,
                     help="ROBOT_HEARTBEAT period; the board's supervision time is 100 ms (default %(default)s)")
    run.add_argument("--duration", type=_ranged(0.1, 86400.0, float), default=30.0, metavar="SECONDS",
                     help="longest run; then the robot sends stop and waits 1 s for FT_STOP (default %(default)s)")
    run.add_argument("--board-timeout", type=_ranged(0.1, 600.0, float), default=3.0, metavar="SECONDS",
                     help="how long to wait for the board's first FT_HEARTBEAT (default %(default)s)")
    run.add_argument("--tail-ms", type=_ranged(0, 60000), default=300,
                     help="listening time after FT_STOP for the final FT_STATUS/FT_PROGRESS and FT_FAULT "
                          "(default %(default)s)")
    out = ap.add_argument_group("output")
    out.add_argument("--json", metavar="FILE", help="write the run's log as JSON to FILE")
    out.add_argument("--quiet", action="store_true", help="print only the last line")
    out.add_argument("--self-test", action="store_true",
                     help="check the E2E CRC against the protocol's check vector and read the DBC, then exit "
                          "(no bus)")
    return ap


def main(argv=None):
    ap = parser()
    a = ap.parse_args(argv)
    try:
        dbc = Dbc.read(a.dbc)
        for name in ("ROBOT_HEARTBEAT", "ROBOT_COMMAND", "ROBOT_MOTION_ACK", "FT_MOTION", "FT_STOP", "FT_HEARTBEAT"):
            dbc.message(name)
    except DbcError as e:
        print("ftskill_robot.py: --dbc: %s" % e, file=sys.stderr)
        return 3
    if a.self_test:
        bad = 0
        for what, got, want in e2e_check_vectors():
            print("e2e %s: 0x%02X (want 0x%02X) %s" % (what, got, want, "ok" if got == want else "WRONG"))
            bad += got != want
        print("dbc %s: %d messages, E2E on %s" % (dbc.version, len(dbc.by_name),
                                                  ", ".join(sorted(m.name for m in dbc.by_name.values() if m.e2e))))
        return 1 if bad else 0
    for opt, value in (("--interface", a.interface), ("--channel", a.channel)):
        if not value:
            ap.error("the following arguments are required: %s" % opt)
    if a.fail_motion and a.ignore_motion and set(a.fail_motion) & set(a.ignore_motion):
        ap.error("argument --ignore-motion: motion %d is also given to --fail-motion" %
                 min(set(a.fail_motion) & set(a.ignore_motion)))
    plan = Plan(strategy=a.strategy, tare=not a.no_tare, tare_ms=a.tare_ms, insert=not a.no_insert,
                insert_option=("detect", "chamfered", "chamferless").index(a.chamfer), depth_um=a.depth_um,
                ack_delay_ms=a.ack_delay_ms, fail_motions=a.fail_motion, ignore_motions=a.ignore_motion,
                stop_after_motions=a.stop_after_motions, heartbeat_off_after_motions=a.heartbeat_off_after_motions,
                heartbeat_period_ms=a.heartbeat_ms, duration_s=a.duration, board_timeout_s=a.board_timeout,
                tail_ms=a.tail_ms)
    try:
        import can
    except ImportError:
        print("ftskill_robot.py: python-can is missing (Debian: apt-get install python3-can python3-serial)",
              file=sys.stderr)
        return 4
    try:
        if a.interface == "slcan":
            bus = can.Bus(interface="slcan", channel=a.channel, bitrate=a.bitrate, sleep_after_open=0.05)
        else:
            bus = can.Bus(interface="socketcan", channel=a.channel)
    except Exception as e:  # python-can raises its own and OS errors
        print("ftskill_robot.py: --channel %s: cannot open the %s bus: %s" % (a.channel, a.interface, e),
              file=sys.stderr)
        return 4
    last = []
    printer = (lambda line: last.append(line)) if a.quiet else None
    try:
        robot = Robot(bus, dbc, node=a.node, out=printer)
        log = robot.run(plan)
    finally:
        bus.shutdown()
    if a.quiet and last:
        print(last[-1])
    log.update(interface=a.interface, channel=a.channel, bitrate=a.bitrate)
    if a.json:
        try:
            with open(a.json, "w") as f:
                json.dump(log, f, indent=1)
                f.write("\n")
        except OSError as e:
            print("ftskill_robot.py: --json: cannot write %s: %s" % (a.json, e.strerror), file=sys.stderr)
            return 4
    return 0 if log["ok"] else 1


if __name__ == "__main__":
    sys.exit(main())
