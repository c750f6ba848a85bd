(define (domain abpl_problem-domain)
 (:requirements :strips :typing :negative-preconditions :action-costs)
 (:types
    object_ - object
    tile color - object_
 )
 (:constants
   t1 t2 - tile
 )
 (:predicates 
             (color_1 ?x0 - tile ?x1 - color)
             (playing)
             (goal_reached)
 )
 (:functions 
             (total-cost)
 )
 (:action paint
  :parameters ( ?t - tile ?c - color ?old1 - color)
  :precondition (and (not (color_1 ?t ?c)) (color_1 ?t ?old1) (playing))
  :effect (and (not (color_1 ?t ?old1)) (color_1 ?t ?c) (increase (total-cost) 1)))
 (:action reach_goal
  :parameters ( ?v1 - color)
  :precondition (and (color_1 t1 ?v1) (not (color_1 t2 ?v1)) (playing))
  :effect (and (not (playing)) (goal_reached) (increase (total-cost) 0)))
)
