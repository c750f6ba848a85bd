(define (domain abpl_problem-domain)
 (:requirements :strips :typing)
 (:types
    object_ - object
    button - object_
 )
 (:constants
   button_1 - button
 )
 (:predicates 
             (pressed ?x0 - button)
 )
 (:action press
  :parameters ()
  :precondition (and )
  :effect (and (pressed button_1)))
)
