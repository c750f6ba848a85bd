(define (problem abpl_problem-problem)
 (:domain abpl_problem-domain)
 (:objects
 )
 (:init
              (on lamp_1)
 )
 (:goal (and 
           (on lamp_1)
        )
 )
)
