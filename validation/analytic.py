"""Analytic solutions shared by the validation scripts (validate.py, schemes.py)."""
import math

import numpy as np

# Start-up plane Poiseuille flow of cases/poiseuille_2d.toml (Morris, Fox & Zhu 1997, eq. 21):
# channel width L [m], kinematic viscosity NU [m²/s], body force F [m/s²]; V0 the steady
# centreline speed.
L, NU, F = 1e-3, 1e-6, 2e-4
V0 = F * L * L / (8 * NU)


def u_exact(y, t):
    """Velocity at height y (0 ≤ y ≤ L) and time t after the force is switched on (200 terms)."""
    u = F / (2 * NU) * y * (L - y)
    for k in range(200):
        m = 2 * k + 1
        u -= 4 * F * L * L / (NU * math.pi ** 3 * m ** 3) * np.sin(m * math.pi * y / L) * math.exp(-m * m * math.pi ** 2 * NU * t / L ** 2)
    return u
