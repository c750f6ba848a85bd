(define (problem zero_param_action)
 (:domain zero_param_action)
 (:init
 )
 (:goal (and (pressed button)))
)
