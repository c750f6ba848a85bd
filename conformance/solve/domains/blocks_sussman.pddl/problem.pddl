(define (problem blocks_sussman)
 (:domain blocks_sussman)
 (:objects
    a b c - block
 )
 (:init
    (clear b)
    (clear c)
    (holding_none hand)
    (on a table)
    (on b table)
    (on c a)
 )
 (:goal (and (on a b) (on b c)))
)
