(define (domain bool_eq_false_complement)
 (:requirements :strips :typing)
 (:types
    door - object
 )
 (:constants
    door - door
 )
 (:predicates
    (locked ?door - door)
    (not_locked ?door - door)
    (open ?door - door)
    (not_open ?door - door)
 )
 (:action unlock
  :parameters ()
  :precondition (and (locked door))
  :effect (and (not (locked door)) (not_locked door)))
 (:action lock
  :parameters ()
  :precondition (and (not_locked door) (not_open door))
  :effect (and (not (not_locked door)) (locked door)))
 (:action open_door
  :parameters ()
  :precondition (and (not_locked door) (not_open door))
  :effect (and (not (not_open door)) (open door)))
)
