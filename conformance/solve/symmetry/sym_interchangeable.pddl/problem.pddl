(define (problem abpl_problem-problem)
 (:domain abpl_problem-domain)
 (:objects
   token_0 token_1 token_2 token_3 - token
 )
 (:init
              (at_ token_0 start_)
              (at_ token_1 start_)
              (at_ token_2 start_)
              (at_ token_3 start_)
              (last_token token_3)
              (playing)
              (ready_token token_0)
              (succ_token token_0 token_1)
              (succ_token token_1 token_2)
              (succ_token token_2 token_3)
              (= (total-cost) 0)
 )
 (:goal (and 
           (goal_reached)
        )
 )
 (:metric minimize (total-cost))
)
