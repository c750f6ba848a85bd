(define (problem abpl_problem-problem)
 (:domain abpl_problem-domain)
 (:objects
   ball_0 ball_1 - ball
   rooma roomb - room
   robby_gripper_0 robby_gripper_1 - gripper
 )
 (:init
              (ball_at ball_0 rooma)
              (ball_at ball_1 rooma)
              (carrying_none robby_gripper_0)
              (carrying_none robby_gripper_1)
              (last_ball ball_1)
              (last_robby_gripper robby_gripper_1)
              (ready_ball ball_0)
              (ready_robby_gripper robby_gripper_0)
              (robot_at robby rooma)
              (succ_ball ball_0 ball_1)
              (succ_robby_gripper robby_gripper_0 robby_gripper_1)
 )
 (:goal (and 
           (ball_at ball_0 roomb)
           (ball_at ball_1 roomb)
        )
 )
)
