(define (domain abpl_problem-domain)
 (:requirements :strips :typing)
 (:types
    object_ - object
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
             (ready_ball ?x0_2 - object_)
             (succ_ball ?x0_2 - object_ ?x1_0 - ball)
             (last_ball ?x0_2 - object_)
             (ready_robby_gripper ?x0_2 - object_)
             (succ_robby_gripper ?x0_2 - object_ ?x1_1 - gripper)
             (last_robby_gripper ?x0_2 - object_)
 )
 (:action move
  :parameters ( ?from - room ?to - room)
  :precondition (and (robot_at robby ?from))
  :effect (and (not (robot_at robby ?from)) (robot_at robby ?to)))
 (:action pick__r__r
  :parameters ( ?b - ball ?room - room ?g - gripper ?next - ball ?next1 - gripper)
  :precondition (and (ball_at ?b ?room) (robot_at robby ?room) (carrying_none ?g) (ready_ball ?b) (succ_ball ?b ?next) (ready_robby_gripper ?g) (succ_robby_gripper ?g ?next1))
  :effect (and (not (carrying_none ?g)) (not (ball_at ?b ?room)) (carrying ?g ?b) (ball_at_none ?b) (ready_ball ?next) (ready_robby_gripper ?next1)))
 (:action pick__r__l
  :parameters ( ?b - ball ?room - room ?g - gripper ?next - ball)
  :precondition (and (ball_at ?b ?room) (robot_at robby ?room) (carrying_none ?g) (ready_ball ?b) (succ_ball ?b ?next) (ready_robby_gripper ?g) (last_robby_gripper ?g))
  :effect (and (not (carrying_none ?g)) (not (ball_at ?b ?room)) (carrying ?g ?b) (ball_at_none ?b) (ready_ball ?next)))
 (:action pick__l__r
  :parameters ( ?b - ball ?room - room ?g - gripper ?next_0 - gripper)
  :precondition (and (ball_at ?b ?room) (robot_at robby ?room) (carrying_none ?g) (ready_ball ?b) (last_ball ?b) (ready_robby_gripper ?g) (succ_robby_gripper ?g ?next_0))
  :effect (and (not (carrying_none ?g)) (not (ball_at ?b ?room)) (carrying ?g ?b) (ball_at_none ?b) (ready_robby_gripper ?next_0)))
 (:action pick__l__l
  :parameters ( ?b - ball ?room - room ?g - gripper)
  :precondition (and (ball_at ?b ?room) (robot_at robby ?room) (carrying_none ?g) (ready_ball ?b) (last_ball ?b) (ready_robby_gripper ?g) (last_robby_gripper ?g))
  :effect (and (not (carrying_none ?g)) (not (ball_at ?b ?room)) (carrying ?g ?b) (ball_at_none ?b)))
 (:action drop__0__r__r
  :parameters ( ?b - ball ?room - room ?g - gripper ?next - ball ?next1 - gripper)
  :precondition (and (carrying ?g ?b) (robot_at robby ?room) (ball_at_none ?b) (ready_ball ?b) (succ_ball ?b ?next) (ready_robby_gripper ?g) (succ_robby_gripper ?g ?next1))
  :effect (and (not (carrying ?g ?b)) (not (ball_at_none ?b)) (carrying_none ?g) (ball_at ?b ?room) (ready_ball ?next) (ready_robby_gripper ?next1)))
 (:action drop__0__r__l
  :parameters ( ?b - ball ?room - room ?g - gripper ?next - ball)
  :precondition (and (carrying ?g ?b) (robot_at robby ?room) (ball_at_none ?b) (ready_ball ?b) (succ_ball ?b ?next) (ready_robby_gripper ?g) (last_robby_gripper ?g))
  :effect (and (not (carrying ?g ?b)) (not (ball_at_none ?b)) (carrying_none ?g) (ball_at ?b ?room) (ready_ball ?next)))
 (:action drop__0__l__r
  :parameters ( ?b - ball ?room - room ?g - gripper ?next_0 - gripper)
  :precondition (and (carrying ?g ?b) (robot_at robby ?room) (ball_at_none ?b) (ready_ball ?b) (last_ball ?b) (ready_robby_gripper ?g) (succ_robby_gripper ?g ?next_0))
  :effect (and (not (carrying ?g ?b)) (not (ball_at_none ?b)) (carrying_none ?g) (ball_at ?b ?room) (ready_robby_gripper ?next_0)))
 (:action drop__0__l__l
  :parameters ( ?b - ball ?room - room ?g - gripper)
  :precondition (and (carrying ?g ?b) (robot_at robby ?room) (ball_at_none ?b) (ready_ball ?b) (last_ball ?b) (ready_robby_gripper ?g) (last_robby_gripper ?g))
  :effect (and (not (carrying ?g ?b)) (not (ball_at_none ?b)) (carrying_none ?g) (ball_at ?b ?room)))
 (:action drop__1__r__r
  :parameters ( ?b - ball ?room - room ?g - gripper ?old1 - room ?next - ball ?next1 - gripper)
  :precondition (and (carrying ?g ?b) (robot_at robby ?room) (ball_at ?b ?old1) (ready_ball ?b) (succ_ball ?b ?next) (ready_robby_gripper ?g) (succ_robby_gripper ?g ?next1))
  :effect (and (not (carrying ?g ?b)) (not (ball_at ?b ?old1)) (carrying_none ?g) (ball_at ?b ?room) (ready_ball ?next) (ready_robby_gripper ?next1)))
 (:action drop__1__r__l
  :parameters ( ?b - ball ?room - room ?g - gripper ?old1 - room ?next - ball)
  :precondition (and (carrying ?g ?b) (robot_at robby ?room) (ball_at ?b ?old1) (ready_ball ?b) (succ_ball ?b ?next) (ready_robby_gripper ?g) (last_robby_gripper ?g))
  :effect (and (not (carrying ?g ?b)) (not (ball_at ?b ?old1)) (carrying_none ?g) (ball_at ?b ?room) (ready_ball ?next)))
 (:action drop__1__l__r
  :parameters ( ?b - ball ?room - room ?g - gripper ?old1 - room ?next_0 - gripper)
  :precondition (and (carrying ?g ?b) (robot_at robby ?room) (ball_at ?b ?old1) (ready_ball ?b) (last_ball ?b) (ready_robby_gripper ?g) (succ_robby_gripper ?g ?next_0))
  :effect (and (not (carrying ?g ?b)) (not (ball_at ?b ?old1)) (carrying_none ?g) (ball_at ?b ?room) (ready_robby_gripper ?next_0)))
 (:action drop__1__l__l
  :parameters ( ?b - ball ?room - room ?g - gripper ?old1 - room)
  :precondition (and (carrying ?g ?b) (robot_at robby ?room) (ball_at ?b ?old1) (ready_ball ?b) (last_ball ?b) (ready_robby_gripper ?g) (last_robby_gripper ?g))
  :effect (and (not (carrying ?g ?b)) (not (ball_at ?b ?old1)) (carrying_none ?g) (ball_at ?b ?room)))
)
