(define (problem bool_switch_on)
 (:domain bool_switch_on)
 (:init
 )
 (:goal (and (on lamp)))
)
