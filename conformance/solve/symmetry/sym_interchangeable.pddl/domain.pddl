(define (domain sym_interchangeable)
 (:requirements :strips :typing :equality :action-costs)
 (:types
    place token - object
 )
 (:constants
    finish start_ - place
 )
 (:predicates
    (at ?token - token ?place - place)
    (playing)
    (goal_reached)
    (ready_token ?obj)
    (succ_token ?token - token ?obj)
    (last_token ?obj)
 )
 (:functions (total-cost) - number)
 (:action move__r
  :parameters (?t - token ?next - token)
  :precondition (and (at ?t start_) (playing) (ready_token ?t) (succ_token ?next ?t))
  :effect (and (not (at ?t start_)) (at ?t finish) (ready_token ?next) (increase (total-cost) 1)))
 (:action move__l
  :parameters (?t - token)
  :precondition (and (at ?t start_) (playing) (ready_token ?t) (last_token ?t))
  :effect (and (not (at ?t start_)) (at ?t finish) (increase (total-cost) 1)))
 (:action reach_goal
  :parameters (?token_0 - token ?token_1 - token)
  :precondition (and (not (= ?token_0 ?token_1)) (at ?token_0 finish) (at ?token_1 finish) (playing))
  :effect (and (not (playing)) (goal_reached) (increase (total-cost) 0)))
)
