; A mobile manipulator rearranges items between tables. Typed, with negative
; preconditions, a universal precondition and a conditional effect, so the example
; exercises more than plain STRIPS.
(define (domain tabletop)
  (:requirements :typing :negative-preconditions :universal-preconditions
                 :conditional-effects :equality)
  (:types table item - object
          tray - item)
  (:predicates (robot-at ?t - table)
               (on ?i - item ?t - table)
               (holding ?i - item)
               (hand-empty)
               (in-tray ?i - item ?r - tray)
               (fragile ?i - item))

  (:action drive
    :parameters (?from ?to - table)
    :precondition (and (robot-at ?from) (not (= ?from ?to)))
    :effect (and (robot-at ?to) (not (robot-at ?from))))

  (:action pick
    :parameters (?i - item ?t - table)
    :precondition (and (robot-at ?t) (on ?i ?t) (hand-empty))
    :effect (and (holding ?i) (not (on ?i ?t)) (not (hand-empty))))

  (:action place
    :parameters (?i - item ?t - table)
    :precondition (and (robot-at ?t) (holding ?i))
    :effect (and (on ?i ?t) (hand-empty) (not (holding ?i))))

  ; Putting an item into a tray on the same table.
  (:action load
    :parameters (?i - item ?r - tray ?t - table)
    :precondition (and (robot-at ?t) (holding ?i) (on ?r ?t) (not (= ?i ?r)))
    :effect (and (in-tray ?i ?r) (hand-empty) (not (holding ?i))))

  ; A tray is carried with everything in it; it may only be lifted when it holds
  ; nothing fragile.
  (:action pick-tray
    :parameters (?r - tray ?t - table)
    :precondition (and (robot-at ?t) (on ?r ?t) (hand-empty)
                       (forall (?i - item) (not (and (in-tray ?i ?r) (fragile ?i)))))
    :effect (and (holding ?r) (not (on ?r ?t)) (not (hand-empty))
                 (forall (?i - item) (when (in-tray ?i ?r) (not (on ?i ?t))))))

  (:action place-tray
    :parameters (?r - tray ?t - table)
    :precondition (and (robot-at ?t) (holding ?r))
    :effect (and (on ?r ?t) (hand-empty) (not (holding ?r))
                 (forall (?i - item) (when (in-tray ?i ?r) (on ?i ?t))))))
