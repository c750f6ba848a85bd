(define (domain abpl_problem-domain)
 (:requirements :strips :typing :negative-preconditions :equality)
 (:types
    object_ - object
    robot box - object_
 )
 (:constants
   box_1 - box
 )
 (:predicates 
             (ready ?x0 - robot)
             (lifted ?x0_0 - box)
             (ready_robot ?x0_1 - object_)
             (succ_robot ?x0_1 - object_ ?x1 - robot)
             (last_robot ?x0_1 - object_)
 )
 (:action prepare__r
  :parameters ( ?r - robot ?next - robot)
  :precondition (and (not (ready ?r)) (ready_robot ?r) (succ_robot ?r ?next))
  :effect (and (ready ?r) (ready_robot ?next)))
 (:action prepare__l
  :parameters ( ?r - robot)
  :precondition (and (not (ready ?r)) (ready_robot ?r) (last_robot ?r))
  :effect (and (ready ?r)))
 (:action lift
  :parameters ( ?r_0 - robot ?r_1 - robot)
  :precondition (and (not (= ?r_0 ?r_1)) (ready ?r_0) (ready ?r_1) (not (lifted box_1)))
  :effect (and (lifted box_1)))
)
