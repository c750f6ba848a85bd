(define (domain goal_disjunction)
 (:requirements :strips :typing :negative-preconditions :action-costs)
 (:types
    lamp - object
 )
 (:constants
    a b - lamp
 )
 (:predicates
    (on ?lamp - lamp)
    (broken ?lamp - lamp)
    (playing)
    (goal_reached)
 )
 (:functions (total-cost) - number)
 (:action switch_on
  :parameters (?l - lamp)
  :precondition (and (not (broken ?l)) (playing))
  :effect (and (on ?l) (increase (total-cost) 1)))
 (:action reach_goal__0
  :parameters ()
  :precondition (and (on a) (playing))
  :effect (and (not (playing)) (goal_reached) (increase (total-cost) 0)))
 (:action reach_goal__1
  :parameters ()
  :precondition (and (on b) (playing))
  :effect (and (not (playing)) (goal_reached) (increase (total-cost) 0)))
)
