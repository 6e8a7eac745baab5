#!/usr/bin/python3
"""Print the seed's Tables I, II and III beside the simulation's (JSON files of `ftskill sim`).

usage: seed_tables.py DIR   (DIR holds the JSON files seed_experiments.sh writes)
Missing files are reported and skipped; exit status 1 when any insertion failed.
"""
import json
import os
import sys

# seed 000 Table I (GVN-PKB) and Table II (ACQ-PKB): new patterns, alignment, total motions, time (s).
TABLE_I = [(0, 23, 173, 47.08), (1, 24, 178, 48.19), (2, 65, 213, 57.78), (0, 20, 160, 43.41), (1, 28, 174, 47.11),
           (3, 30, 170, 46.27), (2, 21, 171, 46.30), (0, 17, 157, 42.58), (0, 18, 158, 42.92), (3, 18, 158, 42.77),
           (4, 31, 171, 46.55), (0, 19, 159, 43.08), (0, 68, 210, 56.98), (3, 38, 184, 49.91), (0, 21, 161, 43.66),
           (0, 32, 172, 46.72)]
TABLE_II = [(0, 26, 166, 44.53), (1, 36, 176, 47.83), (0, 22, 162, 43.55), (0, 25, 165, 44.56), (0, 20, 160, 43.14),
            (1, 32, 173, 46.48), (0, 26, 168, 45.56), (0, 22, 162, 43.50), (0, 27, 167, 44.80), (0, 28, 172, 46.22),
            (1, 19, 159, 42.78), (0, 25, 173, 46.59), (0, 20, 162, 43.62), (1, 28, 168, 45.30), (1, 22, 162, 43.94),
            (0, 20, 160, 42.94)]
# Table III: time (s) with learning on / off.
TABLE_III_RS = [(45, 48), (45, 51), (43, 47), (50, 54), (44, 44), (53, 51), (54, 55), (50, 49), (46, 46), (45, 55),
                (44, 45), (53, 51), (43, 43), (53, 51), (44, 59), (45, 50)]
TABLE_III_CIRCLE = [(42, 43), (41, 41), (40, 42), (41, 41), (41, 41), (41, 42), (45, 45), (43, 45), (43, 44), (42, 43)]


def load(d, name):
    path = os.path.join(d, name)
    if not os.path.exists(path):
        print(f"  ({name} missing: that run did not complete)")
        return None
    with open(path) as f:
        return json.load(f)


def off(i):
    return "(%.1f, %.1f, %.1f)" % tuple(i["offset"])


def motion_table(title, seed, run):
    print(f"\n{title}")
    print("  #  offset            | seed: new align total time_s | sim: ok new align total peak_F_N peak_M_Nm sim_s")
    if run is None:
        return 0
    failed = 0
    for k, i in enumerate(run["insertions"]):
        s = seed[k] if k < len(seed) else ("-", "-", "-", "-")
        failed += 0 if i["success"] else 1
        print("%3d  %-17s |      %3s %5s %5s %6s   |      %-3s %3d %5d %5d %8.2f %9.3f %5.1f" % (
            k + 1, off(i), s[0], s[1], s[2], s[3], "ok" if i["success"] else "NO", i["new_patterns"],
            i["alignment_motions"], i["total_motions"], i["peak_force_n"], i["peak_torque_nm"], i["sim_time_s"]))
    sm = run["summary"]
    seed_align = sum(r[1] for r in seed) / len(seed)
    seed_new = sum(r[0] for r in seed)
    print("  summary           | seed: 100 %% success, new patterns %d, mean alignment %.1f"
          " | sim: %.1f %% success, new patterns %d, mean alignment %.1f, max peak %.2f N / %.3f N m" % (
              seed_new, seed_align, 100 * sm["success_rate"], sm["total_new_patterns"], sm["mean_alignment_motions"],
              sm["max_peak_force_n"], sm["max_peak_torque_nm"]))
    return failed


def time_table(title, seed, on, offrun):
    print(f"\n{title}")
    print("  #  offset            | seed time_s L_on L_off | sim: L_on ok align sim_s | L_off ok align sim_s")
    failed = 0
    n = max(len(on["insertions"]) if on else 0, len(offrun["insertions"]) if offrun else 0)
    for k in range(n):
        a = on["insertions"][k] if on and k < len(on["insertions"]) else None
        b = offrun["insertions"][k] if offrun and k < len(offrun["insertions"]) else None
        s = seed[k] if k < len(seed) else ("-", "-")
        ref = a or b
        cells = []
        for r in (a, b):
            if r is None:
                cells.append("       -      ")
            else:
                failed += 0 if r["success"] else 1
                cells.append("%-3s %4d %5.1f" % ("ok" if r["success"] else "NO", r["alignment_motions"], r["sim_time_s"]))
        print("%3d  %-17s |         %4s %5s    |       %s |       %s" % (k + 1, off(ref), s[0], s[1], cells[0], cells[1]))
    for name, r in (("L_on", on), ("L_off", offrun)):
        if r:
            sm = r["summary"]
            print("  %-5s: %.1f %% success, mean alignment %.1f, new patterns %d" % (
                name, 100 * sm["success_rate"], sm["mean_alignment_motions"], sm["total_new_patterns"]))
    return failed


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    d = sys.argv[1]
    failed = 0
    acq = load(d, "square_acq_on.json")
    if acq and "acquisition" in acq:
        a = acq["acquisition"]
        print("ACQ-PKB acquired from scratch on the square chamfered peg: %s, %d entries, %d motions, %.1f s simulated" % (
            "ok" if a["ok"] else "FAILED", a["pkb_entries"], a["motions"], a["sim_time_s"]))
        for e in a.get("entries", []):
            print("  %-5s %s" % (e["motion"], " ".join("%.3f" % v for v in e["pattern"])))
    failed += motion_table("Table I: square chamfered peg, GVN-PKB, learning on", TABLE_I, load(d, "square_gvn_on.json"))
    failed += motion_table("Table II: square chamfered peg, ACQ-PKB, learning on", TABLE_II, acq)
    failed += motion_table("Table II (our addition): square chamfered peg, ACQ-PKB, learning off", TABLE_II,
                           load(d, "square_acq_off.json"))
    failed += time_table("Table III: radiused-square chamfered peg, ACQ-PKB (acquired on this peg)", TABLE_III_RS,
                         load(d, "radiused_acq_on.json"), load(d, "radiused_acq_off.json"))
    failed += time_table("Table III: circular chamfered peg, ACQ-PKB (acquired on this peg)", TABLE_III_CIRCLE,
                         load(d, "circle_acq_on.json"), load(d, "circle_acq_off.json"))
    failed += time_table("Table III as the seed ran it: radiused-square, the square's ACQ-PKB (--kb FILE)", TABLE_III_RS,
                         load(d, "radiused_sqkb_on.json"), load(d, "radiused_sqkb_off.json"))
    failed += time_table("Table III as the seed ran it: circle, the square's ACQ-PKB (--kb FILE)", TABLE_III_CIRCLE,
                         load(d, "circle_sqkb_on.json"), load(d, "circle_sqkb_off.json"))
    failed += motion_table("Chamferless square peg, its own ACQ-PKB, learning on (the seed never showed it)", TABLE_II,
                           load(d, "chamferless_acq_on.json"))
    failed += motion_table("Chamferless square peg, its own ACQ-PKB, learning off (the seed never showed it)", TABLE_II,
                           load(d, "chamferless_acq_off.json"))
    mc = load(d, "monte_carlo.json")
    if mc:
        sm = mc["summary"]
        print("\nMonte-Carlo: %d random offsets within +-1.5 mm, +-1.5 deg, ACQ-PKB, learning off: %.1f %% success "
              "(goal >= 99 %%), mean alignment %.1f" % (sm["insertions"], 100 * sm["success_rate"],
                                                        sm["mean_alignment_motions"]))
    print("\n%d insertions failed in these runs" % failed)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
