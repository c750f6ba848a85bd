(define (problem abpl_problem-problem)
 (:domain abpl_problem-domain)
 (:objects
   rooma roomb - room
   robby_gripper_0 robby_gripper_1 - gripper
   n0 n1 n2 - count
   ball_s0 ball_s1 ball_s2 ball_s3 - state_ball
 )
 (:init
              (carrying_none robby_gripper_0)
              (carrying_none robby_gripper_1)
              (count_ball ball_s0 n2)
              (count_ball ball_s1 n0)
              (count_ball ball_s2 n0)
              (count_ball ball_s3 n0)
              (last_robby_gripper robby_gripper_1)
              (move_drop__0 ball_s1 ball_s0 robby_gripper_0 rooma)
              (move_drop__0 ball_s1 ball_s3 robby_gripper_0 roomb)
              (move_drop__0 ball_s2 ball_s0 robby_gripper_1 rooma)
              (move_drop__0 ball_s2 ball_s3 robby_gripper_1 roomb)
              (move_pick ball_s0 ball_s1 rooma robby_gripper_0)
              (move_pick ball_s0 ball_s2 rooma robby_gripper_1)
              (move_pick ball_s3 ball_s1 roomb robby_gripper_0)
              (move_pick ball_s3 ball_s2 roomb robby_gripper_1)
              (next_count n0 n1)
              (next_count n1 n2)
              (ready_robby_gripper robby_gripper_0)
              (robot_at robby rooma)
              (succ_robby_gripper robby_gripper_0 robby_gripper_1)
 )
 (:goal (and 
           (count_ball ball_s0 n0)
           (count_ball ball_s1 n0)
           (count_ball ball_s2 n0)
           (count_ball ball_s3 n2)
        )
 )
)
