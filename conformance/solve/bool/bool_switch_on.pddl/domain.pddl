(define (domain bool_switch_on)
 (:requirements :strips :typing :negative-preconditions)
 (:types
    lamp - object
 )
 (:constants
    lamp - lamp
 )
 (:predicates
    (on ?lamp - lamp)
 )
 (:action switch_on
  :parameters ()
  :precondition (and (not (on lamp)))
  :effect (and (on lamp)))
)
