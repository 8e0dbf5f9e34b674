#!/usr/bin/env python3
"""How well can the roll about the optical axis be read from the whole image
before any grid is used? For each look-at draw (histvs study compare
--draws-kind look-at, docs/basin.md) this renders the desired and the
initial view and compares three estimators of the roll with the drawn one:

- global: the circular correlation of the whole disc's gradient-orientation
  histograms (magnitude-weighted, 72 bins), whose shift is the roll;
- sectors: 36 sectors of two rings about the principal point, a
  gradient-orientation histogram each; a roll by k sectors shifts both the
  sectors and the orientations by k, so the shift of least Matusita distance
  is the roll;
- search: the current image turned about the principal point by each
  multiple of 15 deg (exact for a roll, whatever the scene) and compared with
  the desired one by the default method's first stage (its feature error,
  both images kept to the inscribed disc).

The drawn roll is the twist about the optical axis of the initial camera's
rotation (draws.hpp). Prints, per estimator, the median error and the
number of draws within 15, 30 and 45 deg.

Usage: PYTHONPATH=build/release/python /usr/bin/python3 scripts/roll_estimates.py
           [--scenario look-at-plane] [--max-roll 180] [--draws 100] [--seed 1]
"""
import argparse
import sys

try:
    import numpy as np
except ImportError:
    sys.exit("roll_estimates.py needs numpy: apt-get install python3-numpy, and run it with /usr/bin/python3")

import histvs


def gradients(img):
    i = img.astype(float)
    gx, gy = np.zeros_like(i), np.zeros_like(i)
    gx[:, 1:-1] = (i[:, 2:] - i[:, :-2]) / 2
    gy[1:-1, :] = (i[2:, :] - i[:-2, :]) / 2
    return np.hypot(gx, gy), np.arctan2(gy, gx)


def bilinear(img, u, v, outside):
    """img sampled at (u, v) (columns, rows), `outside` beyond its pixels."""
    h, w = img.shape
    inside = (u >= 0) & (v >= 0) & (u <= w - 1) & (v <= h - 1)
    u, v = np.clip(u, 0, w - 1), np.clip(v, 0, h - 1)
    u0, v0 = np.minimum(np.floor(u).astype(int), w - 2), np.minimum(np.floor(v).astype(int), h - 2)
    fu, fv = u - u0, v - v0
    out = ((1 - fv) * ((1 - fu) * img[v0, u0] + fu * img[v0, u0 + 1]) +
           fv * ((1 - fu) * img[v0 + 1, u0] + fu * img[v0 + 1, u0 + 1]))
    return np.where(inside, out, outside)


def vote(rows, position, weight, bins, shape):
    """Linear votes of `position` (in bins, circular) into a (rows, bins) histogram."""
    h = np.zeros(shape)
    k0 = np.floor(position).astype(int)
    f = position - k0
    np.add.at(h, (rows, k0 % bins), weight * (1 - f))
    np.add.at(h, (rows, (k0 + 1) % bins), weight * f)
    return h


class Geometry:
    def __init__(self, camera, width, height):
        yy, xx = np.mgrid[0:height, 0:width].astype(float)
        # normalised coordinates, so that a turn about the optical axis is a rotation of them
        self.x, self.y = (xx - camera.u0) / camera.px, (yy - camera.v0) / camera.py
        self.camera = camera
        r_pix = np.hypot(xx - camera.u0, yy - camera.v0)
        self.radius = min(camera.u0, camera.v0, width - 1 - camera.u0, height - 1 - camera.v0) - 2
        self.disc = r_pix < self.radius
        self.ring = np.where(r_pix < self.radius / 2, 0, 1)
        self.sector = ((np.arctan2(yy - camera.v0, xx - camera.u0) / (2 * np.pi) * 36) % 36).astype(int)

    def turned(self, img, roll_deg):
        """The image a camera turned by -roll_deg about its optical axis sees (beyond the view: mid-grey)."""
        c, s = np.cos(np.radians(-roll_deg)), np.sin(np.radians(-roll_deg))
        xs, ys = c * self.x - s * self.y, s * self.x + c * self.y
        u, v = xs * self.camera.px + self.camera.u0, ys * self.camera.py + self.camera.v0
        return np.clip(np.rint(bilinear(img.astype(float), u, v, 128.0)), 0, 255).astype(np.uint8)

    def masked(self, img):
        out = img.copy()
        out[~self.disc] = 128
        return out


def global_histogram(g, img):
    m, phi = gradients(img)
    keep = g.disc
    h = vote(np.zeros(keep.sum(), int), (phi[keep] / (2 * np.pi) * 72) % 72, m[keep], 72, (1, 72))[0]
    return h / h.sum()


def sector_histograms(g, img):
    m, phi = gradients(img)
    keep = g.disc & (np.hypot(g.x * g.camera.px, g.y * g.camera.py) > 8)
    rows = g.ring[keep] * 36 + g.sector[keep]
    h = vote(rows, (phi[keep] / (2 * np.pi) * 36) % 36, m[keep], 36, (72, 36)).reshape(2, 36, 36)
    return h / (h.sum(axis=2, keepdims=True) + 1e-12)


def wrap(deg):
    return (deg + 180) % 360 - 180


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--scenario", default="look-at-plane")
    p.add_argument("--max-roll", type=float, default=180)
    p.add_argument("--draws", type=int, default=100)
    p.add_argument("--seed", type=int, default=1)
    a = p.parse_args()
    s = histvs.scenario(a.scenario)
    renderer = histvs.make_renderer(s.scene)
    d = s.scene.distance_m
    cdMo = np.eye(4)
    cdMo[2, 3] = d
    desired, _ = renderer.render(cdMo)
    g = Geometry(renderer.camera, renderer.width, renderer.height)
    stage = histvs.method("histogram-orientation-photometric").stages[0]
    feature = histvs.make_feature(stage, renderer.camera, renderer.width, renderer.height)
    feature.set_desired(g.masked(desired), z=d)
    hd, sd = global_histogram(g, desired), sector_histograms(g, desired)
    candidates = np.arange(0, 360, 15)
    errors = {"global": [], "sectors": [], "search": []}
    for i in range(a.draws):
        draw = histvs.draw_look_at(a.seed, i, d, 1.0, a.max_roll)
        cdMc = histvs.pose_from_vector(histvs.look_at_offset(draw, d))
        current, _ = renderer.render(np.linalg.inv(cdMc) @ cdMo)
        # the drawn roll: the twist of c*Rc about the optical axis
        R = cdMc[:3, :3]
        w = np.sqrt(max(1e-12, 1 + np.trace(R))) / 2
        truth = wrap(np.degrees(2 * np.arctan2((R[1, 0] - R[0, 1]) / (4 * w), w)))
        hc = global_histogram(g, current)
        corr = [np.dot(hc, np.roll(hd, -k)) for k in range(72)]
        errors["global"].append(wrap(5 * int(np.argmax(corr)) - truth))
        sc = np.sqrt(sector_histograms(g, current))
        dist = [((sc - np.sqrt(np.roll(np.roll(sd, -k, axis=1), -k, axis=2))) ** 2).sum() for k in range(36)]
        errors["sectors"].append(wrap(10 * int(np.argmin(dist)) - truth))
        e = [feature.evaluate(g.masked(g.turned(current, b)), z=d).feature_error for b in candidates]
        errors["search"].append(wrap(candidates[int(np.argmin(e))] - truth))
        print(f"\rdraw {i + 1}/{a.draws}", end="", file=sys.stderr, flush=True)
    print(file=sys.stderr)
    print(f"{a.scenario}, {a.draws} look-at draws, roll <= {a.max_roll:g} deg, seed {a.seed}")
    print(f"{'estimator':10s} {'median |error| (deg)':>21s} {'<15':>5s} {'<30':>5s} {'<45':>5s}")
    for name, errs in errors.items():
        e = np.abs(np.array(errs))
        print(f"{name:10s} {np.median(e):21.1f} {(e < 15).sum():5d} {(e < 30).sum():5d} {(e < 45).sum():5d}")


if __name__ == "__main__":
    main()
