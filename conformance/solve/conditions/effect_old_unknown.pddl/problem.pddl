(define (problem abpl_problem-problem)
 (:domain abpl_problem-domain)
 (:objects
   b1 b2 - ball
   ra rb - room
 )
 (:init
              (at_ b1 ra)
              (at_none b2)
 )
 (:goal (and 
           (at_ b1 rb)
           (at_ b2 rb)
        )
 )
)
