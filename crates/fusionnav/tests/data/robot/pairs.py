#!/usr/bin/env python3
"""Picks start/goal pairs for the robot-model tests on the ROS maps (tb3_sandbox, depot).

Usage: pairs.py SEED COUNT OUT_DIR [--narrow] [--maps a,b] [--robots tb3,r25]   (numpy + scipy)

Maps (tests/data/ros, their SOURCE.md): tb3_sandbox, depot (the maps debugged on) and
willow-full-0.05 (held out: never debugged on); default tb3_sandbox,depot. Robots: tb3, r25.

For each map and robot (TurtleBot3 Burger r = 0.105 m; a 0.25 m robot): the robot's centre may
be where the Euclidean distance from a cell centre to the nearest blocked (occupied or unknown)
cell centre is at least the derived collision radius R = r + sqrt(2) l (l the local cell, as
nav::robot derives it); start and goal need R + 0.1 m. Pairs are drawn with a seeded generator,
in one connected component of that space, with a breadth-first (8-connected, steps of one cell) distance in
[dmin, dmax]. With --narrow, the first pair of each (map, robot) must pass a passage narrower
than three robot diameters: start and goal lie in different components of {distance >= 3 r}
(every route has a point whose distance to the walls is below 3 r, a gap below 6 r) but in the
same component of {distance >= R}.
"""
import sys, os, math
import numpy as np
from scipy import ndimage

HERE = os.path.dirname(os.path.abspath(__file__))
ROS = os.path.join(HERE, "..", "ros")
# name: (origin x, origin y, free_thresh) as in the map's YAML.
MAPS = {"tb3_sandbox": (-10.0, -10.0, 0.196), "depot": (0.0, 0.0, 0.25),
        "willow-full-0.05": (0.0, 0.0, 0.196)}
ROBOTS = {
    # name: (toml [robot] body, radius, local cell, geodesic range m, time limit s)
    # TurtleBot3 Burger: turtlebot3_navigation's dwa_local_planner_params_burger.yaml.
    "tb3": ("radius = 0.105\nmax_vel_x = 0.22\nmax_vel_theta = 2.84\nacc_lim_x = 2.5\nacc_lim_theta = 3.2\nrotate_in_place = true\n",
            0.105, 0.025, (1.5, 3.5), 60.0),
    "r25": ("radius = 0.25\nmax_vel_x = 1.0\nmax_vel_theta = 2.0\nacc_lim_x = 1.0\nacc_lim_theta = 2.0\n",
            0.25, 0.05, (3.0, 7.0), 60.0),
}
RES = 0.05


def read_pgm(path):
    with open(path, "rb") as f:
        data = f.read()
    tokens, i = [], 0
    while len(tokens) < 4:
        while data[i:i + 1].isspace():
            i += 1
        if data[i:i + 1] == b"#":
            while data[i:i + 1] not in (b"\n", b""):
                i += 1
            continue
        j = i
        while not data[j:j + 1].isspace():
            j += 1
        tokens.append(data[i:j])
        i = j
    w, h = int(tokens[1]), int(tokens[2])
    img = np.frombuffer(data[i + 1:i + 1 + w * h], dtype=np.uint8).reshape(h, w)
    return img[::-1, :]  # grid row 0 = bottom


def free_mask(name):
    img = read_pgm(os.path.join(ROS, name + ".pgm")).astype(float)
    p = (255.0 - img) / 255.0
    return p <= MAPS[name][2]


def main():
    seed, count, out = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
    narrow = "--narrow" in sys.argv
    def opt(flag, default):
        return sys.argv[sys.argv.index(flag) + 1].split(",") if flag in sys.argv else default
    maps = opt("--maps", ["tb3_sandbox", "depot"])
    robots = opt("--robots", list(ROBOTS))
    rng = np.random.default_rng(seed)
    os.makedirs(out, exist_ok=True)
    rel = os.path.relpath(ROS, out)
    for mname in maps:
        ox, oy, _ = MAPS[mname]
        free = free_mask(mname)
        edt = ndimage.distance_transform_edt(free) * RES
        for rname in robots:
            body, r, l, (dmin, dmax), tlim = ROBOTS[rname]
            big_r = r + math.sqrt(2) * l
            ok = edt >= big_r
            lab, _ = ndimage.label(ok, structure=np.ones((3, 3)))
            wide, _ = ndimage.label(edt >= 3 * r, structure=np.ones((3, 3)))
            # the largest component
            sizes = np.bincount(lab.ravel())
            sizes[0] = 0
            comp = sizes.argmax()
            inside = lab == comp
            cand = np.argwhere(inside & (edt >= big_r + 0.1))
            made, tries = 0, 0
            while made < count and tries < 2000:
                tries += 1
                a = tuple(cand[rng.integers(len(cand))])
                dist = reach(inside, a, dmax / RES)
                want_narrow = narrow and made == 0 and tries <= 40
                good = [c for c, d in sorted(dist.items())
                        if dmin <= d * RES <= dmax and edt[c] >= big_r + 0.1
                        and (not want_narrow or (wide[a] != 0 and wide[c] != 0 and wide[a] != wide[c]))]
                if not good:
                    continue
                b = good[rng.integers(len(good))]
                d = dist[b]
                is_narrow = wide[a] != 0 and wide[b] != 0 and wide[a] != wide[b]
                yaw = float(rng.integers(0, 8)) * 45.0 - 180.0
                sx, sy = ox + (a[1] + 0.5) * RES, oy + (a[0] + 0.5) * RES
                gx, gy = ox + (b[1] + 0.5) * RES, oy + (b[0] + 0.5) * RES
                name = f"{mname}-{rname}-{seed}-{made}"
                tag = "narrow passage (< 3 robot diameters) on every route; " if is_narrow else ""
                with open(os.path.join(out, name + ".toml"), "w") as f:
                    args = " ".join(sys.argv[4:])
                    f.write(f"# Made by crates/fusionnav/tests/data/robot/pairs.py {seed} {count} DIR {args} (geodesic {d * RES:.2f} m).\n")
                    f.write(f'name = "{name}"\n')
                    f.write(f'description = "{tag}{mname}, {rname}: given only its size and limits"\n')
                    f.write(f'map = "{rel}/{mname}.yaml"\ncoordinates = "world"\n\n')
                    f.write(f"[start]\nx = {sx:.3f}\ny = {sy:.3f}\nyaw_deg = {yaw:.0f}\n\n")
                    f.write(f"[goal]\nx = {gx:.3f}\ny = {gy:.3f}\n\n")
                    f.write(f"[robot]\n{body}\n[sim]\ntime_limit = {tlim:.0f}\n")
                made += 1
                print(name, f"{d * RES:.2f} m", "narrow" if is_narrow else "", flush=True)


def reach(full, a, limit):
    """Steps of 8-connected breadth-first search from a inside mask (one cell per step, so a
    lower bound of the octile distance, in cells), up to limit steps: {cell: steps}. Searched in
    the window of limit cells around a (no cell farther is reachable in limit steps)."""
    n = int(limit) + 1
    y0, x0 = max(0, a[0] - n), max(0, a[1] - n)
    mask = full[y0:a[0] + n + 1, x0:a[1] + n + 1]
    out = reach_window(mask, (a[0] - y0, a[1] - x0), limit)
    return {(c[0] + y0, c[1] + x0): d for c, d in out.items()}


def reach_window(mask, a, limit):
    seen = np.zeros_like(mask)
    seen[a] = True
    frontier = seen.copy()
    out = {a: 0}
    for step in range(1, int(limit) + 1):
        grown = ndimage.binary_dilation(frontier, structure=np.ones((3, 3))) & mask & ~seen
        if not grown.any():
            break
        seen |= grown
        for c in map(tuple, np.argwhere(grown)):
            out[c] = step
        frontier = grown
    return out


if __name__ == "__main__":
    main()
