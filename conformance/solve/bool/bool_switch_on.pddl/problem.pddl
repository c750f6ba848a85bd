(define (problem abpl_problem-problem)
 (:domain abpl_problem-domain)
 (:objects
 )
 (:init
 )
 (:goal (and 
           (on lamp_1)
        )
 )
)
