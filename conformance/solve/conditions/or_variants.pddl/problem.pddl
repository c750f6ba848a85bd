(define (problem abpl_problem-problem)
 (:domain abpl_problem-domain)
 (:objects
 )
 (:init
 )
 (:goal (and 
           (open door_1)
        )
 )
)
