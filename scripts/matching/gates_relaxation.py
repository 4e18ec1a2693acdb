#!/usr/bin/env python3
"""Offline experiment on a `bench_matcher gates --csv` dump: could a joint, neighbour-consistent
choice among each candidate's strongest cost minima (the trace's m1..m4 / s1..s4 columns) pick the
true disparity where the search's own best is wrong?

Each candidate's minima with similarity >= --min-score are its hypotheses, weighted at first by
exp((s - s_best) / T). A few rounds of relaxation (cooperative stereo) reweight each hypothesis by
the weight of compatible hypotheses (|d_i - d_j| <= 1 px + 0.15 px per px of distance) of the
candidates within --radius px, and each candidate takes its heaviest one. Printed: how many
choices with d >= 10 px there are and how many are right (within max(1 px, 5%) of the GT: the
minima are integer disparities), by the chosen hypothesis' final weight, against the search's own
best. Standard library only.

  bench_matcher gates --sequence sequences/quick/DAY-OUT --every 4 --csv /tmp/g.csv
  scripts/matching/gates_relaxation.py /tmp/g.csv
"""
import argparse
import collections
import csv
import math


def right(d, gt):
    return not math.isnan(gt) and abs(d - gt) <= max(1.0, 0.05 * gt)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("csv")
    ap.add_argument("--radius", type=float, default=40.0, help="neighbourhood [px]")
    ap.add_argument("--temperature", type=float, default=0.05, help="initial weights exp((s - s_best) / T)")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--min-score", type=float, default=0.55)
    ap.add_argument("--min-disparity", type=float, default=10.0, help="the precision gate's disparity floor [px]")
    a = ap.parse_args()

    pairs = collections.defaultdict(list)
    for r in csv.DictReader(open(a.csv)):
        hyp = [(float(r["m%d" % k]), float(r["s%d" % k])) for k in range(1, 5)
               if r["m%d" % k] != "nan" and float(r["s%d" % k]) >= a.min_score]
        if not hyp:
            continue
        x = float(r["x"])
        if r["side"] == "1":  # a TIR-side candidate: its RGB position at the best disparity
            x += hyp[0][0]
        pairs[int(r["pair"])].append({"x": x, "y": float(r["y"]), "h": hyp, "gt": float(r["d_gt"])})

    levels = (0.5, 0.8, 0.9, 0.95, 0.99)
    chosen = {t: [0, 0] for t in levels}
    per_pair = {t: collections.Counter() for t in levels}
    best_only = [0, 0]
    for p, cs in pairs.items():
        cell = collections.defaultdict(list)
        for i, c in enumerate(cs):
            cell[(int(c["x"] // a.radius), int(c["y"] // a.radius))].append(i)
        near = []
        for i, c in enumerate(cs):
            gx, gy = int(c["x"] // a.radius), int(c["y"] // a.radius)
            n = []
            for dx in (-1, 0, 1):
                for dy in (-1, 0, 1):
                    for j in cell[(gx + dx, gy + dy)]:
                        dist = math.hypot(cs[j]["x"] - c["x"], cs[j]["y"] - c["y"])
                        if j != i and dist <= a.radius:
                            n.append((j, dist))
            near.append(n)
        prior = []
        for c in cs:
            w = [math.exp((s - c["h"][0][1]) / a.temperature) for _, s in c["h"]]
            prior.append([v / sum(w) for v in w])
        weight = [list(w) for w in prior]
        for _ in range(a.rounds):
            support = []
            for i, c in enumerate(cs):
                q = []
                for d, _ in c["h"]:
                    acc = 1e-3
                    for j, dist in near[i]:
                        for k, (d2, _) in enumerate(cs[j]["h"]):
                            if abs(d2 - d) <= 1.0 + 0.15 * dist:
                                acc += weight[j][k]
                    q.append(acc)
                support.append(q)
            for i in range(len(cs)):
                v = [prior[i][k] * support[i][k] for k in range(len(support[i]))]
                weight[i] = [x / sum(v) for x in v]
        for i, c in enumerate(cs):
            if c["h"][0][0] >= a.min_disparity:
                best_only[0] += 1
                best_only[1] += right(c["h"][0][0], c["gt"])
            k = max(range(len(weight[i])), key=lambda k: weight[i][k])
            d = c["h"][k][0]
            if d < a.min_disparity:
                continue
            for t in levels:
                if weight[i][k] >= t:
                    chosen[t][0] += 1
                    chosen[t][1] += right(d, c["gt"])
                    per_pair[t][p] += 1
    n_pairs = len(pairs)
    print("%s: %d pairs; the search's own best (d >= %g px): %d, right %.3f"
          % (a.csv, n_pairs, a.min_disparity, best_only[0], best_only[1] / max(1, best_only[0])))
    for t in levels:
        counts = sorted(list(per_pair[t].values()) + [0] * (n_pairs - len(per_pair[t])))
        n, r = chosen[t]
        print("  relaxed choice, weight >= %.2f: %6d, right %.3f, per pair median %d"
              % (t, n, r / max(1, n), counts[len(counts) // 2] if counts else 0))


if __name__ == "__main__":
    main()
