(define (domain goal_trivially_true)
 (:requirements :strips :typing)
 (:types
    lamp - object
 )
 (:constants
    lamp - lamp
 )
 (:predicates
    (on ?lamp - lamp)
 )
 (:action switch_off
  :parameters ()
  :precondition (and (on lamp))
  :effect (and (not (on lamp))))
)
