(define (problem effect_old_unknown)
 (:domain effect_old_unknown)
 (:objects
    b1 b2 - ball
    ra rb - room
 )
 (:init
    (at b1 ra)
    (at_none b2)
 )
 (:goal (and (at b1 rb) (at b2 rb)))
)
