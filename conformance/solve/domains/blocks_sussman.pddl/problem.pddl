(define (problem abpl_problem-problem)
 (:domain abpl_problem-domain)
 (:objects
   a b c - block
 )
 (:init
              (clear b)
              (clear c)
              (holding_none hand_1)
              (on a table_1)
              (on b table_1)
              (on c a)
 )
 (:goal (and 
           (on a b)
           (on b c)
        )
 )
)
