(define (problem goal_trivially_true)
 (:domain goal_trivially_true)
 (:init
    (on lamp)
 )
 (:goal (and (on lamp)))
)
