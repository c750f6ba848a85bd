(define (domain abpl_problem-domain)
 (:requirements :strips :typing)
 (:types
    object_ - object
    ball room - object_
 )
 (:predicates 
             (at_ ?x0 - ball ?x1 - room)
             (at_none ?x0 - ball)
 )
 (:action teleport__0
  :parameters ( ?b - ball ?r - room)
  :precondition (and (at_none ?b))
  :effect (and (not (at_none ?b)) (at_ ?b ?r)))
 (:action teleport__1
  :parameters ( ?b - ball ?r - room ?old1 - room)
  :precondition (and (at_ ?b ?old1))
  :effect (and (not (at_ ?b ?old1)) (at_ ?b ?r)))
)
