#!/usr/bin/env python3
"""Prints the per-challenge calibration table (sequence.json figures.calibration) and the degradation
factors (ATE per metre over DAY-OUT's) of our runs beside the paper's baselines (FACTS.md J).
Usage: calibration_tables.py <sequences/PROFILE> <results/PROFILE>"""
import json, os, sys
seq_root, res_root = sys.argv[1], sys.argv[2]
SEQS = ["DAY-OUT", "NIGHT-OUT", "GLARE-OUT", "TIR-NOISE-IN", "INOUT-TRANS"]
def load(p):
    try:
        return json.load(open(p))
    except Exception:
        return None
print("| sequence | frames (kind) | saturated mean / p90 | contrast loss | exposure ms med / p90 | gain dB | angular rate deg/s | RGB blur px at median rate / p90 | TIR blur px at median rate / p90 | SNR | TIR grad p50 / stripes |")
print("|---|---|---|---|---|---|---|---|---|---|---|")
lengths = {}
for s in SEQS:
    j = load(os.path.join(seq_root, s, "sequence.json"))
    if not j:
        continue
    lengths[s] = j["length_m"]
    f = j["figures"]
    t = f.get("tir_stats_cam2", {})
    for kind in ["nominal", "dark", "glare"]:
        c = f.get("calibration", {}).get(kind)
        if not c:
            continue
        print(f"| {s} | {c['frames']} ({kind}) | {c['saturated_fraction_mean']:.3f} / {c['saturated_fraction_p90']:.3f} | "
              f"{c['contrast_loss_median']:.3f} | {c['exposure_ms_median']:.2f} / {c['exposure_ms_p90']:.2f} | "
              f"{c['gain_db_median']:.1f} | {c['angular_rate_dps_median']:.1f} | "
              f"{c['rgb_blur_px_at_median_rate']:.2f} / {c['rgb_blur_px_p90']:.2f} | "
              f"{c['tir_blur_px_at_median_rate']:.2f} / {c['tir_blur_px_p90']:.2f} | {c['snr_median']:.1f} | "
              f"{t.get('grad_p50', 0):.1f} / {f.get('tir_column_stripe_amplitude', 0):.2f} |")
print()
def find(d, key):
    if isinstance(d, dict):
        if key in d and isinstance(d[key], (int, float)):
            return d[key]
        for v in d.values():
            r = find(v, key)
            if r is not None:
                return r
    return None
cells = {}
for cfg in ["mono-rgb", "stereo-rgb", "stereo-tir"]:
    for s in SEQS:
        st = load(os.path.join(res_root, cfg, s, "status.json"))
        ev = load(os.path.join(res_root, cfg, s, "eval.json"))
        if st is None:
            continue
        ate = find(ev, "ate_trans_rmse_m") if ev else None
        cells[(cfg, s)] = (st.get("status"), ate)
paper_len = {"DAY-OUT": 104, "NIGHT-OUT": 58, "GLARE-OUT": 67, "TIR-NOISE-IN": 64, "INOUT-TRANS": 227}
paper = {  # FACTS.md section J, ATE translation [m]
    "DM-VIO mono": [2.483, None, 3.529, None, 12.333],
    "VINS rgb": [0.393, 0.422, 0.699, 0.405, 2.214],
    "ORB3 rgb": [1.310, 2.745, 2.363, 0.571, 5.434],
    "OKVIS2 rgb": [0.659, 0.635, 1.658, 0.397, 1.710],
    "VINS tir": [3.676, 0.719, 1.037, 6.832, 2.251],
    "ORB3 tir": [3.567, 3.545, 2.386, None, 6.908],
    "OKVIS2 tir": [1.921, 1.490, 1.893, None, 85.374],
    "Ours (paper)": [0.234, 0.367, 0.419, 0.896, 1.485],
}
order = ["DAY-OUT", "NIGHT-OUT", "GLARE-OUT", "TIR-NOISE-IN", "INOUT-TRANS"]
print("| system | " + " | ".join(order[1:]) + " | DAY-OUT ATE/m |")
print("|---|" + "---|" * len(order))
for cfg in ["mono-rgb", "stereo-rgb", "stereo-tir"]:
    day = cells.get((cfg, "DAY-OUT"))
    if not day or day[1] is None or "DAY-OUT" not in lengths:
        continue
    base = day[1] / lengths["DAY-OUT"]
    row = []
    for s in order[1:]:
        c = cells.get((cfg, s))
        if c is None or s not in lengths:
            row.append("-")
        elif c[0] != "ok" or c[1] is None:
            row.append(str(c[0]))
        else:
            row.append(f"{c[1] / lengths[s] / base:.2f}x ({c[1]:.3f} m)")
    print(f"| {cfg} (ours, quick) | " + " | ".join(row) + f" | {base * 100:.3f} % |")
for name, v in paper.items():
    base = v[0] / paper_len["DAY-OUT"]
    row = []
    for i, s in enumerate(order[1:], 1):
        row.append("TF/IF" if v[i] is None else f"{v[i] / paper_len[s] / base:.2f}x")
    print(f"| {name} | " + " | ".join(row) + f" | {base * 100:.3f} % |")
