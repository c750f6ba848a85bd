(define (problem abpl_problem-problem)
 (:domain abpl_problem-domain)
 (:objects
   robot_0 robot_1 robot_2 - robot
 )
 (:init
              (last_robot robot_2)
              (ready_robot robot_0)
              (succ_robot robot_0 robot_1)
              (succ_robot robot_1 robot_2)
 )
 (:goal (and 
           (lifted box_1)
        )
 )
)
