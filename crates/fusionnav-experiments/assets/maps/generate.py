#!/usr/bin/env python3
"""Regenerates the three generated paper maps (the 10x10 one is hand-drawn).

This is how paper-30x30.txt, paper-50x50.txt and paper-50x50-extreme.txt were made, once: fixed
walls (the extreme map's four walls, the 30x30 map's funnel), then random rectangular blocks from a
seeded generator (Python's `random.Random(seed)`), rejected when they would disconnect start and
goal (8-connected, no corner cutting), then single cells up to the exact obstacle count. The 50x50
seeds were picked by screening a few hundred for a conventional A* path of the paper's order
(length, turns, expanded nodes); the 30x30 seed (15) by screening 80 for fusion runs in which all
three methods reach the goal and the unknown obstacle (21,12) lies in every method's way (see
../README.md). The .txt files are the truth; this script only
documents them. `python3 generate.py` prints, for each map, whether it reproduces the file.

Coordinates here are FILE coordinates (column, row) from the top-left, row down. Paper cell
(px, py), 1-based with (1,1) the bottom-left and y up, is file cell (px-1, H-py).
"""
import math
import random
import sys
from collections import deque
from pathlib import Path


def paper(px, py, h):
    return (px - 1, h - py)


def connected(g, w, h, a, b):
    seen = {a}
    q = deque([a])
    while q:
        x, y = q.popleft()
        if (x, y) == b:
            return True
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                if dx == 0 and dy == 0:
                    continue
                nx, ny = x + dx, y + dy
                if not (0 <= nx < w and 0 <= ny < h) or g[ny][nx] or (nx, ny) in seen:
                    continue
                if dx and dy and (g[y][nx] or g[ny][x]):
                    continue
                seen.add((nx, ny))
                q.append((nx, ny))
    return False


def generate(w, h, target, seed, prot, start, goal, walls=(), max_block=6):
    rng = random.Random(seed)
    g = [[False] * w for _ in range(h)]
    for (x0, y0, x1, y1) in walls:
        for y in range(y0, y1 + 1):
            for x in range(x0, x1 + 1):
                if (x, y) not in prot:
                    g[y][x] = True

    def count():
        return sum(map(sum, g))

    tries = 0
    while count() < target and tries < 100000:
        tries += 1
        bw, bh = rng.randint(1, max_block), rng.randint(1, max_block)
        x0, y0 = rng.randrange(0, w - bw + 1), rng.randrange(0, h - bh + 1)
        cells = [(x, y) for y in range(y0, y0 + bh) for x in range(x0, x0 + bw)]
        if any(c in prot for c in cells):
            continue
        new = [c for c in cells if not g[c[1]][c[0]]]
        if count() + len(new) > target:
            continue
        for x, y in new:
            g[y][x] = True
        if not connected(g, w, h, start, goal):
            for x, y in new:
                g[y][x] = False
    while count() < target:
        x, y = rng.randrange(w), rng.randrange(h)
        if g[y][x] or (x, y) in prot:
            continue
        g[y][x] = True
        if not connected(g, w, h, start, goal):
            g[y][x] = False
    return "\n".join("".join("#" if c else "." for c in row) for row in g) + "\n"


def around(w, h, *cells):
    return {(x, y) for x in range(w) for y in range(h)
            if any(max(abs(x - cx), abs(y - cy)) <= 1 for cx, cy in cells)}


def segdist(p, a, b):
    (px, py), (ax, ay), (bx, by) = p, a, b
    dx, dy = bx - ax, by - ay
    t = max(0, min(1, ((px - ax) * dx + (py - ay) * dy) / (dx * dx + dy * dy)))
    return math.hypot(px - ax - t * dx, py - ay - t * dy)


# The 30x30 map's funnel (paper coordinates, inclusive rectangles x0, y0, x1, y1): a band of
# abutting blocks across the map, solid along row y = 12 except for the gap x = 20..22, so that
# every route from the start (1,30) to the goal (24,5) runs through the 3-cell-wide, 5-row-deep
# corridor x = 20..22, y = 10..14 whose centre is the unknown obstacle (21,12) of section 4.2.
FUNNEL_30 = [(1, 11, 5, 13), (6, 12, 9, 15), (10, 10, 13, 12), (14, 12, 19, 14), (17, 9, 19, 11),
             (23, 10, 26, 14), (27, 11, 30, 12)]


def free_30():
    """Paper cells the 30x30 generator keeps free: the corridor, a widening cone above it (so the
    approach from the north-west is not a sharp turn) and the area below it, toward the goal."""
    c = {(x, y) for x in range(20, 23) for y in range(9, 15)}
    for y in range(15, 18):
        c |= {(x, y) for x in range(19 - 2 * (y - 15), 24)}
    for y in range(7, 10):
        c |= {(x, y) for x in range(20, 26)}
    return c


def map30():
    n = 30
    s, g = paper(1, 30, n), paper(24, 5, n)
    m0, m1 = paper(23, 8, n), paper(27, 5, n)
    prot = around(n, n, s, g) | {paper(x, y, n) for (x, y) in free_30()}
    prot |= {(x, y) for x in range(n) for y in range(n) if segdist((x, y), m0, m1) <= 1.5}
    walls = [(x0 - 1, n - y1, x1 - 1, n - y0) for (x0, y0, x1, y1) in FUNNEL_30]
    return generate(n, n, 225, 15, prot, s, g, walls=walls)


def map50():
    n = 50
    s, g = paper(49, 49, n), paper(1, 6, n)
    return generate(n, n, 675, 91, around(n, n, s, g), s, g)


def map50x():
    n = 50
    s, g = paper(1, 50, n), paper(50, 1, n)
    prot = around(n, n, s, g) | {(18, 14), (18, 15), (33, 32), (33, 33)}
    walls = [(0, 14, 40, 15), (9, 32, 49, 33), (24, 0, 25, 10), (24, 37, 25, 49)]
    return generate(n, n, 939, 76, prot, s, g, walls=walls)


def body(path):
    return "".join(l + "\n" for l in path.read_text().splitlines() if l and not l.startswith(";"))


if __name__ == "__main__":
    here = Path(__file__).parent
    ok = True
    for name, make in [("paper-30x30.txt", map30), ("paper-50x50.txt", map50),
                       ("paper-50x50-extreme.txt", map50x)]:
        same = make() == body(here / name)
        ok &= same
        print(f"{name}: {'reproduced' if same else 'DIFFERS'}")
    sys.exit(0 if ok else 1)
