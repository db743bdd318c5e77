#!/usr/bin/env python3
"""Writes a large, clean .ctask program for measuring the front end (docs/benchmarks.md).

The shape follows the examples: one robot, many worlds with tables and objects, many
action definitions that sample grasps and placements and call a few helpers, an embedded
PDDL domain with its binding, and tasks in every world (some of them planning).

    python3 bench/ctask/gen_large.py LINES > large.ctask
"""

import sys

HEADER = """robot mm {
  base planar { x: -50..50, y: -50..50, yaw: free, footprint: box(0.6, 0.6, 0.4) }
  chain arm from base at (0.2, 0.0, 0.4) {
    joint j1 revolute axis z limit -2.9..2.9 link capsule(r: 0.06, len: 0.10)
    joint j2 revolute axis y limit -1.8..1.8 link capsule(r: 0.05, len: 0.35)
    joint j3 revolute axis z limit -2.9..2.9 link capsule(r: 0.05, len: 0.05)
    joint j4 revolute axis y limit -2.3..2.3 link capsule(r: 0.045, len: 0.30)
    joint j5 revolute axis z limit -2.9..2.9 link capsule(r: 0.04, len: 0.05)
    joint j6 revolute axis y limit -2.0..2.0 link capsule(r: 0.04, len: 0.08)
    joint j7 revolute axis z limit -2.9..2.9 link cylinder(r: 0.04, h: 0.04)
  }
  hand gripper on arm { open 0.08 closed 0.0 tcp (0, 0, 0.12) }
  config tuck: arm = [0.0, -1.2, 0.0, 2.0, 0.0, 1.0, 0.0]
}

domain stack = pddl {
  (define (domain stack)
    (:requirements :typing :negative-preconditions)
    (:types item spot)
    (:predicates (at ?i - item ?s - spot) (held ?i - item))
    (:action take :parameters (?i - item ?s - spot)
      :precondition (and (at ?i ?s) (not (held ?i))) :effect (and (held ?i) (not (at ?i ?s))))
    (:action put :parameters (?i - item ?s - spot)
      :precondition (held ?i) :effect (and (at ?i ?s) (not (held ?i)))))
}

bind stack {
  type item = glass
  type spot = surface
  predicate at(i, s) = resting_on(i, s)
  predicate held(i) = attached(i)
  action take(i, s) -> grasp(i)
  action put(i, s) -> place(i, s)
}

action grasp(o: object) = sequence {
  poses arm from grasps(o, approach: side) count 8 via birrt
  hand close
  attach o to gripper
}

action place(o: object, s: surface) = sequence {
  tsr arm { frame: s.top, x: -0.3..0.3, y: -0.2..0.2, z: 0.07, roll: 0, pitch: 0, yaw: free }
    count 8 via cbirrt
  hand open
  detach o onto s
}
"""


def world(i):
    lines = [f"world w{i} {{", "  robot mm at (0, 0) yaw 0"]
    lines.append(f"  surface t{i}a: box(1.2, 0.8, 0.05) at (2.0, 0.0, 0.72)")
    lines.append(f"  surface t{i}b: box(1.0, 0.6, 0.05) at (-2.0, 1.5, 0.72)")
    for k in range(8):
        x = -0.5 + 0.12 * k
        lines.append(
            f"  object g{i}_{k}: cylinder(r: 0.035, h: 0.12) on t{i}a at ({x:.2f}, 0.1) as glass"
        )
    lines.append(f"  obstacle wall{i}: box(0.1, 3.0, 1.0) at (0.0, -1.5, 0.5)")
    lines.append("}")
    return lines


def action(i):
    helper = "grasp(o)" if i % 2 else "place(o, s)"
    return [
        f"// Move an object between surfaces, variant {i}.",
        f"action move{i}(o: object, s: surface) = sequence {{",
        f"  poses base from ring(around: o, radius: 0.6..0.9) count 20 via birrt budget 2s",
        f"  grasp(o)",
        f"  move arm to tuck via birrt",
        f"  poses base from ring(around: s, radius: 0.6..0.9) count 20 via birrt",
        f"  {helper}",
        f"  repeat until resting_on(o, s) or distance(o, s) < 0.05 {{ place(o, s) }}",
        f"  checkpoint {{ hand open }}",
        "}",
        "",
    ]


def main():
    target = int(sys.argv[1]) if len(sys.argv) > 1 else 50_000
    out = HEADER.splitlines()
    worlds = max(1, target // 400)
    for i in range(worlds):
        out += world(i)
    tasks = []
    for i in range(worlds):
        tasks.append(f"task plan{i} in w{i} = plan stack goal (and (at g{i}_0 t{i}b) (at g{i}_1 t{i}b))")
    i = 0
    while len(out) + len(tasks) + 2 * 11 < target:
        out += action(i)
        w = i % worlds
        tasks.append(f"task t{i} in w{w} = move{i}(g{w}_{i % 8}, t{w}b) goal resting_on(g{w}_{i % 8}, t{w}b)")
        i += 1
    out += tasks
    print("\n".join(out))


if __name__ == "__main__":
    main()
