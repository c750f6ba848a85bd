(define (domain abpl_problem-domain)
 (:requirements :strips :typing :negative-preconditions)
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
 (:action switch_on
  :parameters ()
  :precondition (and (not (on lamp_1)))
  :effect (and (on lamp_1)))
)
