#!/usr/bin/python3
"""Reproducibility map of the paper's claims from a `phm sweep` results.csv (docs/sweep.md).

    /usr/bin/python3 docs/sweep/make_map.py SWEEP_DIR docs/sweep

Writes into the second folder: map_results.csv (the sweep's results.csv), map_heat.dat (the
heatmap at the reference damping and disturbance frequency), reproducibility_map.svg (gnuplot) and
map_tables.md (the settings where all three claims hold, and per-parameter counts).
"""
import csv
import os
import shutil
import subprocess
import sys

NOISE, STIFF, DAMP, FREQ = ("scenario.alpha_noise", "drivetrain.stiffness", "drivetrain.damping",
                            "drivetrain.disturbance_frequency")
REF_D, REF_F = 0.02, 10.0


def main(sweep_dir, out_dir):
    src = os.path.join(sweep_dir, "results.csv")
    rows = [r for r in csv.DictReader(open(src)) if r["status"] == "ok"]
    shutil.copyfile(src, os.path.join(out_dir, "map_results.csv"))
    noises = sorted({float(r[NOISE]) for r in rows})
    stiffs = sorted({float(r[STIFF]) for r in rows})
    at_ref = {(float(r[NOISE]), float(r[STIFF])): r for r in rows
              if float(r[DAMP]) == REF_D and float(r[FREQ]) == REF_F}
    with open(os.path.join(out_dir, "map_heat.dat"), "w") as f:
        f.write("# i_noise j_stiffness m9_prediction claims12 all_three (d = 0.02, f_d = 10 Hz)\n")
        for j, c in enumerate(stiffs):
            for i, s in enumerate(noises):
                r = at_ref[(s, c)]
                c12 = int(r["claim1"] == "1" and r["claim2"] == "1")
                f.write(f"{i} {j} {float(r['severe_rul_s6']):.6f} {c12} {int(r['all_claims'] == '1')}\n")
            f.write("\n")
    xt = ", ".join(f'"{s:g}" {i}' for i, s in enumerate(noises))
    yt = ", ".join(f'"{c:g}" {j}' for j, c in enumerate(stiffs))
    gp = f"""set terminal svg size 820,520 font 'sans,12' background '#ffffff'
set output '{os.path.join(out_dir, 'reproducibility_map.svg')}'
set title "Claim 3: M9's predicted Normalized-RUL (LSTM, median) at d = 0.02 N m s/rad, f_d = 10 Hz"
set xlabel 'measurement noise sigma on alpha [rad/s^2]'
set ylabel 'spring stiffness c [N m/rad]'
set xtics ({xt})
set ytics ({yt})
set xrange [-0.5:{len(noises) - 0.5}]
set yrange [-0.5:{len(stiffs) - 0.5}]
set cbrange [0:1]
set cblabel "M9 predicted Normalized-RUL (paper: about 0.4)"
set palette defined (0 '#313695', 0.3 '#74add1', 0.4 '#ffffbf', 0.5 '#fdae61', 1 '#a50026')
set key outside bottom center horizontal
plot '{os.path.join(out_dir, 'map_heat.dat')}' using 1:2:3 with image notitle, \\
     '' using 1:2:($4 > 0 ? 0.5 : 1/0):($4 > 0 ? 0.5 : 1/0) with boxxyerror fs empty border rgb 'black' lc rgb 'black' lw 2 title 'claims 1 and 2 hold (outlined cells)', \\
     '' using 1:($5 > 0 ? $2 : 1/0) with points pt 6 ps 3.2 lw 2 lc rgb 'black' title 'all three claims hold (ringed)', \\
     '' using 1:2:(sprintf('%.2f', $3)) with labels font ',9' notitle
"""
    subprocess.run(["gnuplot"], input=gp, text=True, check=True)
    both = [r for r in rows if r["all_claims"] == "1"]
    lines = [f"Settings where all three claims hold: {len(both)} of {len(rows)} points.", "",
             "| noise σ | stiffness c | damping d | f_d [Hz] | claim 1 ρ | GMM K | M9 §5 RUL | M9 §6 prediction | test RMSE |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in sorted(both, key=lambda r: (float(r[NOISE]), float(r[STIFF]), float(r[DAMP]), float(r[FREQ]))):
        lines.append(f"| {r[NOISE]} | {r[STIFF]} | {r[DAMP]} | {r[FREQ]} | {float(r['claim1_spearman']):.3f} | "
                     f"{r['gmm_components']} | {float(r['severe_rul_s5']):.3f} | {float(r['severe_rul_s6']):.3f} | "
                     f"{float(r['test_rmse']):.3f} |")
    lines += ["", "Per value, the share of points where each claim holds (claim 1 / claim 2 / claim 3 / all):", ""]
    for key in (NOISE, STIFF, DAMP, FREQ):
        parts = []
        for v in sorted({float(r[key]) for r in rows}):
            sub = [r for r in rows if float(r[key]) == v]
            share = [sum(r[c] == "1" for r in sub) / len(sub) for c in ("claim1", "claim2", "claim3", "all_claims")]
            parts.append(f"{v:g}: " + "/".join(f"{x:.2f}" for x in share))
        lines.append(f"- `{key}` — " + "; ".join(parts))
    open(os.path.join(out_dir, "map_tables.md"), "w").write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
