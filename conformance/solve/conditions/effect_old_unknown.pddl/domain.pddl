(define (domain effect_old_unknown)
 (:requirements :strips :typing)
 (:types
    ball room - object
 )
 (:predicates
    (at ?ball - ball ?room - room)
    (at_none ?ball - ball)
 )
 (:action teleport__0
  :parameters (?b - ball ?r - room)
  :precondition (and (at_none ?b))
  :effect (and (not (at_none ?b)) (at ?b ?r)))
 (:action teleport__1
  :parameters (?b - ball ?r - room ?old1 - room)
  :precondition (and (at ?b ?old1))
  :effect (and (not (at ?b ?old1)) (at ?b ?r)))
)
