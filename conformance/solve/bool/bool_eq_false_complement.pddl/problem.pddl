(define (problem bool_eq_false_complement)
 (:domain bool_eq_false_complement)
 (:init
    (locked door)
    (not_open door)
 )
 (:goal (and (open door)))
)
