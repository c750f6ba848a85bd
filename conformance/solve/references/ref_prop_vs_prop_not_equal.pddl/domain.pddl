(define (domain ref_prop_vs_prop_not_equal)
 (:requirements :strips :typing :negative-preconditions :action-costs)
 (:types
    color tile - object
 )
 (:constants
    t1 t2 - tile
 )
 (:predicates
    (color ?tile - tile ?color - color)
    (playing)
    (goal_reached)
 )
 (:functions (total-cost) - number)
 (:action paint
  :parameters (?t - tile ?c - color ?old1 - color)
  :precondition (and (not (color ?t ?c)) (color ?t ?old1) (playing))
  :effect (and (not (color ?t ?old1)) (color ?t ?c) (increase (total-cost) 1)))
 (:action reach_goal
  :parameters (?v1 - color)
  :precondition (and (color t1 ?v1) (not (color t2 ?v1)) (playing))
  :effect (and (not (playing)) (goal_reached) (increase (total-cost) 0)))
)
