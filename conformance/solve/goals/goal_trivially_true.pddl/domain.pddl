(define (domain abpl_problem-domain)
 (:requirements :strips :typing)
 (:types
    object_ - object
    lamp - object_
 )
 (:constants
   lamp_1 - lamp
 )
 (:predicates 
             (on ?x0 - lamp)
 )
 (:action switch_off
  :parameters ()
  :precondition (and (on lamp_1))
  :effect (and (not (on lamp_1))))
)
