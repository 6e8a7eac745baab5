#!/usr/bin/python3
"""Compares `ftskill capture --json` output with the truth file of gen_session.py.

  compare_truth.py REPORT.json TRUTH.json [--relative]
--relative: insertion start times are compared relative to the first one (for converters such as
asc2log that re-base the clock).
Exits 1 naming every field that differs. Forces are compared to 1e-3 N (the capture carries 0.01 N).
"""
import json
import sys


def main():
    rep = json.load(open(sys.argv[1]))
    tru = json.load(open(sys.argv[2]))
    relative = "--relative" in sys.argv[3:]
    bad = []

    def eq(what, got, want, tol=None):
        ok = abs(got - want) <= tol if tol is not None else got == want
        if not ok:
            bad.append("%s: got %r, want %r" % (what, got, want))

    eq("frames.total", rep["frames"]["total"], tru["frames"])
    eq("frames.unknown", rep["frames"]["unknown"], tru["unknown_frames"])
    eq("frames.error", rep["frames"]["error"], tru["error_frames"])
    e = rep["errors"]
    for k in ("crc_failures", "counter_gaps", "frames_lost", "repeats"):
        eq("errors.e2e." + k, e["e2e"][k], tru["e2e"][k])
    eq("errors.heartbeat_gaps", e["heartbeat_gaps"], tru["heartbeat_gaps"])
    eq("errors.wrong_length", e["wrong_length"], tru["wrong_length"])
    ins = rep["insertions"]
    eq("insertions", len(ins), len(tru["insertions"]))
    for got, want in zip(ins, tru["insertions"]):
        n = "insertion %d " % want["number"]
        eq(n + "outcome", got["outcome"], want["outcome"])
        eq(n + "motions", got["motions"]["total"], want["motions"])
        eq(n + "alignment", got["alignment_motions"], want["alignment"])
        eq(n + "insertion motions", got["motions"]["insertion"], want["insertion"])
        eq(n + "retries", got["motions"]["retries"], want["retries"])
        for p, c in want["by_primitive"].items():
            eq(n + "by_primitive " + p, got["motions"]["by_primitive"][p], c)
        eq(n + "patterns_learned", got["patterns_learned"], want["patterns_learned"])
        for z, c in want["zones_entered"].items():
            eq(n + "zones_entered " + z, got["zones_entered"][z], c)
        eq(n + "faults", [f["code"] for f in got["faults"]], want["faults"])
        eq(n + "force peak", got["force_n"]["peak"], want["force_peak"], 1e-3)
        eq(n + "force mean", got["force_n"]["mean"], want["force_mean"], 1e-3)
        eq(n + "torque peak", got["torque_nm"]["peak"], want["torque_peak"], 1e-4)
        eq(n + "torque mean", got["torque_nm"]["mean"], want["torque_mean"], 1e-4)
        eq(n + "x_mm", got["path"]["x_mm"], want["x_mm"], 1e-9)
        eq(n + "y_mm", got["path"]["y_mm"], want["y_mm"], 1e-9)
        if relative:
            eq(n + "start (relative)", got["start_time"] - ins[0]["start_time"],
               want["start"] - tru["insertions"][0]["start"], 2e-6)
        else:
            eq(n + "start", got["start_time"], want["start"], 2e-6)
    for b in bad:
        print("MISMATCH " + b)
    print("%d insertions compared, %d mismatches" % (len(ins), len(bad)))
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
