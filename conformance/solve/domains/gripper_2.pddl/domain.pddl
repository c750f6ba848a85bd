(define (domain gripper_2)
 (:requirements :strips :typing)
 (:types
    ball count gripper robot room state_ball - object
 )
 (:constants
    robby - robot
 )
 (:predicates
    (ball_at ?ball - ball ?room - room)
    (ball_at_none ?ball - ball)
    (carrying ?gripper - gripper ?ball - ball)
    (carrying_none ?gripper - gripper)
    (robot_at ?robot - robot ?room - room)
    (next_count ?count1 - count ?count2 - count)
    (count_ball ?state_ball - state_ball ?count - count)
    (fits_ball ?state_ball - state_ball ?count - count)
    (move_pick ?state_ball1 - state_ball ?state_ball2 - state_ball ?room - room ?gripper - gripper)
    (move_drop__0 ?state_ball1 - state_ball ?state_ball2 - state_ball ?gripper - gripper ?room - room)
    (ready_gripper ?obj)
    (succ_gripper ?gripper - gripper ?obj)
    (last_gripper ?obj)
 )
 (:action move
  :parameters (?from - room ?to - room)
  :precondition (and (robot_at robby ?from))
  :effect (and (not (robot_at robby ?from)) (robot_at robby ?to)))
 (:action pick__count__r
  :parameters (?room - room ?g - gripper ?from_state - state_ball ?to_state - state_ball ?n_from - count ?n_from_less - count ?n_to - count ?n_to_more - count ?next - gripper)
  :precondition (and (robot_at robby ?room) (carrying_none ?g) (move_pick ?from_state ?to_state ?room ?g) (count_ball ?from_state ?n_from) (next_count ?n_from_less ?n_from) (count_ball ?to_state ?n_to) (next_count ?n_to ?n_to_more) (fits_ball ?from_state ?n_from) (fits_ball ?to_state ?n_to_more) (ready_gripper ?g) (succ_gripper ?next ?g))
  :effect (and (not (carrying_none ?g)) (not (count_ball ?from_state ?n_from)) (not (count_ball ?to_state ?n_to)) (count_ball ?from_state ?n_from_less) (count_ball ?to_state ?n_to_more) (ready_gripper ?next)))
 (:action pick__count__l
  :parameters (?room - room ?g - gripper ?from_state - state_ball ?to_state - state_ball ?n_from - count ?n_from_less - count ?n_to - count ?n_to_more - count)
  :precondition (and (robot_at robby ?room) (carrying_none ?g) (move_pick ?from_state ?to_state ?room ?g) (count_ball ?from_state ?n_from) (next_count ?n_from_less ?n_from) (count_ball ?to_state ?n_to) (next_count ?n_to ?n_to_more) (fits_ball ?from_state ?n_from) (fits_ball ?to_state ?n_to_more) (ready_gripper ?g) (last_gripper ?g))
  :effect (and (not (carrying_none ?g)) (not (count_ball ?from_state ?n_from)) (not (count_ball ?to_state ?n_to)) (count_ball ?from_state ?n_from_less) (count_ball ?to_state ?n_to_more)))
 (:action drop__0__count__r
  :parameters (?room - room ?g - gripper ?from_state - state_ball ?to_state - state_ball ?n_from - count ?n_from_less - count ?n_to - count ?n_to_more - count ?next - gripper)
  :precondition (and (robot_at robby ?room) (move_drop__0 ?from_state ?to_state ?g ?room) (count_ball ?from_state ?n_from) (next_count ?n_from_less ?n_from) (count_ball ?to_state ?n_to) (next_count ?n_to ?n_to_more) (fits_ball ?from_state ?n_from) (fits_ball ?to_state ?n_to_more) (ready_gripper ?g) (succ_gripper ?next ?g))
  :effect (and (not (count_ball ?from_state ?n_from)) (not (count_ball ?to_state ?n_to)) (carrying_none ?g) (count_ball ?from_state ?n_from_less) (count_ball ?to_state ?n_to_more) (ready_gripper ?next)))
 (:action drop__0__count__l
  :parameters (?room - room ?g - gripper ?from_state - state_ball ?to_state - state_ball ?n_from - count ?n_from_less - count ?n_to - count ?n_to_more - count)
  :precondition (and (robot_at robby ?room) (move_drop__0 ?from_state ?to_state ?g ?room) (count_ball ?from_state ?n_from) (next_count ?n_from_less ?n_from) (count_ball ?to_state ?n_to) (next_count ?n_to ?n_to_more) (fits_ball ?from_state ?n_from) (fits_ball ?to_state ?n_to_more) (ready_gripper ?g) (last_gripper ?g))
  :effect (and (not (count_ball ?from_state ?n_from)) (not (count_ball ?to_state ?n_to)) (carrying_none ?g) (count_ball ?from_state ?n_from_less) (count_ball ?to_state ?n_to_more)))
)
