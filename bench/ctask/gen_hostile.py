#!/usr/bin/env python3
"""Writes stress inputs for `ctask check`: each is one item of nearly the largest size the
splitter accepts (1 MiB), built around one long list (entities, joints, parameters, states,
conjuncts, …), or 1 MB of small items whose calls form one long cycle or name one URDF or
PDDL file, so that any check that is quadratic in a list's length (or a cycle's), or that
repeats work per reference, shows up. With
--copies N, each file holds N such items (renamed) on one line, the "5 MB line" case.

Usage: python3 bench/ctask/gen_hostile.py OUT_DIR [--copies N]
"""
import os
import sys

LIMIT = 1_000_000  # bytes per item, below the splitter's 1 MiB item limit


def fill(head, unit, tail, limit=LIMIT):
    """`head` + as many `unit(i)` as fit + `tail` (or `tail(n)`, given how many fit)."""
    parts = [head]
    end = tail if isinstance(tail, str) else tail(10**9)
    size = len(head) + len(end)
    i = 0
    while True:
        u = unit(i)
        if size + len(u) > limit:
            break
        parts.append(u)
        size += len(u)
        i += 1
    parts.append(tail if isinstance(tail, str) else tail(i))
    return "".join(parts)


def cases(k):
    """Each case: name -> text of one item (and the small items it needs), suffix k."""
    w = f"world w{k} {{ robot r{k} at (0, 0) surface t: box(1, 1, 0.1) at (0, 0, 0.5) }}\n"
    robot = (f"robot r{k} {{ chain arm from base {{ joint j revolute axis z limit -1..1 "
             f"link capsule(r: 0.05, len: 0.3) }} hand h on arm {{ open 0.08 closed 0 tcp (0, 0, 0.1) }} }}\n")
    c = {}
    c["entities"] = fill(f"world w{k} {{ ",
                         lambda i: f"object o{i}: box(1, 1, 1) at (0, 0, 0) ", "}\n")
    # Each object rests on the next one, the last on a surface: a stack written top first.
    c["placed_on_chain"] = fill(f"world w{k} {{ surface base_s: box(1, 1, 1) at (0, 0, 0) ",
                                lambda i: f"object o{i}: box(1, 1, 1) on o{i + 1} at (0, 0) ",
                                lambda n: f"object o{n}: box(1, 1, 1) on base_s at (0, 0) }}\n")
    c["joints"] = fill(f"robot r{k} {{ chain arm from base {{ ",
                       lambda i: f"joint j{i} revolute axis z limit -1..1 ", "} }\n")
    c["groups"] = fill(f"robot r{k} {{ chain arm from base {{ joint j revolute }} ",
                       lambda i: f"group g{i} = [arm] ", "}\n")
    c["group_members"] = fill(f"robot r{k} {{ chain arm from base {{ joint j revolute }} group g = [",
                              lambda i: "arm, ", "arm] }\n")
    c["group_repeats"] = fill(
        f"robot r{k} {{ chain arm from base {{ "
        + " ".join(f"joint j{i} revolute" for i in range(10000)) + " } group g = [",
        lambda i: "arm, ", "arm] }\n")
    c["config_values"] = fill(f"robot r{k} {{ chain arm from base {{ joint j revolute }} config c: arm = [",
                              lambda i: "0.0, ", "0.0] }\n")
    c["params"] = w + fill(f"action a{k}(", lambda i: f"p{i}: object, ", "q: object) = b()\n")
    c["param_uses"] = w + fill(
        f"action a{k}(" + ", ".join(f"p{i}: object" for i in range(500)) + ") = sequence { ",
        lambda i: "f(p499) ", "}\naction f(x: object) = sequence { }\n")
    c["call_args"] = w + fill(f"action a{k}() = f(", lambda i: f"{i}, ", "0)\naction f(x: number) = sequence { }\n")
    c["sequence"] = fill(f"action a{k}() = sequence {{ ", lambda i: f"b{i % 1000}() ", "}\n") + \
        "".join(f"action b{i}() = sequence {{ }}\n" for i in range(1000))
    c["states"] = w + fill(f"task t{k} in w{k} = automaton {{ start s0 ",
                           lambda i: f"state s{i} {{ f() -> s{i + 1} }} ", "state s_end { } accept s_end }\n") + \
        "action f() = sequence { }\n"
    c["transitions"] = w + fill(f"task t{k} in w{k} = automaton {{ start s state s {{ f() ",
                                lambda i: f"-> s when q() ", "-> e } state e { } accept e }\n") + \
        "action f() = sequence { }\npredicate q() = true\n"
    c["conjuncts"] = w + fill(f"predicate p{k}() = ", lambda i: f"q({i}) and ", "true\n") + \
        "predicate q(x: number) = true\n"
    c["goal_conjuncts"] = w + robot + fill(f"task t{k} in w{k} = f() goal ", lambda i: "q() and ", "true\n") + \
        "action f() = sequence { }\npredicate q() = true\n"
    c["nots"] = w + fill(f"predicate p{k}() = ", lambda i: "not (" if i < 100 else "true or ", "true" + ")" * 100 + "\n")
    c["pddl_predicates"] = fill(f"domain d{k} = pddl {{ (define (domain d{k}) (:predicates ",
                                lambda i: f"(p{i} ?x) ", ")) }\n")
    c["pddl_actions"] = fill(f"domain d{k} = pddl {{ (define (domain d{k}) (:predicates (p ?x)) ",
                             lambda i: f"(:action a{i} :parameters (?x) :precondition (p ?x) :effect (not (p ?x))) ",
                             ") }\n")
    c["bind_predicates"] = (
        f"domain d{k} = pddl {{ (define (domain d{k}) (:predicates "
        + " ".join(f"(p{i} ?x)" for i in range(3000)) + ")) }\n"
        + fill(f"bind d{k} {{ ", lambda i: f"predicate p{i % 3000}(x) = true ", "}\n"))
    c["selectors"] = (
        w + f"domain d{k} = pddl {{ (define (domain d{k}) (:types thing) (:predicates (p ?x - thing))) }}\n"
        + fill(f"bind d{k} {{ type thing = {{", lambda i: f"o{i}, ", "t} predicate p(x) = true }\n"))
    c["plan_goal"] = (
        w + robot + f"domain d{k} = pddl {{ (define (domain d{k}) (:predicates (p))) }}\nbind d{k} {{ predicate p() = true }}\n"
        + fill(f"task t{k} in w{k} = plan d{k} goal (and ", lambda i: "(p) ", ")\n"))
    c["fields"] = fill(f"robot r{k} {{ base planar {{ ", lambda i: f"x: -1..1, ", "y: -1..1 } }\n")
    # Distinct names: each field is compared with those before it for a duplicate.
    c["distinct_fields"] = fill(f"action a{k}() = sequence {{ tsr arm {{ ",
                                lambda i: f"f{i}: 0, ", "z: 0 } }\n")
    # Every name unknown: each report looks for a similar name among all the others.
    c["unknown_surfaces"] = fill(f"world w{k} {{ ",
                                 lambda i: f"object o{i}: box(1, 1, 1) on zz{i} at (0, 0) ", "}\n")
    c["unknown_members"] = fill(
        f"robot r{k} {{ chain arm from base {{ "
        + " ".join(f"joint j{i} revolute" for i in range(10000)) + " } group g = [",
        lambda i: f"x{i}, ", "x] }\n")
    # Long lists with one syntax error halfway: the item is reported at the error.
    half = LIMIT // 2 - 100
    c["broken_block"] = fill(f"action a{k}() = sequence {{ ", lambda i: f"f(p{i}) ", "g(1 2) ", half) + \
        fill("", lambda i: f"f(p{i}) ", "}\n", half)
    c["broken_conjuncts"] = fill(f"predicate p{k}() = ", lambda i: f"q({i}) and ", "q(1 2) and ", half) + \
        fill("", lambda i: f"q({i}) and ", "true\n", half)
    # Many small items whose calls form one long cycle, and a chain whose every action also
    # calls the first (a back edge from ever deeper in the search).
    n = LIMIT // 40
    c["call_cycle"] = "".join(f"action a{k}_{i}() = a{k}_{(i + 1) % n}()\n" for i in range(n))
    c["call_back_edges"] = "".join(
        f"action a{k}_{i}() = sequence {{ a{k}_{i + 1}() a{k}_0() }}\n" for i in range(n)) + \
        f"action a{k}_{n}() = sequence {{ }}\n"
    # Uses of a world's last entity, of a robot's last group and configuration, and of one
    # URDF and one PDDL file (written next to the inputs) by every robot or domain: each use
    # is looked up by name, and each file read once. The first two hold the world or robot
    # and the task in 1 MB together.
    world = f"world w{k} {{ " + " ".join(f"object o{i}: box(1, 1, 1) at (0, 0, {i})"
                                         for i in range(10000)) + " }\n"
    c["entity_uses"] = world + fill(f"task t{k} in w{k} = sequence {{ ", lambda i: "f(o9999) ",
                                    "}\naction f(x: object) = sequence { }\n",
                                    LIMIT - len(world))
    parts = (f"robot r{k} {{ chain arm from base {{ joint j revolute axis z limit -1..1 }} "
             + " ".join(f"group g{i} = [j]" for i in range(5000)) + " "
             + " ".join(f"config c{i}: g{i} = [0]" for i in range(5000)) + " }\n")
    parts += f"world w{k} {{ robot r{k} at (0, 0) }}\n"
    c["config_moves"] = parts + fill(f"task t{k} in w{k} = sequence {{ ",
                                     lambda i: "move g4999 to c4999 ", "}\n", LIMIT - len(parts))
    # PDDL types: a chain of subtypes above one bound leaf; thousands of types each bound
    # to a class of its own, under `object`; and a chain whose every type names a class, so
    # that the top covers them all (C0907 past the budget).
    glass = f"world w{k} {{ object g{k}: box(1, 1, 1) at (0, 0, 0) as glass }}\n"
    c["type_chain"] = glass + fill(
        f"domain d{k} = pddl {{ (define (domain d{k}) (:requirements :typing) (:types ",
        lambda i: f"t{i + 1} - t{i} ",
        lambda n: f"t0) (:predicates (p ?x - t0))) }}\n"
                  f"bind d{k} {{ type t{n} = glass predicate p(x) = attached(x) }}\n"
                  f"task t{k} in w{k} = sequence {{ }} goal d{k}.p(g{k})\n",
        LIMIT - len(glass))
    n = 13500
    classes = (f"world w{k} {{ " + " ".join(f"object o{i}: box(1, 1, 1) at (0, 0, 0) as c{i}"
                                           for i in range(n)) + " }\n")
    flat = (f"domain d{k} = pddl {{ (define (domain d{k}) (:requirements :typing) (:types "
            + " ".join(f"t{i}" for i in range(n)) + ") (:predicates (p ?x))) }\n")
    c["type_classes"] = classes + flat + (
        f"bind d{k} {{ " + " ".join(f"type t{i} = c{i}" for i in range(n))
        + " predicate p(x) = attached(x) }\n"
        + f"task t{k} in w{k} = sequence {{ }} goal d{k}.p(o0)\n")
    n = 9000
    chain = (f"domain d{k} = pddl {{ (define (domain d{k}) (:requirements :typing) (:types "
             + " ".join(f"t{i + 1} - t{i}" for i in range(n - 1)) + " t0) (:predicates (p ?x - t0))) }\n")
    c["class_chain"] = classes + chain + (
        f"bind d{k} {{ " + " ".join(f"type t{i} = c{i}" for i in range(n))
        + " predicate p(x) = attached(x) }\n")
    # A binding's placeholders, a sampler's positional arguments, and uses of the bound
    # predicates of a domain that declares thousands.
    c["placeholders"] = (f"domain d{k} = pddl {{ (define (domain d{k}) (:predicates (p ?x))) }}\n"
                         + fill(f"bind d{k} {{ type object = object predicate p(",
                                lambda i: f"x{i}, ", "y) = true }\n"))
    c["sampler_args"] = w + robot + fill(f"action a{k}() = poses arm from grasps(",
                                         lambda i: "t, ", "t)\n")
    n = 15000
    preds = (f"domain d{k} = pddl {{ (define (domain d{k}) (:predicates "
             + " ".join(f"(p{i} ?x)" for i in range(n)) + ")) }\n"
             + f"bind d{k} {{ type object = object "
             + " ".join(f"predicate p{i}(x) = true" for i in range(n)) + " }\n")
    c["bound_uses"] = preds + w + fill(f"predicate u{k}() = ", lambda i: f"d{k}.p{n - 1 - i % 100}(t) and ",
                                       "true\n", LIMIT - len(preds) - len(w))
    # PDDL names: a type whose parents close thousands of cycles, thousands of unknown
    # predicates among thousands declared (each with a "did you mean"), and an action whose
    # thousands of parameters are used thousands of times.
    n = 30000
    c["type_back_edges"] = (
        f"domain d{k} = pddl {{ (define (domain d{k}) (:requirements :typing) (:types "
        + " ".join(f"t{i} - t{i + 1}" for i in range(n)) + f" t{n} - (either "
        + " ".join(f"t{i}" for i in range(n)) + ")) (:predicates (p ?x - t0))) }\n")
    c["pddl_unknown_names"] = (
        f"domain d{k} = pddl {{ (define (domain d{k}) (:predicates "
        + " ".join(f"(p{i:05d})" for i in range(n)) + ") (:action a :parameters () :precondition (and "
        + " ".join(f"(q{i:05d})" for i in range(n)) + ") :effect (and))) }\n")
    c["pddl_param_uses"] = (
        f"domain d{k} = pddl {{ (define (domain d{k}) (:predicates (p ?x)) (:action a :parameters ("
        + " ".join(f"?v{i}" for i in range(n)) + ") :precondition (and "
        + " ".join("(p ?v0)" for _ in range(n)) + ") :effect (not (p ?v0)))) }\n")
    # Configurations of one value for a group of thousands of joints (each an arity error),
    # and tasks calling the head of a long chain of actions that ends in a plan.
    joints = " ".join(f"joint j{i} revolute" for i in range(20000))
    c["config_slots"] = fill(f"robot r{k} {{ chain arm from base {{ {joints} }} ",
                             lambda i: f"config c{i}: arm = [0] ", "}\n")
    m = 15000
    c["plan_chain"] = (
        w + f"domain d{k} = pddl {{ (define (domain d{k}) (:predicates (p))) }}\n"
        + f"bind d{k} {{ predicate p() = true }}\n"
        + "".join(f"action a{k}_{i}() = a{k}_{i + 1}()\n" for i in range(m))
        + f"action a{k}_{m}() = plan d{k} goal (p)\n"
        + "".join(f"task t{k}_{i} in w{k} = a{k}_0()\n" for i in range(m)))
    # Thousands of worlds whose tasks call the head of one chain of thousands of actions:
    # each world's requirements are checked along the whole chain.
    m = 12000
    c["world_chain"] = (
        "".join(f"action a{k}_{i}() = a{k}_{i + 1}()\n" for i in range(m))
        + f"action a{k}_{m}() = sequence {{ }}\n"
        + "".join(f"world w{k}_{i} {{ }}\ntask t{k}_{i} in w{k}_{i} = a{k}_0()\n" for i in range(m)))
    c["urdf_refs"] = fill("", lambda i: f"robot u{k}_{i} = urdf \"hostile.urdf\"\n", "")
    c["pddl_refs"] = fill("", lambda i: f"domain d{k}_{i} = pddl file \"hostile.pddl\"\n", "")
    return c


# The files the `*_refs` cases name: a robot of one joint, and a domain of one action.
URDF = """<?xml version="1.0"?>
<robot name="hostile">
  <link name="root"/>
  <link name="tip"/>
  <joint name="a" type="revolute"><parent link="root"/><child link="tip"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>
"""
PDDL = """(define (domain hostile) (:requirements :strips :typing) (:types block)
  (:predicates (on ?x ?y - block) (clear ?x - block))
  (:action move :parameters (?x ?y - block) :precondition (and (clear ?x) (clear ?y))
    :effect (and (on ?x ?y) (not (clear ?y)))))
"""


def main():
    out = sys.argv[1]
    copies = int(sys.argv[sys.argv.index("--copies") + 1]) if "--copies" in sys.argv else 1
    os.makedirs(out, exist_ok=True)
    for name, text in [("hostile.urdf", URDF), ("hostile.pddl", PDDL)]:
        with open(os.path.join(out, name), "w") as f:
            f.write(text)
    made = [cases(k) for k in range(copies)]
    names = made[0].keys()
    for name in names:
        text = " ".join(m[name].replace("\n", " ") if copies > 1 else m[name] for m in made)
        with open(os.path.join(out, f"{name}.ctask"), "w") as f:
            f.write(text)
    print(" ".join(names))


if __name__ == "__main__":
    main()
