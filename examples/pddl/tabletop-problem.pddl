; Clear the kitchen table: the cups travel in the tray, the glass (fragile) by hand.
(define (problem clear-kitchen)
  (:domain tabletop)
  (:objects kitchen counter shelf - table
            cup1 cup2 cup3 plate glass - item
            tray1 - tray)
  (:init (robot-at counter) (hand-empty)
         (on cup1 kitchen) (on cup2 kitchen) (on cup3 kitchen)
         (on plate kitchen) (on glass kitchen) (on tray1 counter)
         (fragile glass))
  (:goal (and (on cup1 shelf) (on cup2 shelf) (on cup3 shelf)
              (on plate shelf) (on glass shelf) (on tray1 shelf)
              (robot-at counter))))
