#!/usr/bin/python3
"""Benchmark of `ftskill capture` on every capture format it reads, beside the tools an engineer
would otherwise use, in one run on the same capture (docs/performance.md, "Capture analysis").

  bench_capture.py FTSKILL [INSERTIONS=450] [WORKDIR] [MIN_RATIO=0] [PREVIOUS]
The session (tests/data/capture/gen_session.py; 450 insertions are about 1.02 M frames) is written
as a candump -L log and converted into: candump's screen format with -ta (candump_screen.py),
pcap with LINKTYPE_CAN_SOCKETCAN in network and in host id order, pcapng, pcap with LINUX_SLL
(113) and pcapng with LINUX_SLL2 (276) (log_to_pcap.py). On each file:
  - ftskill capture FILE --quiet --no-progress --json (read, decode every frame through the DBC,
    E2E checks, rebuild the insertions, write the JSON): the best of REPEAT runs (5);
  - PREVIOUS (a build of the program before this change), the same, on the formats it reads;
  - tshark 4.0 -T fields -e frame.time_epoch -e can.id -e data.data, on the formats it reads
    (cooked and host-order files with the preference that decodes them);
  - python-can 4.1 (Debian, /usr/bin/python3) CanutilsLogReader, only reading, on the -L log.
Prints a line per tool and format, the ratio against python-can (the suite's smoke test matches
"ftskill capture vs python-can read: N x faster") and each format's rate as a share of the
previous program's -L rate. Exits 1 when MIN_RATIO > 0 and ftskill is not that many times faster
than python-can on the -L log, or, with PREVIOUS, when a format is below 90 % of the previous -L rate.
"""
import json
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", "..", ".."))
PY = "/usr/bin/python3"
GEN = os.path.join(ROOT, "tests", "data", "capture", "gen_session.py")
TO_PCAP = os.path.join(ROOT, "tests", "interop", "capture", "log_to_pcap.py")
TO_SCREEN = os.path.join(ROOT, "tests", "interop", "capture", "candump_screen.py")
REPEAT = 5

# name, converter arguments (None: the log itself), the previous program reads it, tshark preferences (None: tshark cannot)
FORMATS = [
    ("candump -L log", None, True, []),
    ("candump screen -ta -x", [TO_SCREEN, "--time", "a", "-x"], False, None),
    ("pcap 227", [TO_PCAP], True, []),
    ("pcap 227 host id order", [TO_PCAP, "--id-order", "host"], False, ["-o", "can.byte_swap:TRUE"]),
    ("pcapng 227", [TO_PCAP, "--format", "pcapng"], True, []),
    ("pcap LINUX_SLL 113", [TO_PCAP, "--link", "113", "--id-order", "host"], False, []),
    ("pcapng LINUX_SLL2 276", [TO_PCAP, "--link", "276", "--format", "pcapng", "--id-order", "host"], False, []),
]
SUFFIX = {"candump screen -ta -x": ".txt", "pcap 227": ".pcap", "pcap 227 host id order": "_host.pcap",
          "pcapng 227": ".pcapng", "pcap LINUX_SLL 113": "_sll.pcap", "pcapng LINUX_SLL2 276": "_sll2.pcapng"}


def timed(cmd, ok=(0, 1), out=None):
    t0 = time.monotonic()
    p = subprocess.run(cmd, stdout=out or subprocess.DEVNULL, stderr=subprocess.PIPE)
    dt = time.monotonic() - t0
    if p.returncode not in ok:
        sys.exit("%s failed with exit status %d: %s" % (cmd[0], p.returncode, p.stderr.decode()[-500:]))
    return dt


def ftskill_rate(prog, path, report, frames):
    best = min(timed([prog, "capture", path, "--quiet", "--no-progress", "--json", report]) for _ in range(REPEAT))
    rep = json.load(open(report))
    assert rep["frames"]["total"] == frames, (prog, path, rep["frames"]["total"], frames)
    return best


def main():
    prog = sys.argv[1]
    insertions = int(sys.argv[2]) if len(sys.argv) > 2 else 450
    work = sys.argv[3] if len(sys.argv) > 3 else "/tmp/ftskill-bench-capture"
    min_ratio = float(sys.argv[4]) if len(sys.argv) > 4 else 0.0
    previous = sys.argv[5] if len(sys.argv) > 5 and sys.argv[5] else None
    os.makedirs(work, exist_ok=True)
    log = os.path.join(work, "bench_%d.log" % insertions)
    if not os.path.exists(log) or os.path.getsize(log) == 0:
        subprocess.run([PY, GEN, "--insertions", str(insertions), "--fail-every", "7", "--seed", "42", "--out", log], check=True)
    frames = sum(1 for _ in open(log))
    files = {}
    for name, conv, _, _ in FORMATS:
        if conv is None:
            files[name] = log
            continue
        path = os.path.join(work, "bench_%d%s" % (insertions, SUFFIX[name]))
        if not os.path.exists(path) or os.path.getmtime(path) < os.path.getmtime(log):
            subprocess.run([PY, conv[0], log, path] + conv[1:], check=True)
        files[name] = path
    print("capture: %d frames, %.1f MB as a candump log, %d insertions" % (frames, os.path.getsize(log) / 1e6, insertions))
    report = os.path.join(work, "report.json")
    rows = []

    t0 = time.monotonic()
    import can  # Debian's python-can, in this interpreter
    n = sum(1 for _ in can.CanutilsLogReader(log))
    pc = time.monotonic() - t0
    assert n == frames, (n, frames)
    rows.append(("python-can CanutilsLogReader (read only)", "candump -L log", pc))

    results = {}
    prev_log_rate = None
    for name, _, prev_reads, prefs in FORMATS:
        path = files[name]
        ft = ftskill_rate(prog, path, report, frames)
        results[name] = ft
        rows.append(("ftskill capture --json", name, ft))
        if previous and prev_reads:
            pt = ftskill_rate(previous, path, report, frames)
            rows.append(("previous ftskill capture --json", name, pt))
            if name == "candump -L log":
                prev_log_rate = frames / pt
        if prefs is not None and subprocess.run(["sh", "-c", "command -v tshark"], stdout=subprocess.DEVNULL).returncode == 0:
            with open(os.path.join(work, "tshark.txt"), "w") as out:
                ts = timed(["tshark"] + prefs + ["-r", path, "-T", "fields", "-e", "frame.time_epoch", "-e", "can.id",
                                                 "-e", "data.data"], ok=(0,), out=out)
            lines = sum(1 for _ in open(os.path.join(work, "tshark.txt")))
            assert lines == frames, ("tshark", name, lines, frames)
            rows.append(("tshark -T fields (time, id, data)", name, ts))
    for tool, name, dt in rows:
        print("%-40s %-24s %8.3f s %10.0f frames/s" % (tool, name, dt, frames / dt))
    ratio = pc / results["candump -L log"]
    print("ftskill capture vs python-can read: %.1fx faster (candump -L log)" % ratio)
    failed = min_ratio > 0 and ratio < min_ratio
    if failed:
        print("below the goal of %.1fx" % min_ratio)
    if prev_log_rate:
        for name, dt in results.items():
            share = frames / dt / prev_log_rate
            print("%-24s %5.0f %% of the previous program's -L rate%s" % (name, 100 * share, "" if share >= 0.9 else "  (below 90 %)"))
            failed = failed or share < 0.9
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
