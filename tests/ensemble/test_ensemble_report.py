#!/usr/bin/python3
"""The report's sensitivity estimator (tools/ensemble_report.py) on models with
known first-order Sobol indices: the Ishigami function (a = 7, b = 0.1:
S1 = 0.3139, 0.4424, 0; Ishigami & Homma 1990, doi:10.1109/ISUMA.1990.151285;
values as in Saltelli et al. 2008, Global Sensitivity Analysis: The Primer,
Wiley, doi:10.1002/9780470725184) and a linear model (S1_i = a_i^2 / sum a_j^2
for independent uniform inputs); and the Ls unwrapping across Ls 0."""
import os
import math
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "tools"))
from ensemble_report import closest, first_order_indices, spearman, unwrap_ls, wetness  # noqa: E402

fails = 0


def check(ok, what):
    global fails
    print(("ok   " if ok else "FAIL ") + what)
    fails += 0 if ok else 1


rng = np.random.default_rng(1)
n = 20000
x = rng.uniform(-np.pi, np.pi, size=(n, 3))
y = np.sin(x[:, 0]) + 7 * np.sin(x[:, 1]) ** 2 + 0.1 * x[:, 2] ** 4 * np.sin(x[:, 0])
# analytic: V = a^2/8 + b pi^4/5 + b^2 pi^8/18 + 1/2; V1 = (1 + b pi^4/5)^2 / 2, V2 = a^2/8
a, b = 7.0, 0.1
V = a * a / 8 + b * np.pi ** 4 / 5 + b * b * np.pi ** 8 / 18 + 0.5
exact = np.array([(1 + b * np.pi ** 4 / 5) ** 2 / 2 / V, a * a / 8 / V, 0.0])
s = first_order_indices(x, y)
tol = 0.03  # binning bias ~ bins/n = 0.004 plus sampling error ~ 0.01 at n = 20000
check(np.allclose(exact, [0.3139, 0.4424, 0.0], atol=1e-4), f"Ishigami analytic S1 {np.round(exact, 4)}")
for i in range(3):
    check(abs(s[i] - exact[i]) < tol, f"Ishigami S1[{i}] = {s[i]:.4f} vs {exact[i]:.4f} (tol {tol})")
coef = np.array([1.0, 2.0, 3.0, 0.0])
xl = rng.uniform(0, 1, size=(4000, 4))
yl = xl @ coef
sl = first_order_indices(xl, yl)
exl = coef ** 2 / np.sum(coef ** 2)
check(np.all(np.abs(sl - exl) < 0.03), f"linear model S1 {np.round(sl, 3)} vs {np.round(exl, 3)}")
rho = spearman(xl, yl)
check(rho[2] > rho[1] > rho[0] > 0.1 and abs(rho[3]) < 0.05, f"linear model Spearman rho {np.round(rho, 3)} ordered like the coefficients")
# a constant output (no member has RSL) is correlated with nothing; ties take their mean rank
r0 = spearman(xl[:8], np.zeros(8))
check(np.isnan(r0).all(), f"constant output: Spearman rho {r0} all NaN")
rt = spearman(np.array([[1.0], [2.0], [3.0], [4.0]]), np.array([0.0, 0.0, 1.0, 1.0]))
check(abs(rt[0] - 2 / math.sqrt(5)) < 1e-12, f"tied output 0 0 1 1 against 1 2 3 4: rho {rt[0]:.6f} (exact 2/sqrt(5) = {2 / math.sqrt(5):.6f})")
u = unwrap_ls(np.array([350.0, 355.0, 5.0, 10.0]))
check(np.allclose(np.sort(u) - np.sort(u)[0], [0, 5, 15, 20]), f"Ls unwrapped across 0: {u}")
# wetness: quartiles and threshold counts of V_max, and log10 V_max ranked by |rho|
import contextlib, io  # noqa: E402
buf = io.StringIO()
xw = np.array([[1.0, 5.0], [2.0, 1.0], [3.0, 4.0], [4.0, 2.0], [5.0, 3.0]])
vw = np.array([1e-21, 1e-20, 1e-19, 1e-18, 1e-17])  # rises with input a, unrelated to b
with contextlib.redirect_stdout(buf):
    wetness(xw, ["a", "b"], vw, np.full(5, np.nan), np.full(5, np.nan))
out = buf.getvalue()
check(">= 1e-19 in 3, >= 1e-18 in 2 of 5" in out and "median" not in out and "quartiles 1e-20 1e-19 1e-18" in out,
      f"wetness: threshold counts and quartiles ({out.splitlines()[0].strip()})")
check("log10 V_max, Spearman rho: a +1.00, b -0.30" in out, f"wetness: a ranked first with rho +1 ({out.splitlines()[-1].strip()})")
# closest member: the smallest worst-date distance in sd, circular across Ls 0, members
# without RSL left out, a missing date 180 deg away, the pulse count breaking a tie
obs = {"onset": (350.0, 10.0), "fade": (40.0, 5.0), "pulses": 2}
on = np.array([5.0, 340.0, 355.0, 345.0, np.nan])
st = np.full(5, np.nan)
fa = np.array([45.0, 60.0, 45.0, 45.0, 40.0])
npu = np.array([3, 2, 2, 2, 2])
has = np.array([True, True, True, False, True])
c = closest(obs, on, st, fa, npu, has)
# member 0: max(15/10, 5/5) = 1.5; 1: max(1, 4) = 4; 2: max(0.5, 1) = 1; 3: no RSL; 4: no onset (18)
check(c is not None and c[0] == 2 and abs(c[1] - 1.0) < 1e-12, f"closest member across Ls 0: {c} (member 2, 1 sd)")
c2 = closest(obs, np.array([352.0, 348.0]), np.full(2, np.nan), np.array([41.0, 39.0]), np.array([3, 2]),
             np.array([True, True]))
check(c2 is not None and c2[0] == 1, f"equal distances (0.2 sd): the member with the observed pulse count wins: {c2}")
c3 = closest(obs, np.array([np.nan, 200.0]), st[:2], np.array([40.0, 40.0]), npu[:2], np.array([True, True]))
check(c3 is not None and c3[0] == 1 and abs(c3[1] - 15.0) < 1e-12 and closest(obs, np.array([np.nan]), st[:1], fa[:1], npu[:1],
      np.array([True]))[1] == 18.0, f"a missing onset counts 180 deg (18 sd), worse than one 150 deg off (15 sd): {c3}")
check(closest(None, on, st, fa, npu, has) is None and closest(obs, on, st, fa, npu, np.zeros(5, bool)) is None,
      "no observations, or no member with RSL: no closest member")
print(f"{fails} failed")
sys.exit(1 if fails else 0)
