(define (problem ref_prop_vs_prop_not_equal)
 (:domain ref_prop_vs_prop_not_equal)
 (:objects
    blue red - color
 )
 (:init
    (color t1 red)
    (color t2 red)
    (playing)
    (= (total-cost) 0)
 )
 (:goal (and (goal_reached)))
 (:metric minimize (total-cost))
)
