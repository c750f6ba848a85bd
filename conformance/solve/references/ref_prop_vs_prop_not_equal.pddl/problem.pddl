(define (problem abpl_problem-problem)
 (:domain abpl_problem-domain)
 (:objects
   red blue - color
 )
 (:init
              (color_1 t1 red)
              (color_1 t2 red)
              (playing)
              (= (total-cost) 0)
 )
 (:goal (and 
           (goal_reached)
        )
 )
 (:metric minimize (total-cost))
)
