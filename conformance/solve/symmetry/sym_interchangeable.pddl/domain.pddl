(define (domain abpl_problem-domain)
 (:requirements :strips :typing :negative-preconditions :equality :action-costs)
 (:types
    object_ - object
    token place - object_
 )
 (:constants
   finish start_ - place
 )
 (:predicates 
             (at_ ?x0 - token ?x1 - place)
             (playing)
             (goal_reached)
             (ready_token ?x0_0 - object_)
             (succ_token ?x0_0 - object_ ?x1_0 - token)
             (last_token ?x0_0 - object_)
 )
 (:functions 
             (total-cost)
 )
 (:action move__r
  :parameters ( ?t - token ?next - token)
  :precondition (and (at_ ?t start_) (playing) (ready_token ?t) (succ_token ?t ?next))
  :effect (and (not (at_ ?t start_)) (at_ ?t finish) (ready_token ?next) (increase (total-cost) 1)))
 (:action move__l
  :parameters ( ?t - token)
  :precondition (and (at_ ?t start_) (playing) (ready_token ?t) (last_token ?t))
  :effect (and (not (at_ ?t start_)) (at_ ?t finish) (increase (total-cost) 1)))
 (:action reach_goal
  :parameters ( ?token_0 - token ?token_1 - token)
  :precondition (and (not (= ?token_0 ?token_1)) (at_ ?token_0 finish) (at_ ?token_1 finish) (playing))
  :effect (and (not (playing)) (goal_reached) (increase (total-cost) 0)))
)
