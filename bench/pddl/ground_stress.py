#!/usr/bin/env python3
"""Writes the PDDL inputs of the grounding-bounds table in docs/benchmarks.md.

Usage: python3 bench/pddl/ground_stress.py OUTDIR
Then, for each pair printed, time `ctask plan DOMAIN PROBLEM ARGS` with
`/usr/bin/time -f "%e s %M KB"`.
"""
import os
import sys


def blocks(n):
    dom = """(define (domain blocks) (:requirements :strips)
 (:predicates (on ?x ?y) (ontable ?x) (clear ?x) (handempty) (holding ?x))
 (:action pick-up :parameters (?x) :precondition (and (clear ?x) (ontable ?x) (handempty))
  :effect (and (not (ontable ?x)) (not (clear ?x)) (not (handempty)) (holding ?x)))
 (:action put-down :parameters (?x) :precondition (holding ?x)
  :effect (and (not (holding ?x)) (clear ?x) (handempty) (ontable ?x)))
 (:action stack :parameters (?x ?y) :precondition (and (holding ?x) (clear ?y))
  :effect (and (not (holding ?x)) (not (clear ?y)) (clear ?x) (handempty) (on ?x ?y)))
 (:action unstack :parameters (?x ?y) :precondition (and (on ?x ?y) (clear ?x) (handempty))
  :effect (and (holding ?x) (clear ?y) (not (clear ?x)) (not (handempty)) (not (on ?x ?y)))))"""
    objs = " ".join(f"b{i}" for i in range(n))
    init = " ".join(f"(ontable b{i}) (clear b{i})" for i in range(n))
    goal = " ".join(f"(on b{i} b{i + 1})" for i in range(n - 1))
    prob = (f"(define (problem b{n}) (:domain blocks) (:objects {objs}) "
            f"(:init (handempty) {init}) (:goal (and {goal})))")
    return dom, prob


def alternatives(n):
    """An action whose precondition has 64 x 64 alternatives, over n objects."""
    preds = " ".join(f"(a{i} ?x)" for i in range(64)) + " " + " ".join(f"(b{i})" for i in range(64))
    ors1 = " ".join(f"(a{i} ?x)" for i in range(64))
    ors2 = " ".join(f"(b{i})" for i in range(64))
    dom = f"""(define (domain dn) (:requirements :adl)
 (:predicates {preds} (q ?x) (done ?x))
 (:action mk :parameters (?x) :precondition (q ?x) :effect (and {preds}))
 (:action go :parameters (?x) :precondition (and (or {ors1}) (or {ors2})) :effect (done ?x)))"""
    objs = " ".join(f"o{i}" for i in range(n))
    init = " ".join(f"(q o{i})" for i in range(n))
    prob = f"(define (problem p) (:domain dn) (:objects {objs}) (:init {init}) (:goal (done o0)))"
    return dom, prob


def universal(n):
    """Five nested foralls of a fluent three-way or, over n objects."""
    dom = """(define (domain fa) (:requirements :adl :universal-preconditions)
 (:predicates (r ?a ?b) (q ?x) (done))
 (:action mk :parameters (?a ?b) :precondition (q ?a) :effect (r ?a ?b))
 (:action mq :parameters (?a) :precondition (r ?a ?a) :effect (q ?a))
 (:action go :parameters ()
  :precondition (forall (?a) (forall (?b) (forall (?c) (forall (?d) (forall (?e)
    (or (r ?a ?b) (r ?c ?d) (q ?e)))))))
  :effect (done)))"""
    objs = " ".join(f"o{i}" for i in range(n))
    prob = f"(define (problem fa1) (:domain fa) (:objects {objs}) (:init (q o0)) (:goal (done)))"
    return dom, prob


def main():
    out = sys.argv[1]
    os.makedirs(out, exist_ok=True)
    cases = [
        ("blocks-1000", blocks(1000), "--max-expansions 3"),
        ("alternatives-900", alternatives(900), "--timeout 30"),
        ("alternatives-3000", alternatives(3000), "--timeout 3"),
        ("universal-30", universal(30), "--timeout 30"),
        ("universal-36", universal(36), "--timeout 30"),
    ]
    for name, (dom, prob), args in cases:
        d, p = os.path.join(out, f"{name}-domain.pddl"), os.path.join(out, f"{name}.pddl")
        open(d, "w").write(dom)
        open(p, "w").write(prob)
        print(d, p, args)


if __name__ == "__main__":
    main()
