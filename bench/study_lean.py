#!/usr/bin/env python3
"""Quasi-static lean part of QF1 in wagon2's unrolled frame (docs/study.md, "Why"):
QF1_lean = v^2 H_b H TV(f') / (2 b0 l0 Lc), TV(f') = |f'(0)| + int_0^1 |f''| + |f'(1)|.
Usage: bench/study_lean.py SWEEP_DIR   (reads table1.csv, table3.csv, qf1.csv of a sweep report)."""
import csv, sys
d = sys.argv[1]
H_b, b0, Ls, La = 1.5, 0.75, 50.0, 100.0   # problems/vehicles/wagon2.ini, seed routes
def rows(name): return list(csv.DictReader(open(f"{d}/{name}")))
t1 = {r["case"]: r for r in rows("table1.csv")}
q = {r["case"]: r for r in rows("qf1.csv")}
A = {}
for r in rows("table3.csv"):
    if r["ours"]: A.setdefault(r["case"], {})[int(r["coefficient"][1:])] = float(r["ours"])
def tv(coef, n=20000):
    d1 = lambda x: sum(i * (i - 1) * (i - 2) * a * x ** (i - 3) for i, a in coef.items())
    d2 = lambda x: sum(i * (i - 1) * (i - 2) * (i - 3) * a * x ** (i - 4) for i, a in coef.items() if i > 3)
    return abs(d1(0.0)) + abs(d1(1.0)) + sum(abs(d2((k + 0.5) / n)) for k in range(n)) / n
std = {9: {9: -5 / 18, 8: 5 / 4, 7: -2, 6: 7 / 6}, 11: {11: 7 / 11, 10: -7 / 2, 9: 15 / 2, 8: -15 / 2, 7: 3}}
print("case,tv_std,lean_std,qf1_std,share_std,tv_opt,lean_opt,qf1_opt,share_opt,lean_par,qf1_par")
for c, r in t1.items():
    v, H, l0, n = float(r["v_m_s"]), float(r["H_m"]), float(r["l0_m"]), int(r["degree"])
    k = v * v * H_b * H / (2 * b0 * l0 * (Ls + l0 + La))
    ts = tv(std[n]); to = tv(A[c]) if c in A else float("nan")
    qs, qo, qp = (float(q[c][x]) if q[c][x] else float("nan") for x in ("qf1_standard", "qf1_optimum", "qf1_parabola"))
    print(f"{c},{ts:.4f},{k*ts:.6f},{qs:.6f},{k*ts/qs:.3f},{to:.4f},{k*to:.6f},{qo:.6f},{k*to/qo:.3f},{2*k:.6f},{qp:.6f}")
