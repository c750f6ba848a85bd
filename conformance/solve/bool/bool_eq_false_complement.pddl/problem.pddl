(define (problem abpl_problem-problem)
 (:domain abpl_problem-domain)
 (:objects
 )
 (:init
              (locked door_1)
              (not_open door_1)
 )
 (:goal (and 
           (open door_1)
        )
 )
)
