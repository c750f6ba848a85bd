(define (domain group_param_team)
 (:requirements :strips :typing :negative-preconditions :equality)
 (:types
    box robot - object
 )
 (:constants
    box - box
 )
 (:predicates
    (ready ?robot - robot)
    (lifted ?box - box)
    (ready_robot ?obj)
    (succ_robot ?robot - robot ?obj)
    (last_robot ?obj)
 )
 (:action prepare__r
  :parameters (?r - robot ?next - robot)
  :precondition (and (not (ready ?r)) (ready_robot ?r) (succ_robot ?next ?r))
  :effect (and (ready ?r) (ready_robot ?next)))
 (:action prepare__l
  :parameters (?r - robot)
  :precondition (and (not (ready ?r)) (ready_robot ?r) (last_robot ?r))
  :effect (and (ready ?r)))
 (:action lift
  :parameters (?r_0 - robot ?r_1 - robot)
  :precondition (and (not (= ?r_0 ?r_1)) (ready ?r_0) (ready ?r_1) (not (lifted box)))
  :effect (and (lifted box)))
)
