(define (problem group_param_team)
 (:domain group_param_team)
 (:objects
    robot_0 robot_1 robot_2 - robot
 )
 (:init
    (last_robot robot_2)
    (ready_robot robot_0)
    (succ_robot robot_1 robot_0)
    (succ_robot robot_2 robot_1)
 )
 (:goal (and (lifted box)))
)
