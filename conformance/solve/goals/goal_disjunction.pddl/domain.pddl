(define (domain abpl_problem-domain)
 (:requirements :strips :typing :negative-preconditions :action-costs)
 (:types
    object_ - object
    lamp - object_
 )
 (:constants
   a b - lamp
 )
 (:predicates 
             (on ?x0 - lamp)
             (broken ?x0 - lamp)
             (playing)
             (goal_reached)
 )
 (:functions 
             (total-cost)
 )
 (:action switch_on
  :parameters ( ?l - lamp)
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
