(define (domain abpl_problem-domain)
 (:requirements :strips :typing)
 (:types
    object_ - object
    door - object_
 )
 (:constants
   door_1 - door
 )
 (:predicates 
             (locked ?x0 - door)
             (not_locked ?x0 - door)
             (open ?x0 - door)
             (not_open ?x0 - door)
 )
 (:action unlock
  :parameters ()
  :precondition (and (locked door_1))
  :effect (and (not (locked door_1)) (not_locked door_1)))
 (:action lock
  :parameters ()
  :precondition (and (not_locked door_1) (not_open door_1))
  :effect (and (not (not_locked door_1)) (locked door_1)))
 (:action open_door
  :parameters ()
  :precondition (and (not_locked door_1) (not_open door_1))
  :effect (and (not (not_open door_1)) (open door_1)))
)
