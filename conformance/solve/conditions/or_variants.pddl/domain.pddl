(define (domain or_variants)
 (:requirements :strips :typing :negative-preconditions)
 (:types
    door lamp - object
 )
 (:constants
    door - door
    a b - lamp
 )
 (:predicates
    (on ?lamp - lamp)
    (open ?door - door)
 )
 (:action switch_on
  :parameters (?l - lamp)
  :precondition (and (not (on ?l)))
  :effect (and (on ?l)))
 (:action open_door__0
  :parameters ()
  :precondition (and (on a))
  :effect (and (open door)))
 (:action open_door__1
  :parameters ()
  :precondition (and (on b))
  :effect (and (open door)))
)
