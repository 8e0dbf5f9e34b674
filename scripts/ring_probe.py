#!/usr/bin/env python3
"""Can a first stage whose features a roll leaves alone bring the look-at
starts over the desired view? Intensity histograms over rings about the
principal point are such features: a turn about the optical axis maps each
ring onto itself. This probe servos 5 of the 6 degrees of freedom (the rings
do not see the roll) on them, from the look-at draws (histvs study compare
--draws-kind look-at, docs/basin.md), and prints, per draw, how far the
camera ends from the desired view up to the roll: its translation, and the
angle between its optical axis and the desired one.

The rings are hat windows in the radius (the last one vanishing at the
inscribed disc's edge), the bins hat B-splines; the Jacobian is the kernel
form, the derivative taken on the windows (docs/derivation.md
[kernel-form]): dh_b/dt = sum_x phi(I(x) - b) (grad w . u' + w div u'), with
u' the image motion of a point at the constant depth. The law is the
default's first stage's (LM with the adaptive damping from mu = 1, the step
bound of 0.25 Z and 0.25 rad per period, lambda dt = 0.3).

Usage: PYTHONPATH=build/release/python /usr/bin/python3 scripts/ring_probe.py
           [--scenario look-at-plane] [--max-roll 180] [--draws 20] [--rings 5] [--bins 16]
"""
import argparse
import sys

try:
    import numpy as np
except ImportError:
    sys.exit("ring_probe.py needs numpy: apt-get install python3-numpy, and run it with /usr/bin/python3")

import histvs


def blur(img, sigma):
    r = int(3 * sigma + 0.5)
    k = np.exp(-np.arange(-r, r + 1) ** 2 / (2 * sigma * sigma))
    k /= k.sum()
    out = np.apply_along_axis(lambda m: np.convolve(m, k, mode="same"), 1, img)
    return np.apply_along_axis(lambda m: np.convolve(m, k, mode="same"), 0, out)


class Rings:
    """Intensity histograms over rings about the principal point, and their Jacobian."""

    def __init__(self, cam, width, height, rings, bins, sigma=1.0, eps=1e-6):
        self.cam, self.K, self.B, self.sigma, self.eps = cam, rings, bins, sigma, eps
        yy, xx = np.mgrid[0:height, 0:width].astype(float)
        r = np.hypot(xx - cam.u0, yy - cam.v0)
        radius = min(cam.u0, cam.v0, width - 1 - cam.u0, height - 1 - cam.v0) - 3
        self.inside = r < radius
        self.d = radius / rings
        t = r[self.inside] / self.d
        self.k0 = np.floor(t).astype(int)
        f = t - self.k0
        self.k1 = np.minimum(self.k0 + 1, rings - 1)
        self.w0 = 1 - f  # ring k0's hat
        self.w1 = np.where(self.k0 + 1 < rings, f, 0.0)  # ring k0 + 1's
        self.dw0 = np.full_like(f, -1 / self.d)
        self.dw1 = np.where(self.k0 + 1 < rings, 1 / self.d, 0.0)
        self.x = (xx[self.inside] - cam.u0) / cam.px
        self.y = (yy[self.inside] - cam.v0) / cam.py
        self.n = np.repeat(np.bincount(self.k0, self.w0, rings) + np.bincount(self.k1, self.w1, rings), bins)

    def compute(self, img, z):
        cam, x, y, K, B = self.cam, self.x, self.y, self.K, self.B
        zero = 0 * x
        lx = np.stack([-1 / z + zero, zero, x / z, x * y, -(1 + x * x), y], 1)
        ly = np.stack([zero, -1 / z + zero, y / z, 1 + y * y, -x * y, -x], 1)
        div = np.stack([zero, zero, 2 / z + zero, 3 * y, -3 * x, zero], 1)
        du, dv = x * cam.px, y * cam.py
        radial = (du[:, None] * cam.px * lx + dv[:, None] * cam.py * ly) / (np.hypot(du, dv)[:, None] + 1e-9)
        t = np.clip(blur(img.astype(float), self.sigma)[self.inside] * B / 256.0 - 0.5, 0, B - 1 - 1e-9)
        b0 = np.floor(t).astype(int)
        fb = t - b0
        h, J = np.zeros(K * B), np.zeros((K * B, 6))
        for k, w, dw in ((self.k0, self.w0, self.dw0), (self.k1, self.w1, self.dw1)):
            for b, wb in ((b0, 1 - fb), (np.minimum(b0 + 1, B - 1), fb)):
                row = k * B + b
                h += np.bincount(row, w * wb, K * B)
                for c in range(6):
                    J[:, c] += np.bincount(row, wb * (dw * radial[:, c] + w * div[:, c]), K * B)
        return h / self.n, J / self.n[:, None]


def ring_stage(rings, renderer, desired, wMc, z, dt=0.04, lam=7.5, max_iterations=400):
    sq_d = np.sqrt(desired + rings.eps)
    mu, previous, quiet = 1.0, None, 0
    for it in range(max_iterations):
        h, Jh = rings.compute(renderer.render(histvs.inverse(wMc))[0], z)
        sq = np.sqrt(h + rings.eps)
        e = sq - sq_d
        J = (Jh / (2 * sq[:, None]))[:, :5]  # the rings do not see the roll
        error = float(e @ e)
        if previous is not None:
            mu = max(1e-3, mu * 0.5) if error < previous else min(10.0, mu * 4)
        previous = error
        H = J.T @ J
        v = np.zeros(6)
        v[:5] = -lam * np.linalg.solve(H + mu * np.diag(np.diag(H)), J.T @ e)
        scale = max(np.linalg.norm(v[:3]) * dt / (0.25 * z), np.linalg.norm(v[3:]) * dt / 0.25)
        if scale > 1:
            v /= scale
        quiet = quiet + 1 if np.linalg.norm(v[:3]) / z < 0.002 and np.linalg.norm(v[3:]) < 0.002 else 0
        if quiet >= 5:
            break
        wMc = histvs.compose(wMc, histvs.exp_se3(v * dt))
    return wMc, it + 1


def aside(cdMo, wMc):
    """Translation (m) and tilt of the optical axis (deg) from the desired camera."""
    cdMc = histvs.compose(cdMo, wMc)
    return np.linalg.norm(cdMc[:3, 3]), np.degrees(np.arccos(np.clip(cdMc[2, 2], -1, 1)))


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--scenario", default="look-at-plane")
    p.add_argument("--max-roll", type=float, default=180)
    p.add_argument("--draws", type=int, default=20)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--rings", type=int, default=5)
    p.add_argument("--bins", type=int, default=16)
    a = p.parse_args()
    s = histvs.scenario(a.scenario)
    renderer = histvs.make_renderer(s.scene)
    d, cdMo = s.scene.distance_m, s.scene.desired_pose
    rings = Rings(renderer.camera, renderer.width, renderer.height, a.rings, a.bins)
    desired, _ = rings.compute(renderer.render(cdMo)[0], d)
    near = 0
    for i in range(a.draws):
        draw = histvs.draw_look_at(a.seed, i, d, 1.0, a.max_roll)
        wMc = histvs.compose(histvs.inverse(cdMo), histvs.pose_from_vector(histvs.look_at_offset(draw, d)))
        t0, tilt0 = aside(cdMo, wMc)
        wMc, n = ring_stage(rings, renderer, desired, wMc, d)
        t1, tilt1 = aside(cdMo, wMc)
        near += t1 < 0.03 and tilt1 < 3
        print(f"draw {i:3d}: {100 * t0:5.1f} cm, {tilt0:4.1f} deg aside -> after {n:3d} iterations "
              f"{100 * t1:5.1f} cm, {tilt1:4.1f} deg", flush=True)
    print(f"{a.scenario}, {a.rings} rings x {a.bins} bins: {near} of {a.draws} draws end within 3 cm and 3 deg "
          f"of the desired view (up to the roll)")


if __name__ == "__main__":
    main()
