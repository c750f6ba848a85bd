(define (domain abpl_problem-domain)
 (:requirements :strips :typing)
 (:types
    object_ count state_ball - object
    ball room gripper robot - object_
 )
 (:constants
   robby - robot
 )
 (:predicates 
             (ball_at ?x0 - ball ?x1 - room)
             (ball_at_none ?x0 - ball)
             (carrying ?x0_0 - gripper ?x1_0 - ball)
             (carrying_none ?x0_0 - gripper)
             (robot_at ?x0_1 - robot ?x1 - room)
             (next_count ?x0_2 - count ?x1_1 - count)
             (count_ball ?x0_3 - state_ball ?x1_1 - count)
             (fits_ball ?x0_3 - state_ball ?x1_1 - count)
             (move_pick ?x0_3 - state_ball ?x1_2 - state_ball ?x2 - room ?x3 - gripper)
             (move_drop__0 ?x0_3 - state_ball ?x1_2 - state_ball ?x2_0 - gripper ?x3_0 - room)
             (ready_robby_gripper ?x0_4 - object_)
             (succ_robby_gripper ?x0_4 - object_ ?x1_3 - gripper)
             (last_robby_gripper ?x0_4 - object_)
 )
 (:action move
  :parameters ( ?from - room ?to - room)
  :precondition (and (robot_at robby ?from))
  :effect (and (not (robot_at robby ?from)) (robot_at robby ?to)))
 (:action pick__count__r
  :parameters ( ?room - room ?g - gripper ?from_state - state_ball ?to_state - state_ball ?n_from - count ?n_from_less - count ?n_to - count ?n_to_more - count ?next - gripper)
  :precondition (and (robot_at robby ?room) (carrying_none ?g) (move_pick ?from_state ?to_state ?room ?g) (count_ball ?from_state ?n_from) (next_count ?n_from_less ?n_from) (count_ball ?to_state ?n_to) (next_count ?n_to ?n_to_more) (fits_ball ?from_state ?n_from) (fits_ball ?to_state ?n_to_more) (ready_robby_gripper ?g) (succ_robby_gripper ?g ?next))
  :effect (and (not (carrying_none ?g)) (not (count_ball ?from_state ?n_from)) (not (count_ball ?to_state ?n_to)) (count_ball ?from_state ?n_from_less) (count_ball ?to_state ?n_to_more) (ready_robby_gripper ?next)))
 (:action pick__count__l
  :parameters ( ?room - room ?g - gripper ?from_state - state_ball ?to_state - state_ball ?n_from - count ?n_from_less - count ?n_to - count ?n_to_more - count)
  :precondition (and (robot_at robby ?room) (carrying_none ?g) (move_pick ?from_state ?to_state ?room ?g) (count_ball ?from_state ?n_from) (next_count ?n_from_less ?n_from) (count_ball ?to_state ?n_to) (next_count ?n_to ?n_to_more) (fits_ball ?from_state ?n_from) (fits_ball ?to_state ?n_to_more) (ready_robby_gripper ?g) (last_robby_gripper ?g))
  :effect (and (not (carrying_none ?g)) (not (count_ball ?from_state ?n_from)) (not (count_ball ?to_state ?n_to)) (count_ball ?from_state ?n_from_less) (count_ball ?to_state ?n_to_more)))
 (:action drop__0__count__r
  :parameters ( ?room - room ?g - gripper ?from_state - state_ball ?to_state - state_ball ?n_from - count ?n_from_less - count ?n_to - count ?n_to_more - count ?next - gripper)
  :precondition (and (robot_at robby ?room) (move_drop__0 ?from_state ?to_state ?g ?room) (count_ball ?from_state ?n_from) (next_count ?n_from_less ?n_from) (count_ball ?to_state ?n_to) (next_count ?n_to ?n_to_more) (fits_ball ?from_state ?n_from) (fits_ball ?to_state ?n_to_more) (ready_robby_gripper ?g) (succ_robby_gripper ?g ?next))
  :effect (and (not (count_ball ?from_state ?n_from)) (not (count_ball ?to_state ?n_to)) (carrying_none ?g) (count_ball ?from_state ?n_from_less) (count_ball ?to_state ?n_to_more) (ready_robby_gripper ?next)))
 (:action drop__0__count__l
  :parameters ( ?room - room ?g - gripper ?from_state - state_ball ?to_state - state_ball ?n_from - count ?n_from_less - count ?n_to - count ?n_to_more - count)
  :precondition (and (robot_at robby ?room) (move_drop__0 ?from_state ?to_state ?g ?room) (count_ball ?from_state ?n_from) (next_count ?n_from_less ?n_from) (count_ball ?to_state ?n_to) (next_count ?n_to ?n_to_more) (fits_ball ?from_state ?n_from) (fits_ball ?to_state ?n_to_more) (ready_robby_gripper ?g) (last_robby_gripper ?g))
  :effect (and (not (count_ball ?from_state ?n_from)) (not (count_ball ?to_state ?n_to)) (carrying_none ?g) (count_ball ?from_state ?n_from_less) (count_ball ?to_state ?n_to_more)))
)
