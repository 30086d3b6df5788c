"""A plantar soft-tissue layer with lateral coupling: a Pasternak foundation on a fine grid.

Needs: Python 3.9+, numpy.

On each grid point of the sole (spacing h, material coordinates of the foot), the surface
deflection w (compression, m, positive into the foot) carries the pressure

    p = f(w) - G lap(w)

where f is the local law of the layer (per point stiffness k, thickness t) and G the shear
modulus of the coupling layer (G = k l^2, l the coupling length). The ground is a rigid plane:
with g the penetration of the undeformed surface below it, contact requires w >= g, p >= 0 and
p (w - g) = 0. Solved by projected, over-relaxed red-black Gauss-Seidel with one Newton step
per point per sweep; the coupling ends at the outline (no shear across the foot's edge).
"""

import numpy as np

D_REF_M = 0.005  # reference depth of the power law (the stiffening exponent's reference), m


class Law:
    """Local law f(w) and its slope, per point.

    kind "exp": f = k t / b (exp(b w / t) - 1), a mildly stiffening strain law (small-strain
    stiffness k); kind "power": f = k d_ref sgn(w) |w / d_ref|^n.
    """

    def __init__(self, kind, k, t, b=1.5, n=1.0):
        self.kind, self.k, self.t, self.b, self.n = kind, k, t, b, n

    def eval(self, w, k, t):
        if self.kind == "exp":
            e = np.exp(np.clip(self.b * w / t, -50, 50))
            return k * t / self.b * (e - 1.0), k * e
        a = np.abs(w) / D_REF_M
        return k * D_REF_M * np.sign(w) * a**self.n, k * self.n * a ** (self.n - 1.0)


class Layer:
    def __init__(self, mask, h, law, coupling_m):
        self.mask = mask
        self.h = h
        self.law = law
        self.a = float(np.mean(law.k[mask])) * coupling_m**2 / h**2  # G / h^2
        m = mask.astype(float)
        nb = np.zeros_like(m)
        nb[1:, :] += m[:-1, :]
        nb[:-1, :] += m[1:, :]
        nb[:, 1:] += m[:, :-1]
        nb[:, :-1] += m[:, 1:]
        self.nb = nb * m
        yy, xx = np.indices(mask.shape)
        self.colour = [((yy + xx) % 2 == c) & mask for c in (0, 1)]
        self.pad = int(np.ceil(8 * coupling_m / h)) + 2

    @staticmethod
    def _nsum(w):
        s = np.zeros_like(w)
        s[1:, :] += w[:-1, :]
        s[:-1, :] += w[1:, :]
        s[:, 1:] += w[:, :-1]
        s[:, :-1] += w[:, 1:]
        return s

    def solve(self, g, w, omega=1.6, tol=2e-8, max_sweeps=500):
        """Pressure p (Pa) for penetration g (m); w is the warm start and is updated in place.
        Returns (w, p, sweeps)."""
        p = np.zeros_like(g)
        touch = (g > 0) & self.mask
        if not touch.any():
            w[:] = 0.0
            return w, p, 0
        rows = np.nonzero(touch.any(axis=1))[0]
        cols = np.nonzero(touch.any(axis=0))[0]
        r0, r1 = max(rows[0] - self.pad, 0), min(rows[-1] + self.pad + 1, g.shape[0])
        c0, c1 = max(cols[0] - self.pad, 0), min(cols[-1] + self.pad + 1, g.shape[1])
        win = (slice(r0, r1), slice(c0, c1))
        keep = np.zeros_like(self.mask)
        keep[win] = True
        w[~keep] = 0.0
        mask = self.mask[win]
        ws = w[win]  # a view: updates land in w
        gs = np.where(mask, g[win], -np.inf)
        nb = self.nb[win]
        k, t = self.law.k[win], self.law.t[win]
        parts = []
        for c in self.colour:
            cs = c[win]
            parts.append((cs, k[cs], t[cs], nb[cs], gs[cs]))
        a = self.a
        sweeps = 0
        for sweeps in range(1, max_sweeps + 1):
            change = 0.0
            for cs, kc, tc, nbc, gc in parts:
                S = self._nsum(ws)[cs]
                wc = ws[cs]
                f, fp = self.law.eval(wc, kc, tc)
                step = (f + a * (nbc * wc - S)) / (fp + a * nbc)
                new = np.maximum(wc - omega * step, gc)
                if new.size:
                    change = max(change, float(np.abs(new - wc).max()))
                ws[cs] = new
            if change < tol:
                break
        f, _ = self.law.eval(ws[mask], k[mask], t[mask])
        pm = a * (nb * ws - self._nsum(ws))
        pm[mask] += f
        contact = (ws <= gs + 1e-12) & mask
        p[win] = np.where(contact, np.maximum(pm, 0.0), 0.0)
        return w, p, sweeps
