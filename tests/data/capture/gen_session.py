#!/usr/bin/python3
"""Writes a synthetic ftskill bus capture (candump log) of assembly sessions and, with --truth, what
an analyser must find in it. Written independently of the C++ analyser (its own CRC, its own
layouts from docs/can-protocol.md) so the two check each other.

  gen_session.py --insertions 3 --out s.log --truth s.json [--seed 1] [--node 1]
                 [--inject crc,gap,repeat,hbgap,errorframe,badlen,unknown] [--fail-every N]
"""
import argparse
import json
import math
import random
import sys

# CRC-8 SAE J1850 polynomial 0x1D, bitwise (no table), init 0, no final XOR (AUTOSAR E2E profile 1).
def crc8(data, crc=0):
    for b in data:
        crc ^= b
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1D) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc

PRIMS = ["X+", "X-", "Y+", "Y-", "Z+", "Z-", "Rz+", "Rz-", "X+Y+", "X+Y-", "X-Y+", "X-Y-"]
DIRS = [(1, 0), (-1, 0), (0, 1), (0, -1), (0, 0), (0, 0), (0, 0), (0, 0), (1, 1), (1, -1), (-1, 1), (-1, -1)]
ZONES = {1: "learning", 2: "recall", 3: "error recovery"}


class Bus:
    def __init__(self, out, node, iface="can0", direction=False):
        self.out = out
        self.node = node
        self.iface = iface
        self.direction = direction
        self.counters = {}
        self.frames = 0
        self.lines = []

    def put(self, t, can_id, data, rx=True):
        hexdata = "".join("%02X" % b for b in data)
        suffix = (" R" if rx else " T") if self.direction else ""
        self.lines.append("(%.6f) %s %03X#%s%s\n" % (t, self.iface, can_id, hexdata, suffix))
        self.frames += 1
        if len(self.lines) >= 8192:
            self.flush()

    def flush(self):
        self.out.write("".join(self.lines))
        self.lines = []

    def e2e(self, t, base, payload, corrupt=False, skip=0, repeat=False):
        can_id = base + self.node
        c = self.counters.get(base, -1)
        if not repeat:
            c = (c + 1 + skip) % 15
        self.counters[base] = c
        body = bytes([c]) + bytes(payload)
        crc = crc8(bytes([can_id & 0xFF, can_id >> 8]) + body)
        if corrupt:
            crc ^= 0x5A
        self.put(t, can_id, bytes([crc]) + body)


def s16(v):
    v = max(-32768, min(32767, int(round(v))))
    return (v & 0xFFFF).to_bytes(2, "little")


def u16(v):
    return (int(v) & 0xFFFF).to_bytes(2, "little")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--insertions", type=int, default=2)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--node", type=int, default=1)
    ap.add_argument("--out", default="-")
    ap.add_argument("--truth")
    ap.add_argument("--inject", default="")
    ap.add_argument("--fail-every", type=int, default=0, help="every Nth insertion ends in a force overload")
    ap.add_argument("--telemetry-hz", type=float, default=100.0)
    ap.add_argument("--start", type=float, default=1700000000.0)
    ap.add_argument("--direction", action="store_true", help="append R/T to every line")
    a = ap.parse_args()
    rnd = random.Random(a.seed)
    inject = set(x for x in a.inject.split(",") if x)
    out = sys.stdout if a.out == "-" else open(a.out, "w")
    bus = Bus(out, a.node, direction=a.direction)
    truth = {"insertions": [], "e2e": {"crc_failures": 0, "counter_gaps": 0, "frames_lost": 0, "repeats": 0},
             "heartbeat_gaps": 0, "error_frames": 0, "wrong_length": 0, "unknown_frames": 0, "faults": []}

    t = a.start
    events = []  # (time, kind, ...) merged and sorted per insertion
    ekb = 0
    sample = 0
    seq = 0
    uptime0 = t

    def periodic(t0, t1, robot_hb_skip=None):
        """Heartbeats of both sides in [t0, t1)."""
        ev = []
        k = math.ceil((t0 - a.start) / 0.05)
        while a.start + k * 0.05 < t1:
            tt = a.start + k * 0.05
            if robot_hb_skip is None or not (robot_hb_skip[0] <= tt < robot_hb_skip[1]):
                ev.append((tt + 0.0001, "rhb", k % 256))
            if k % 2 == 0:
                ev.append((tt + 0.0003, "bhb", int(tt - uptime0)))
            k += 1
        return ev

    for n in range(1, a.insertions + 1):
        fail = a.fail_every > 0 and n % a.fail_every == 0
        start = t
        ev = []
        ev.append((t, "cmd"))
        n_align = rnd.randint(12, 30)
        n_insert = 140 if not fail else rnd.randint(20, 60)
        motions = []
        x = y = 0
        for i in range(n_align):
            motions.append(rnd.choice([0, 1, 2, 3, 6, 7, 8, 9, 10, 11]))
        motions += [5] * n_insert
        tm = t + 0.1
        by_prim = [0] * 12
        learned = 0
        zone_changes = []
        zone = 0
        ack_lat = []
        react = []
        retries = 0
        for i, p in enumerate(motions):
            phase = 0 if i < n_align else 1
            # zone: alignment in learning or recall, insertion in recall
            new_zone = (1 if rnd.random() < 0.3 else 2) if phase == 0 else 2
            if new_zone != zone:
                zone_changes.append((tm - 0.001, new_zone))
                zone = new_zone
            if new_zone == 1:
                ekb += 1
                learned += 1
            seq = (seq + 1) & 0xFFFF
            by_prim[p] += 1
            step = 100
            dx, dy = DIRS[p]
            x += dx * step
            y += dy * step
            ev.append((tm, "motion", p, phase, step, seq))
            lat = 0.004 + rnd.random() * 0.006
            if n == 1 and i == 3 and "retry" in inject:
                ev.append((tm + 0.2, "motion", p, phase, step, seq))  # retry, same sequence
                retries += 1
                ev.append((tm + 0.2 + lat, "ack", seq, 0))
                ack_lat.append(lat)
                tm += 0.2
            else:
                ev.append((tm + lat, "ack", seq, 0))
                ack_lat.append(lat)
            tm += 0.05 + rnd.random() * 0.01
        end = tm
        # telemetry during the insertion: force grows with contact, peaks near the end
        period = 1.0 / a.telemetry_hz
        tt = start + 0.005
        peak_f = 0.0
        peak_m = 0.0
        sum_f = 0.0
        sum_m = 0.0
        nf = 0
        while tt < end:
            u = (tt - start) / (end - start)
            fx = 3.0 * math.sin(tt * 7.0) + rnd.gauss(0, 0.5)
            fy = 2.0 * math.cos(tt * 5.0) + rnd.gauss(0, 0.5)
            fz = -5.0 - 15.0 * u + rnd.gauss(0, 0.8)
            if fail and u > 0.9:
                fz = -45.0 - 10 * (u - 0.9)
            mx = 0.2 * math.sin(tt * 3.0)
            my = 0.15 * math.cos(tt * 2.0)
            mz = 0.05 * rnd.gauss(0, 1)
            fr = [int(round(v * 100)) for v in (fx, fy, fz)]
            mr = [int(round(v * 1000)) for v in (mx, my, mz)]
            ev.append((tt, "force", fr, sample))
            ev.append((tt + 0.0002, "torque", mr, sample))
            ftot = math.sqrt(sum((v / 100.0) ** 2 for v in fr))
            mtot = math.sqrt(sum((v / 1000.0) ** 2 for v in mr))
            peak_f = max(peak_f, ftot)
            peak_m = max(peak_m, mtot)
            sum_f += ftot
            sum_m += mtot
            nf += 1
            sample = (sample + 1) & 0xFFFF
            tt += period
        # status at 10 Hz
        ts = start + 0.02
        status_ev = []
        while ts < end:
            z = 0
            for (tz, zz) in zone_changes:
                if tz <= ts:
                    z = zz
            status_ev.append(ts)
            ts += 0.1
        zones_entered = {"learning": 0, "recall": 0, "error recovery": 0}
        # zone as the status frames report it (entries counted from the status stream)
        prev = None
        status_frames = []
        learned_seen = ekb - learned
        for ts in status_ev:
            z = 0
            e = ekb - learned
            for (tz, zz) in zone_changes:
                if tz <= ts:
                    z = zz
            # EKB count as of ts
            cnt = ekb - learned + sum(1 for (tm_, k, *rest) in ev if k == "motion" and tm_ <= ts and 0 == 0) * 0
            status_frames.append((ts, z))
            if z != prev and z in ZONES:
                zones_entered[ZONES[z]] += 1
            prev = z
        ekb_by_time = []
        # ekb increments at each learning-zone motion
        cur = ekb - learned
        learn_times = []
        zi = 0
        zone_at = 0
        mi = 0
        for item in ev:
            if item[1] == "motion":
                pass
        # recompute: learning motions are those whose zone (at motion time) is 1
        lt = []
        for (tz, zz) in zone_changes:
            pass
        motion_times = [it[0] for it in ev if it[1] == "motion"]
        zone_of_motion = []
        for mt in motion_times:
            z = 0
            for (tz, zz) in zone_changes:
                if tz <= mt:
                    z = zz
            zone_of_motion.append(z)
        cur = ekb - learned
        ekb_first = None
        ekb_last = None
        for ts, z in status_frames:
            c = cur + sum(1 for mt, zm in zip(motion_times, zone_of_motion) if zm == 1 and mt <= ts)
            if ekb_first is None:
                ekb_first = c
            ekb_last = c
            ev.append((ts, "status", 2, z, min(200, int(200 * (ts - start) / (end - start))), 12, c))
        learned_seen = (ekb_last - ekb_first) if ekb_first is not None else 0
        if fail:
            ev.append((end, "stop", 5, 5, seq))
            ev.append((end + 0.0005, "fault", 5, 2))
            outcome = "overload (force overload)"
            truth["faults"].append(5)
        else:
            ev.append((end, "stop", 1, 0, seq))
            outcome = "complete"
        ev.append((end + 0.05, "status_idle"))
        hb_skip = None
        if "hbgap" in inject and n == 1:
            hb_skip = (start + 1.0, start + 1.3)
            truth["heartbeat_gaps"] += 1
        ev += periodic(start - 0.2 if n == 1 else start, end + 0.3, hb_skip)
        ev.sort(key=lambda e: e[0])
        # injections on the first insertion
        for idx, item in enumerate(ev):
            tt = item[0]
            k = item[1]
            if k == "cmd":
                bus.e2e(tt, 0x0A0, [2, 0, 0, 0, 0, 0])
            elif k == "motion":
                _, _, p, phase, step, sq = item
                corrupt = skip = 0
                rep = False
                if n == 1 and "crc" in inject and sq % 1000 == 5 % 1000 and p is not None and idx % 1 == 0 and not truth.get("_crc"):
                    pass
                bus.e2e(tt, 0x100, [p, phase] + list(u16(step)) + list(u16(sq)))
            elif k == "ack":
                bus.put(tt, 0x110 + a.node, bytes(list(u16(item[2])) + [item[3], 0]))
            elif k == "force":
                bus.put(tt, 0x280 + a.node, b"".join(s16(v) for v in item[2]) + u16(item[3]))
            elif k == "torque":
                bus.put(tt, 0x290 + a.node, b"".join(s16(v) for v in item[2]) + u16(item[3]))
            elif k == "status":
                _, _, mode, z, prog, pkb, c = item
                bus.put(tt, 0x190 + a.node, bytes([mode, z, prog, pkb]) + u16(c) + u16(0))
            elif k == "status_idle":
                bus.put(tt, 0x190 + a.node, bytes([0, 0, 0, 12]) + u16(ekb) + u16(0))
            elif k == "stop":
                _, _, reason, code, sq = item
                bus.e2e(tt, 0x090, [reason, code] + list(u16(sq)) + [0, 0])
            elif k == "fault":
                _, _, code, axis = item
                bus.put(tt, 0x080 + a.node, u16(0xFF00) + bytes([0x80, code]) + axis.to_bytes(4, "little"))
            elif k == "rhb":
                bus.put(tt, 0x1A0 + a.node, bytes([2, item[2]]))
            elif k == "bhb":
                bus.put(tt, 0x700 + a.node, bytes([5, 2]) + u16(item[2]))
        truth["insertions"].append({
            "number": n, "outcome": outcome, "motions": len(motions), "alignment": n_align,
            "insertion": n_insert, "by_primitive": dict(zip(PRIMS, by_prim)), "patterns_learned": learned_seen,
            "zones_entered": zones_entered, "faults": [5] if fail else [], "force_peak": peak_f,
            "force_mean": sum_f / nf, "torque_peak": peak_m, "torque_mean": sum_m / nf,
            "x_mm": x / 1000.0, "y_mm": y / 1000.0, "retries": retries,
            "start": start, "end": end})
        t = end + 0.301

    # bus-level injections at the end of the capture, after the last insertion
    t += 0.01
    if "crc" in inject:
        bus.e2e(t, 0x100, [5, 1, 100, 0, 0, 0], corrupt=True)
        truth["e2e"]["crc_failures"] += 1
        t += 0.001
    if "gap" in inject:
        bus.e2e(t, 0x090, [0, 0, 0, 0, 0, 0], skip=2)
        truth["e2e"]["counter_gaps"] += 1
        truth["e2e"]["frames_lost"] += 2
        t += 0.001
    if "repeat" in inject:
        bus.e2e(t, 0x0A0, [4, 0, 0, 0, 0, 0])
        bus.e2e(t + 0.001, 0x0A0, [4, 0, 0, 0, 0, 0], repeat=True)
        truth["e2e"]["repeats"] += 1
        t += 0.002
    if "errorframe" in inject:
        bus.lines.append("(%.6f) can0 20000004#0004000000000000\n" % t)
        bus.lines.append("(%.6f) can0 20000040#0000000000000000\n" % (t + 0.001))
        truth["error_frames"] += 2
        t += 0.002
    if "badlen" in inject:
        bus.put(t, 0x280 + a.node, bytes([1, 2, 3]))
        truth["wrong_length"] += 1
        t += 0.001
    if "unknown" in inject:
        bus.put(t, 0x555, bytes([1]))
        bus.put(t + 0.001, 0x555, bytes([2]))
        truth["unknown_frames"] += 2
    bus.flush()
    if out is not sys.stdout:
        out.close()
    truth["frames"] = bus.frames + (2 if "errorframe" in inject else 0)
    if a.truth:
        with open(a.truth, "w") as f:
            json.dump(truth, f, indent=1)


if __name__ == "__main__":
    main()
