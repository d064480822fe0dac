# Independent evaluation of the printed PAC2002 pure-slip formulas (Pacejka 2006 eq. 4.E9-4.E30)
# at FNOMIN, zero camber, for hmmwv__pactest.tir; dfz = 0 so only the *1 coefficients remain.
import math
Fz = Fz0 = 4850.0
PCX1, PDX1, PEX1, PEX4, PKX1, PHX1, PVX1 = 1.6411, 1.1739, 0.46403, -3.7604e-005, 22.303, 0.0012297, -8.8098e-006
PCY1, PDY1, PEY1, PEY3, PKY1, PKY2, PHY1, PVY1 = 1.3507, 1.0489, -0.0074722, -9.9935, -21.92, 2.0012, 0.0026747, 0.037318
sgn = lambda x: -1.0 if x < 0 else 1.0
def mf(B, C, D, E, x):
    return D * math.sin(C * math.atan(B * x - E * (B * x - math.atan(B * x))))
def fx(kappa):
    kx = kappa + PHX1
    Cx, Dx = PCX1, PDX1 * Fz
    Ex = min(PEX1 * (1 - PEX4 * sgn(kx)), 1.0)
    Kx = Fz * PKX1
    return mf(Kx / (Cx * Dx), Cx, Dx, Ex, kx) + Fz * PVX1
def fy_iso(alpha_iso):
    ay = alpha_iso + PHY1
    Cy, Dy = PCY1, PDY1 * Fz
    Ey = min(PEY1 * (1 - PEY3 * sgn(ay)), 1.0)
    Ky = PKY1 * Fz0 * math.sin(2 * math.atan(Fz / (PKY2 * Fz0)))
    return mf(Ky / (Cy * Dy), Cy, Dy, Ey, ay) + Fz * PVY1
for a in [-0.15, -0.02, 0.01, 0.05, 0.3]:
    print("alpha_ours", a, "Fy", repr(fy_iso(-a)))
for k in [-0.5, -0.05, 0.02, 0.1, 0.8]:
    print("kappa", k, "Fx", repr(fx(k)))
# Pure aligning moment Mz0 = -t*Fy0 + Mzr (Pacejka 2006 eq. 4.E31-4.E49) at FNOMIN, gamma = 0
R0 = 0.344
QBZ1, QBZ9, QBZ10, QCZ1, QDZ1, QDZ6, QEZ1, QEZ4, QHZ1 = 10.904, 8.9846, 0.0, 1.2136, 0.093509, -0.0067783, -1.5697, 0.26711, 0.0047326
def mz_iso(alpha):
    ay = alpha + PHY1
    Cy, Dy = PCY1, PDY1 * Fz
    Ey = min(PEY1 * (1 - PEY3 * sgn(ay)), 1.0)
    Ky = PKY1 * Fz0 * math.sin(2 * math.atan(Fz / (PKY2 * Fz0)))
    By = Ky / (Cy * Dy)
    SVy = Fz * PVY1
    fy0 = mf(By, Cy, Dy, Ey, ay) + SVy
    at = alpha + QHZ1
    Bt, Ct, Dt = QBZ1, QCZ1, Fz * QDZ1 * R0 / Fz0
    Et = min(QEZ1 * (1 + QEZ4 * (2 / math.pi) * math.atan(Bt * Ct * at)), 1.0)
    t = Dt * math.cos(Ct * math.atan(Bt * at - Et * (Bt * at - math.atan(Bt * at)))) * math.cos(alpha)
    ar = alpha + PHY1 + SVy / Ky
    Br = QBZ9 + QBZ10 * By * Cy
    Dr = Fz * QDZ6 * R0
    mzr = Dr * math.cos(math.atan(Br * ar)) * math.cos(alpha)
    return -t * fy0 + mzr
for a in [-0.05, 0.02, 0.1]:
    print("alpha_ours", a, "Mz", repr(mz_iso(-a)))
# Combined slip (Pacejka 2006 eq. 4.E50-4.E67) at FNOMIN, gamma = 0; mu scaling lam = road_mu/mu_ref
RBX1, RBX2, RCX1, REX1, RHX1 = 13.276, -13.778, 1.2568, 0.65225, 0.0050722
RBY1, RBY2, RBY3, RCY1, REY1, RHY1 = 7.1433, 9.1916, -0.027856, 1.0719, -0.27572, 5.7448e-006
RVY1, RVY4, RVY5, RVY6 = -0.027825, 12.12, 1.9, -10.704
def w(B, C, E, x):
    return math.cos(C * math.atan(B * x - E * (B * x - math.atan(B * x))))
def combined(alpha_ours, kappa, mu):
    a = -alpha_ours
    lmx, lmy = mu / PDX1, mu / PDY1
    kx = kappa + PHX1
    Dx = PDX1 * lmx * Fz
    Ex = min(PEX1 * (1 - PEX4 * sgn(kx)), 1.0)
    fx0 = mf(Fz * PKX1 / (PCX1 * Dx), PCX1, Dx, Ex, kx) + Fz * PVX1 * lmx
    ay = a + PHY1
    Dy = PDY1 * lmy * Fz
    Ey = min(PEY1 * (1 - PEY3 * sgn(ay)), 1.0)
    Ky = PKY1 * Fz0 * math.sin(2 * math.atan(Fz / (PKY2 * Fz0)))
    fy0 = mf(Ky / (PCY1 * Dy), PCY1, Dy, Ey, ay) + Fz * PVY1 * lmy
    Bxa = RBX1 * math.cos(math.atan(RBX2 * kappa))
    gxa = w(Bxa, RCX1, REX1, a + RHX1) / w(Bxa, RCX1, REX1, RHX1)
    Byk = RBY1 * math.cos(math.atan(RBY2 * (a - RBY3)))
    gyk = w(Byk, RCY1, REY1, kappa + RHY1) / w(Byk, RCY1, REY1, RHY1)
    svyk = PDY1 * lmy * Fz * RVY1 * math.cos(math.atan(RVY4 * a)) * math.sin(RVY5 * math.atan(RVY6 * kappa))
    return gxa * fx0, gyk * fy0 + svyk
for (a, k, mu) in [(-0.09, -0.12, 0.8), (0.05, 0.05, 0.9), (0.1, -0.3, 0.5), (-0.2, 0.1, 1.0)]:
    fx, fy = combined(a, k, mu)
    print("combined", (a, k, mu), repr(fx), repr(fy), math.hypot(fx, fy) / (mu * Fz))
# Mz at kappa = 0 including the s*Fx term of eq. 4.E71 (Fx = Gxa*Fx0(0) from the shift SHx)
SSZ1, SSZ2 = 0.033372, 0.0043624
for a in [-0.05, 0.02, 0.1]:
    fx, fy = combined(a, 0.0, PDY1)
    # combined() scales x by mu/PDX1: redo Fx with lmx = 1 (road_mu = mu_ref_y for this check)
    mu = PDY1
    s = R0 * (SSZ1 + SSZ2 * fy / Fz0)
    print("alpha_ours", a, "Mz_full", repr(mz_iso(-a) + s * fx), "fx", fx, "fy", fy)
