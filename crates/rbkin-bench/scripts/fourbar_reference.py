#!/usr/bin/env python3
# Independent check of the four-bar crank angle (python3 crates/rbkin-bench/scripts/fourbar_reference.py, ~10 s): 1-DOF Lagrange equation in the crank
# angle θ, M(θ) θ'' + ½ M'(θ) θ'² + V'(θ) = 0, loop closed by circle intersection,
# derivatives by central differences, RK4 with h = 1/4800 s.
import math
g = 9.81
O4 = (0.3, 0.0)
m = (0.1, 0.3, 0.25); L = (0.1, 0.3, 0.25); I = tuple(mi * li * li / 12 for mi, li in zip(m, L))
def pose(th):
    A = (0.1 * math.cos(th), 0.1 * math.sin(th))
    dx, dy = O4[0] - A[0], O4[1] - A[1]
    d = math.hypot(dx, dy); ux, uy = dx / d, dy / d
    a = (0.09 - 0.0625 + d * d) / (2 * d); h = math.sqrt(0.09 - a * a)
    B = (A[0] + ux * a - uy * h, A[1] + uy * a + ux * h)
    G = [(A[0] / 2, A[1] / 2), ((A[0] + B[0]) / 2, (A[1] + B[1]) / 2), ((O4[0] + B[0]) / 2, (O4[1] + B[1]) / 2)]
    phi = [th, math.atan2(B[1] - A[1], B[0] - A[0]), math.atan2(B[1] - O4[1], B[0] - O4[0])]
    return G, phi, B
def unwrap(a, ref):
    while a - ref > math.pi: a -= 2 * math.pi
    while a - ref < -math.pi: a += 2 * math.pi
    return a
def jac(th, e=1e-5):
    Gp, pp, _ = pose(th + e); Gm, pm, _ = pose(th - e); G0, p0, _ = pose(th)
    dG = [((a[0] - b[0]) / (2 * e), (a[1] - b[1]) / (2 * e)) for a, b in zip(Gp, Gm)]
    dp = [(unwrap(a, c) - unwrap(b, c)) / (2 * e) for a, b, c in zip(pp, pm, p0)]
    return dG, dp
def M(th):
    dG, dp = jac(th)
    return sum(mi * (x * x + y * y) + Ii * w * w for mi, Ii, (x, y), w in zip(m, I, dG, dp))
def V(th):
    G, _, _ = pose(th)
    return sum(mi * g * y for mi, (x, y) in zip(m, G))
def rhs(th, w, e=1e-4):
    Mp = (M(th + e) - M(th - e)) / (2 * e)
    dG, _ = jac(th)
    Vp = sum(mi * g * y for mi, (x, y) in zip(m, dG))
    return w, (-0.5 * Mp * w * w - Vp) / M(th)
th, w = math.pi / 3, 0.0
G, _, B = pose(th); print("B", B, "E0", V(th))
h = 1 / 4800; out = []
for k in range(1, 48001):
    k1 = rhs(th, w); k2 = rhs(th + h / 2 * k1[0], w + h / 2 * k1[1]); k3 = rhs(th + h / 2 * k2[0], w + h / 2 * k2[1]); k4 = rhs(th + h * k3[0], w + h * k3[1])
    th += h / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0]); w += h / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
    if k % 4800 == 0:
        a = math.atan2(math.sin(th), math.cos(th)); out.append(a)
        print(k // 4800, a, "E", 0.5 * M(th) * w * w + V(th))
