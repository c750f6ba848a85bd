(define (domain zero_param_action)
 (:requirements :strips :typing)
 (:types
    button - object
 )
 (:constants
    button - button
 )
 (:predicates
    (pressed ?button - button)
 )
 (:action press
  :parameters ()
  :precondition (and )
  :effect (and (pressed button)))
)
