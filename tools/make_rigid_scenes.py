#!/usr/bin/env python3
"""Writes the generated rigid-body contact scenes: scenes/ten_box_stack.yaml,
scenes/dominoes.yaml and scenes/mixed_pile.yaml (100 boxes, spheres, capsules
and cylinders dropped into a bin). Deterministic (a fixed 64-bit LCG, numbers
printed with repr), so rerunning reproduces the files. `pile_scene()` is also
used by tools/bench/run_pile for its 100-box pile."""
import math
import pathlib

ROOT = pathlib.Path(__file__).resolve().parents[1]
HEADER = "# yaml-language-server: $schema=../schemas/scene.schema.json\n"


class Lcg:
    """Knuth's MMIX LCG (as tools/make_collision_scenes.py)."""

    def __init__(self, seed):
        self.state = seed

    def uniform(self):
        self.state = (self.state * 6364136223846793005 + 1442695040888963407) % 2**64
        return (self.state >> 11) * 2.0**-53


def num(x):
    return repr(round(x, 12))


def vec(v):
    return "[" + ", ".join(num(x) for x in v) + "]"


def random_quaternion(rng):
    """Shoemake's uniform random rotation (w, x, y, z)."""
    u1, u2, u3 = rng.uniform(), rng.uniform(), rng.uniform()
    a, b = math.sqrt(1 - u1), math.sqrt(u1)
    q = [b * math.cos(2 * math.pi * u3), a * math.sin(2 * math.pi * u2), a * math.cos(2 * math.pi * u2),
         b * math.sin(2 * math.pi * u3)]
    n = math.sqrt(sum(c * c for c in q))
    return [c / n for c in q]


def ten_box_stack():
    lines = [HEADER,
             "# Ten 0.4 m crates stacked exactly face on face on a floor: the contact solver\n",
             "# (one warm-started PGS for the floor and the nine box-box manifolds, then\n",
             "# position iterations) keeps the stack standing still for 10 s.\n",
             "name: ten_box_stack\nduration: 10.0\ngravity: [0, 0, -9.81]\n",
             "solver: {integrator: rk4, dt: 2.0e-3}\noutput: {rate: 50}\n",
             "planes:\n  - {point: [0, 0, 0], normal: [0, 0, 1], restitution: 0.0, friction: 0.6}\n",
             "rigid_bodies:\n"]
    for k in range(10):
        lines.append(f"  - {{name: crate{k}, shape: box, size: [0.4, 0.4, 0.4], density: 500.0, "
                     f"position: [0, 0, {num(0.2 + 0.4 * k)}], friction: 0.6}}\n")
    return "".join(lines)


def dominoes(count=12):
    lines = [HEADER,
             f"# {count} dominoes (2 x 10 x 20 cm) 12 cm apart on a floor; the first is tipped\n",
             "# towards the second and the rest follow one after the other.\n",
             "name: dominoes\nduration: 3.0\ngravity: [0, 0, -9.81]\n",
             "solver: {integrator: rk4, dt: 1.0e-3}\noutput: {rate: 100}\n",
             "planes:\n  - {point: [0, 0, 0], normal: [0, 0, 1], restitution: 0.0, friction: 0.5}\n",
             "rigid_bodies:\n"]
    for k in range(count):
        push = ", angular_velocity: [0, 4.0, 0]" if k == 0 else ""
        lines.append(f"  - {{name: domino{k}, shape: box, size: [0.02, 0.1, 0.2], density: 700.0, "
                     f"position: [{num(0.12 * k)}, 0, 0.1], friction: 0.4{push}}}\n")
    return "".join(lines)


def bin_planes(half, friction):
    rows = ["planes:\n", f"  - {{point: [0, 0, 0], normal: [0, 0, 1], restitution: 0.0, friction: {friction}}}\n"]
    for axis, sign in ((0, 1), (0, -1), (1, 1), (1, -1)):
        point = [0.0, 0.0, 0.0]
        normal = [0, 0, 0]
        point[axis] = -sign * half
        normal[axis] = sign
        rows.append(f"  - {{point: {vec(point)}, normal: {normal}, restitution: 0.0, friction: {friction}}}\n")
    return rows


def pile_scene(name, boxes_only, duration, dt, comment):
    """100 bodies on a 5 x 5 x 4 lattice (0.4 m pitch, jittered, random
    orientations) above a floor inside four walls 2 m apart."""
    rng = Lcg(20260613 if not boxes_only else 20260614)
    lines = [HEADER, comment, f"name: {name}\nduration: {num(duration)}\ngravity: [0, 0, -9.81]\n",
             f"solver: {{integrator: rk4, dt: {dt}}}\noutput: {{rate: 50}}\n"]
    lines += bin_planes(1.0, 0.5)
    lines.append("rigid_bodies:\n")
    shapes = ["box", "sphere", "capsule", "cylinder"]
    k = 0
    for layer in range(4):
        for i in range(5):
            for j in range(5):
                x = -0.8 + 0.4 * i + 0.04 * (rng.uniform() - 0.5)
                y = -0.8 + 0.4 * j + 0.04 * (rng.uniform() - 0.5)
                z = 0.3 + 0.4 * layer
                q = random_quaternion(rng)
                shape = "box" if boxes_only else shapes[k % 4]
                # Point contacts do not resist rolling or spinning on the spot: a little
                # angular damping stands in for rolling resistance (time constant
                # I_roll / c, about 1 s for the balls), so the pile comes to rest.
                rolling = "" if boxes_only else ", angular_damping: 0.02"
                if shape == "box":
                    size = vec([0.15 + 0.1 * rng.uniform(), 0.15 + 0.1 * rng.uniform(), 0.1 + 0.1 * rng.uniform()])
                elif shape == "sphere":
                    size = num(0.08 + 0.05 * rng.uniform())
                elif shape == "capsule":
                    size = vec([0.05 + 0.02 * rng.uniform(), 0.12 + 0.08 * rng.uniform()])
                else:
                    size = vec([0.06 + 0.03 * rng.uniform(), 0.15 + 0.08 * rng.uniform()])
                lines.append(f"  - {{name: b{k}, shape: {shape}, size: {size}, density: 500.0, "
                             f"position: {vec([x, y, z])}, orientation: {vec(q)}, friction: 0.5{rolling}}}\n")
                k += 1
    return "".join(lines)


def mixed_pile():
    return pile_scene("mixed_pile", False, 8.0, "2.0e-3",
                      "# 100 bodies (25 each of boxes, spheres, capsules, cylinders), randomly\n"
                      "# oriented on a lattice, dropped into a 2 m bin: they fall, collide and settle\n"
                      "# into a pile at rest (written by tools/make_rigid_scenes.py). angular_damping\n"
                      "# stands in for rolling resistance, which point contacts do not have.\n")


def box_pile(duration=3.0):
    return pile_scene("box_pile", True, duration, "2.0e-3",
                      "# 100 boxes dropped into a 2 m bin (the benchmark pile, tools/bench/run_pile).\n")


def main():
    (ROOT / "scenes/ten_box_stack.yaml").write_text(ten_box_stack())
    (ROOT / "scenes/dominoes.yaml").write_text(dominoes())
    (ROOT / "scenes/mixed_pile.yaml").write_text(mixed_pile())


if __name__ == "__main__":
    main()
