#!/usr/bin/env python3
"""Checks that two cagex study folders rank the same configurations with the
same numbers: an in-process study and the same grid run as a manifest's jobs
(tests/cli/study_test.sh, study_slurm_test.sh).

usage: study_compare.py IN_PROCESS_DIR MANIFEST_DIR
"""
import json
import os
import sys

MEASURES = ["rank", "name", "label", "coords", "cage", "regularizer", "regularize", "status",
            "cv_residual_relative", "fit_residual_relative", "conformal_distortion_mean", "inverted_faces",
            "deformed_cage_self_intersections", "outside_points", "cage_vertices", "problems", "error_rms",
            "error_rms_offset_removed"]


def main():
    a = json.load(open(os.path.join(sys.argv[1], "study.json")))
    b = json.load(open(os.path.join(sys.argv[2], "study.json")))
    fails = []
    if len(a["configurations"]) != len(b["configurations"]):
        fails.append("%d against %d configurations" % (len(a["configurations"]), len(b["configurations"])))
    for x, y in zip(a["configurations"], b["configurations"]):
        for k in MEASURES:
            if x.get(k) != y.get(k):
                fails.append("%s: %s %r (in process) against %r (jobs)" % (x["name"], k, x.get(k), y.get(k)))
    for k in ["recommendation", "ranked_by", "folds", "failed", "rule"]:
        if a.get(k) != b.get(k):
            fails.append("%s: %r against %r" % (k, a.get(k), b.get(k)))
    for k in ["without_reference", "lowest_error", "by_raw_error"]:
        if (a.get(k) or {}).get("name") != (b.get(k) or {}).get("name"):
            fails.append("%s: %r against %r" % (k, a.get(k), b.get(k)))
    if "jobs" not in b or b["jobs"]["finished"] != len(b["configurations"]):
        fails.append("the jobs' study.json does not say every job finished: %r" % b.get("jobs"))
    for f in fails:
        print("FAIL: " + f)
    if not fails:
        print("ok: the %d jobs rank and measure exactly as the in-process study (%s)" %
              (len(b["configurations"]), b["recommendation"][:60]))
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
