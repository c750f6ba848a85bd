(define (problem abpl_problem-problem)
 (:domain abpl_problem-domain)
 (:objects
 )
 (:init
              (broken a)
              (playing)
              (= (total-cost) 0)
 )
 (:goal (and 
           (goal_reached)
        )
 )
 (:metric minimize (total-cost))
)
