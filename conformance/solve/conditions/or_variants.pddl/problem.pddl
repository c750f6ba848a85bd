(define (problem or_variants)
 (:domain or_variants)
 (:init
 )
 (:goal (and (open door)))
)
