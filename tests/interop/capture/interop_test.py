#!/usr/bin/python3
"""Interop tests of `ftskill capture` against captures written by tools nobody here wrote.

  interop_test.py CASE FTSKILL WORKDIR
Cases:
  python_can_writer   python-can 4.1 reads a generated session and writes it again with its own
                      CanutilsLogWriter (direction suffixes), plus remote, extended, FD and error
                      frames; the report must match the session's truth and python-can's counts.
  asc_round_trip      can-utils log2asc then asc2log; the insertions must survive (times re-based).
  text2pcap           Wireshark's text2pcap makes pcap and pcapng (linktype 227) from a hex dump.
  tshark_converted    tshark -r LOG -w FILE.pcap / FILE.pcapng (tshark writes exported-PDU 252).
  tshark_fields       tshark -T fields -e can.id counts per identifier equal the report's counts.
  byte_orders         pcap LE/BE x us/ns and pcapng LE/BE written from the specifications.
  broken_files        hand-broken pcap/pcapng/log copies: exit 3, the problem named, frames kept.
  own_writers         `ftskill can demo` and `ftskill sim --capture` (candump and pcap).
  candump_screen      candump's screen format (candump_screen.py, can-utils' printing rules) with
                      -t none|a|A|d|z, -x, -a, -e: the same frames and insertions as the -L log.
  cooked_and_id_orders  pcap/pcapng of link types 113 and 276 and 227 with the id word in either
                      byte order: the truth, and tshark's per-id counts (Wireshark reads cooked CAN
                      in host order, 227 in network order or host order with can.byte_swap).
  bus_dbc_canmatrix   the cell's other nodes (tests/data/capture/bus: vehicle-style Motorola,
                      multiplexed UDS and I/O pages, J1939, a motor drive's floats, CAN FD) mixed
                      into a session (bus_frames.py): every decoded frame in the per-message CSV
                      files equals canmatrix's decoding; counts, DLC errors, clashes; ours unchanged.
Every case generates its session with tests/data/capture/gen_session.py.
"""
import collections
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", "..", ".."))
GEN = os.path.join(ROOT, "tests", "data", "capture", "gen_session.py")
TO_PCAP = os.path.join(HERE, "log_to_pcap.py")
TO_SCREEN = os.path.join(HERE, "candump_screen.py")
BUS_FRAMES = os.path.join(HERE, "bus_frames.py")
BUS_DBC = os.path.join(ROOT, "tests", "data", "capture", "bus")
COMPARE = os.path.join(HERE, "compare_truth.py")
PY = "/usr/bin/python3"


def run(cmd, ok=(0,), **kw):
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kw)
    if p.returncode not in ok:
        raise SystemExit("FAILED (%d): %s\n%s%s" % (p.returncode, " ".join(cmd), p.stdout, p.stderr))
    return p


def session(work, name, *extra):
    log = os.path.join(work, name + ".log")
    truth = os.path.join(work, name + ".truth.json")
    run([PY, GEN, "--out", log, "--truth", truth] + list(extra))
    return log, truth


def analyse(ftskill, work, path, ok=(0, 1)):
    out = os.path.join(work, os.path.basename(path) + ".json")
    p = run([ftskill, "capture", path, "--quiet", "--json", out], ok=ok)
    return json.load(open(out)), out, p


def compare(report_path, truth, *flags):
    p = run([PY, COMPARE, report_path, truth] + list(flags), ok=(0, 1))
    print(p.stdout)
    if p.returncode != 0:
        raise SystemExit("report differs from the truth")


def case_python_can_writer(ftskill, work):
    import can
    log, truth = session(work, "pc_src", "--insertions", "2", "--seed", "11", "--fail-every", "2")
    out = os.path.join(work, "pc_written.log")
    w = can.CanutilsLogWriter(out, channel="can0")
    n = 0
    last = 0.0
    for msg in can.CanutilsLogReader(log):
        w.on_message_received(msg)
        last = msg.timestamp
        n += 1
    extra = [
        can.Message(timestamp=last + 0.5, arbitration_id=0x123, is_remote_frame=True, dlc=4, is_extended_id=False),
        can.Message(timestamp=last + 0.6, arbitration_id=0x1ABCDEF0, data=[1, 2, 3], is_extended_id=True),
        can.Message(timestamp=last + 0.7, arbitration_id=0x124, is_fd=True, bitrate_switch=True, data=list(range(12)),
                    is_extended_id=False),
        can.Message(timestamp=last + 0.8, arbitration_id=0x4, is_error_frame=True, data=[0, 4, 0, 0, 0, 0, 0, 0]),
        can.Message(timestamp=last + 0.9, arbitration_id=0x7E5, data=[9], is_extended_id=False, is_rx=False),
    ]
    for m in extra:
        w.on_message_received(m)
    w.stop()
    rep, path, _ = analyse(ftskill, work, out)
    t = json.load(open(truth))
    t["frames"] += len(extra)
    t["unknown_frames"] += 4  # remote 0x123, extended, FD 0x124 and 0x7E5 are not in the DBC
    t["error_frames"] += 1
    t["heartbeat_gaps"] += 2  # both heartbeats are silent for the 0.9 s the extra frames add at the end
    fixed = os.path.join(work, "pc.truth.json")
    json.dump(t, open(fixed, "w"))
    compare(path, fixed)
    assert rep["frames"]["remote"] == 1, rep["frames"]
    assert rep["frames"]["fd"] == 1, rep["frames"]
    assert rep["errors"]["bus"].get("bus_error") == 1, rep["errors"]["bus"]
    counts = collections.Counter(m.arbitration_id for m in can.CanutilsLogReader(out) if not m.is_error_frame)
    for name, e in rep["by_name"].items():
        assert e["frames"] == counts.get(int(e["id"], 16), 0), (name, e["frames"], counts.get(int(e["id"], 16)))


def case_asc_round_trip(ftskill, work):
    log, truth = session(work, "asc_src", "--insertions", "2", "--seed", "12", "--fail-every", "2")
    asc = os.path.join(work, "round.asc")
    back = os.path.join(work, "round_back.log")
    run(["log2asc", "-I", log, "-O", asc, "can0"])
    run(["asc2log", "-I", asc, "-O", back])
    _, path, _ = analyse(ftskill, work, back)
    compare(path, truth, "--relative")


def case_text2pcap(ftskill, work):
    log, truth = session(work, "t2p_src", "--insertions", "2", "--seed", "13", "--fail-every", "2")
    dump = os.path.join(work, "t2p.txt")
    run([PY, TO_PCAP, log, dump, "--text2pcap"])
    for fmt in ("pcap", "pcapng"):
        out = os.path.join(work, "t2p." + fmt)
        run(["text2pcap", "-q", "-F", fmt, "-l", "227", "-t", "%s.%f", dump, out])
        rep, path, _ = analyse(ftskill, work, out)
        assert rep["files"][0]["format"] == fmt, rep["files"]
        compare(path, truth)


def case_tshark_converted(ftskill, work):
    log, truth = session(work, "ts_src", "--insertions", "2", "--seed", "14", "--fail-every", "2",
                         "--inject", "crc,repeat,errorframe")
    for fmt in ("pcap", "pcapng"):
        out = os.path.join(work, "ts." + fmt)
        run(["tshark", "-r", log, "-F", fmt, "-w", out])
        _, path, _ = analyse(ftskill, work, out)
        compare(path, truth)


def case_tshark_fields(ftskill, work):
    log, _ = session(work, "tf_src", "--insertions", "2", "--seed", "15", "--inject", "unknown,badlen")
    pcap = os.path.join(work, "tf.pcap")
    run([PY, TO_PCAP, log, pcap])
    p = run(["tshark", "-r", pcap, "-T", "fields", "-e", "can.id"])
    counts = collections.Counter(int(x) for x in p.stdout.split())
    rep, _, _ = analyse(ftskill, work, pcap)
    for name, e in rep["by_name"].items():
        assert e["frames"] == counts.get(int(e["id"], 16), 0), (name, e["frames"], counts.get(int(e["id"], 16)))
    for idtext, n in rep["unknown_ids"].items():
        assert counts[int(idtext, 16)] == n, (idtext, n)
    assert sum(counts.values()) == rep["frames"]["total"], (sum(counts.values()), rep["frames"]["total"])


def case_byte_orders(ftskill, work):
    log, truth = session(work, "bo_src", "--insertions", "2", "--seed", "16", "--fail-every", "2")
    variants = [("le_us.pcap", []), ("be_us.pcap", ["--big-endian"]), ("le_ns.pcap", ["--nanoseconds"]),
                ("be_ns.pcap", ["--big-endian", "--nanoseconds"]), ("le.pcapng", ["--format", "pcapng"]),
                ("be.pcapng", ["--format", "pcapng", "--big-endian"])]
    for name, flags in variants:
        out = os.path.join(work, name)
        run([PY, TO_PCAP, log, out] + flags)
        _, path, _ = analyse(ftskill, work, out)
        compare(path, truth)


def case_broken_files(ftskill, work):
    log, truth = session(work, "br_src", "--insertions", "1", "--seed", "17")
    t = json.load(open(truth))
    total = t["frames"]
    pcap = os.path.join(work, "br_cut.pcap")
    run([PY, TO_PCAP, log, pcap, "--truncate", "3"])
    rep, _, p = analyse(ftskill, work, pcap, ok=(3,))
    assert rep["frames"]["total"] == total - 1, rep["frames"]
    assert "file ends inside record %d" % total in p.stderr + json.dumps(rep["errors"]["capture"]), p.stderr
    ng = os.path.join(work, "br_cut.pcapng")
    run([PY, TO_PCAP, log, ng, "--format", "pcapng", "--truncate", "10"])
    rep, _, _ = analyse(ftskill, work, ng, ok=(3,))
    assert rep["frames"]["total"] == total - 1, rep["frames"]
    assert rep["errors"]["capture"]["truncated"] == 1
    # every 500th line damaged: each reported with its number, every other frame read
    lines = open(log).read().splitlines(True)
    damaged = os.path.join(work, "br_damaged.log")
    bad = []
    with open(damaged, "w") as f:
        for i, line in enumerate(lines, 1):
            if i % 500 == 0:
                f.write(line.replace("#", "#Z", 1))
                bad.append(i)
            else:
                f.write(line)
    rep, _, _ = analyse(ftskill, work, damaged, ok=(3,))
    assert rep["frames"]["total"] == total - len(bad), (rep["frames"]["total"], total, len(bad))
    got = [i["line"] for i in rep["errors"]["capture"]["issues"] if i["kind"] == "malformed"]
    assert got == bad, (got, bad)


def case_own_writers(ftskill, work):
    """Captures written by ftskill itself: `ftskill can demo` (ports/linux/canio's candump and pcap
    writers) and `ftskill sim --capture` (the simulation); the report must agree with what the
    writer says it did."""
    for ext in ("log", "pcap"):
        cap = os.path.join(work, "demo." + ext)
        p = run([ftskill, "can", "demo", "--capture", cap])
        said = dict(kv.split("=", 1) for kv in p.stdout.split() if "=" in kv)
        rep, _, _ = analyse(ftskill, work, cap)
        assert rep["frames"]["total"] == int(said["frames"]), (rep["frames"], said)
        ins = rep["insertions"]
        assert len(ins) == 1, ins
        assert ins[0]["motions"]["acks_done"] == int(said["motions_acked"]), (ins[0]["motions"], said)
        assert ins[0]["motions"]["retries"] == int(said["retries"]), (ins[0]["motions"], said)
        if said["heartbeat_loss"] == "yes":
            assert ins[0]["outcome"].startswith("heartbeat lost"), ins[0]["outcome"]
            assert rep["errors"]["heartbeat_gaps"] >= 1
        assert rep["errors"]["e2e"]["crc_failures"] == 0 and rep["errors"]["e2e"]["repeats"] == 0
    offsets = os.path.join(work, "offsets.csv")
    open(offsets, "w").write("0.5,0.3,0\n-0.3,0.4,0\n")
    reports = []
    for ext in ("log", "pcap"):
        cap = os.path.join(work, "sim." + ext)
        simj = os.path.join(work, "sim_" + ext + ".json")
        run([ftskill, "sim", "--offsets", offsets, "--capture", cap, "--json", simj, "--quiet"], ok=(0, 1))
        sim = json.load(open(simj))
        rep, _, _ = analyse(ftskill, work, cap)
        assert len(rep["insertions"]) == len(sim["insertions"]), (len(rep["insertions"]), len(sim["insertions"]))
        for got, want in zip(rep["insertions"], sim["insertions"]):
            assert got["motions"]["total"] == want["total_motions"], (got["motions"], want)
            assert got["alignment_motions"] == want["alignment_motions"], (got["alignment_motions"], want)
            # FT_PROGRESS: the board's own counts, EkbCount growth no longer stands in for them
            assert got["counts_from"] == "FT_PROGRESS", got.get("counts_from")
            assert got["patterns_learned"] == want["new_patterns"], (got["patterns_learned"], want)
            assert (got["outcome"] == "complete") == want["success"], (got["outcome"], want)
            assert got["force_n"]["peak"] + 0.01 >= want["peak_force_n"], (got["force_n"], want["peak_force_n"])
        reports.append(rep)
    strip = lambda r: {k: v for k, v in r.items() if k != "files"}
    assert strip(reports[0]) == strip(reports[1]), "the candump and pcap captures of one run disagree"


def case_candump_screen(ftskill, work):
    log, truth = session(work, "scr_src", "--insertions", "2", "--seed", "18", "--fail-every", "2",
                         "--inject", "errorframe,unknown,badlen")
    base, _, _ = analyse(ftskill, work, log)
    counts = {k: v["frames"] for k, v in base["by_name"].items()}
    for t, flags, check in (("a", ["-x", "-e"], []), ("A", ["-a"], []), ("d", ["-x", "-a"], ["--relative"]),
                            ("z", ["-e"], ["--relative"]), ("none", ["-x", "-a", "-e"], None)):
        out = os.path.join(work, "screen_%s.txt" % t)
        run([PY, TO_SCREEN, log, out, "--time", t] + flags)
        rep, path, _ = analyse(ftskill, work, out)
        assert rep["files"][0]["format"] == "candump-screen", rep["files"]
        assert rep["errors"]["capture"]["total"] == 0, rep["errors"]["capture"]
        assert rep["frames"]["total"] == base["frames"]["total"], (t, rep["frames"], base["frames"])
        assert {k: v["frames"] for k, v in rep["by_name"].items()} == counts, t
        assert rep["unknown_ids"] == base["unknown_ids"], t
        if check is not None:  # without timestamps there are no times to compare
            compare(path, truth, *check)
        else:
            assert [i["outcome"] for i in rep["insertions"]] == [i["outcome"] for i in base["insertions"]]


def tshark_id_counts(path, *prefs):
    p = run(["tshark"] + list(prefs) + ["-r", path, "-T", "fields", "-e", "can.id"])
    return collections.Counter(int(x) for x in p.stdout.split())


def case_cooked_and_id_orders(ftskill, work):
    log, truth = session(work, "ck_src", "--insertions", "2", "--seed", "19", "--fail-every", "2", "--inject", "unknown")
    variants = [("sll_host.pcap", ["--link", "113", "--id-order", "host"], []),
                ("sll_net.pcap", ["--link", "113"], None),
                ("sll2_host.pcapng", ["--link", "276", "--format", "pcapng", "--id-order", "host"], []),
                ("sll2_net_be.pcap", ["--link", "276", "--big-endian", "--nanoseconds"], None),
                ("can_host.pcap", ["--id-order", "host"], ["-o", "can.byte_swap:TRUE"]),
                ("can_host.pcapng", ["--format", "pcapng", "--id-order", "host"], ["-o", "can.byte_swap:TRUE"]),
                ("can_net.pcapng", ["--format", "pcapng"], [])]
    for name, flags, prefs in variants:
        out = os.path.join(work, name)
        run([PY, TO_PCAP, log, out] + flags)
        rep, path, _ = analyse(ftskill, work, out)
        compare(path, truth)
        want = "host" if "host" in flags else "network"
        assert any(want in n for n in rep["files"][0]["notes"]), rep["files"][0]["notes"]
        if prefs is not None:  # a file Wireshark reads without help (or with its byte-swap preference)
            counts = tshark_id_counts(out, *prefs)
            for msg, e in rep["by_name"].items():
                assert e["frames"] == counts.get(int(e["id"], 16), 0), (name, msg, e["frames"])
            assert sum(counts.values()) == rep["frames"]["total"], name
    # forced: a host-order file read as network order decodes other ids, and says why
    out = os.path.join(work, "can_host.pcap")
    p = run([ftskill, "capture", out, "--quiet", "--socketcan-id-order", "network", "--json", out + ".forced.json"],
            ok=(0, 1, 3))
    rep = json.load(open(out + ".forced.json"))
    assert rep["frames"]["unknown"] > rep["frames"]["total"] // 2, rep["frames"]
    assert any("as --socketcan-id-order says" in n for n in rep["files"][0]["notes"]), rep["files"][0]["notes"]


def case_bus_dbc_canmatrix(ftskill, work):
    import csv
    import canmatrix
    import canmatrix.formats
    log, truth = session(work, "bus_src", "--insertions", "2", "--seed", "20", "--fail-every", "2")
    mixed = os.path.join(work, "bus_mixed.log")
    run([PY, BUS_FRAMES, log, mixed])
    expect = json.load(open(mixed + ".json"))
    order = ["vehicle.dbc", "uds_mux.dbc", "j1939.dbc", "drive_float.dbc", "fd.dbc"]
    csv_dir = os.path.join(work, "bus_csv")
    out = os.path.join(work, "bus_mixed.json")
    cmd = [ftskill, "capture", mixed, "--quiet", "--json", out, "--csv", csv_dir]
    for name in order:
        cmd += ["--bus-dbc", os.path.join(BUS_DBC, name)]
    run(cmd, ok=(0, 1))
    rep = json.load(open(out))
    t = json.load(open(truth))  # the mixed capture's truth: the session's plus the bus frames
    t["frames"] += sum(e["frames"] for e in expect["messages"].values()) + expect["unknown"]
    t["unknown_frames"] += expect["unknown"]
    mixed_truth = os.path.join(work, "bus_mixed.truth.json")
    json.dump(t, open(mixed_truth, "w"))
    compare(out, mixed_truth)  # ours reconstructed as without the bus
    assert all(not f["warnings"] for f in rep["dbc"]["files"]), rep["dbc"]
    clashes = {(c["id"], c["dropped"]["message"], c["kept"]["message"]) for c in rep["bus"]["clashes"]}
    assert clashes == {("0x181", "CELL_SAFETY", "ROBOT_TOOL_ORIENTATION"), ("0x1D0", "IO_LEGACY_STATUS", "WHEEL_SPEEDS"),
                       ("0x0A1", "Axis5_Heartbeat", "ROBOT_COMMAND")}, clashes
    assert rep["frames"]["unknown"] == expect["unknown"], rep["frames"]
    by_id = {e["id"]: e for e in rep["bus"]["messages"].values()}
    for key, e in expect["messages"].items():
        got = by_id[key]
        assert (got["frames"], got["wrong_length"], got["remote"]) == (e["frames"], e["wrong_length"], e["remote"]), (key, got, e)

    # canmatrix decodes every frame of the capture that ftskill decoded; the first file defining an id wins.
    frames = {}
    for db_name in order:
        db = canmatrix.formats.loadp_flat(os.path.join(BUS_DBC, db_name))
        for fr in db.frames:
            frames.setdefault((fr.arbitration_id.id, fr.arbitration_id.extended), fr)
    lines = open(mixed).read().split("\n")
    rows = values = 0
    for name, e in rep["bus"]["messages"].items():
        cid, ext = int(e["id"], 16), len(e["id"]) == 10
        fr = frames[(cid, ext)]
        path = os.path.join(csv_dir, name + ".csv")
        with open(path) as f:
            table = list(csv.reader(f))
        header, body = table[0], table[1:]
        assert len(body) == e["frames"] - e["wrong_length"] - e["remote"], (name, len(body), e)
        for row in body:
            text = lines[int(row[2]) - 1]
            data = bytes.fromhex(text.split("#", 1)[1].lstrip("#")[1 if "##" in text else 0:].strip())
            want = {k: float(v.phys_value) for k, v in fr.decode(bytearray(data)).items()}
            got = {h: float(v) for h, v in zip(header[3:], row[3:]) if v != ""}
            assert set(got) == set(want), (name, row[2], sorted(got), sorted(want))
            for k, v in want.items():
                assert abs(got[k] - v) <= 1e-9 * abs(v) + 1e-12, (name, row[2], k, got[k], v)
                values += 1
            rows += 1
    print("canmatrix agrees on %d frames of %d messages, %d signal values" % (rows, len(rep["bus"]["messages"]), values))


def main():
    case, ftskill, work = sys.argv[1], sys.argv[2], sys.argv[3]
    work = os.path.join(work, case)
    os.makedirs(work, exist_ok=True)
    globals()["case_" + case](ftskill, work)
    print("interop %s: ok" % case)


if __name__ == "__main__":
    main()
