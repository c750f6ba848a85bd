(define (domain abpl_problem-domain)
 (:requirements :strips :typing :negative-preconditions)
 (:types
    object_ - object
    lamp door - object_
 )
 (:constants
   a b - lamp
   door_1 - door
 )
 (:predicates 
             (on ?x0 - lamp)
             (open ?x0_0 - door)
 )
 (:action switch_on
  :parameters ( ?l - lamp)
  :precondition (and (not (on ?l)))
  :effect (and (on ?l)))
 (:action open_door__0
  :parameters ()
  :precondition (and (on a))
  :effect (and (open door_1)))
 (:action open_door__1
  :parameters ()
  :precondition (and (on b))
  :effect (and (open door_1)))
)
