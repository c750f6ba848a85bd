(define (domain blocks_sussman)
 (:requirements :strips :typing)
 (:types
    block hand table - object
 )
 (:constants
    hand - hand
    table - table
 )
 (:predicates
    (on ?block - block ?obj)
    (on_none ?block - block)
    (clear ?block - block)
    (holding ?hand - hand ?block - block)
    (holding_none ?hand - hand)
 )
 (:action pick_up
  :parameters (?b - block)
  :precondition (and (holding_none hand) (clear ?b) (on ?b table))
  :effect (and (not (holding_none hand)) (not (on ?b table)) (not (clear ?b)) (holding hand ?b) (on_none ?b)))
 (:action put_down__0
  :parameters (?b - block)
  :precondition (and (holding hand ?b) (on_none ?b))
  :effect (and (not (holding hand ?b)) (not (on_none ?b)) (holding_none hand) (on ?b table) (clear ?b)))
 (:action put_down__1
  :parameters (?b - block ?old1)
  :precondition (and (holding hand ?b) (on ?b ?old1))
  :effect (and (not (holding hand ?b)) (not (on ?b ?old1)) (holding_none hand) (on ?b table) (clear ?b)))
 (:action unstack
  :parameters (?b - block ?c - block)
  :precondition (and (holding_none hand) (clear ?b) (on ?b ?c))
  :effect (and (not (holding_none hand)) (not (on ?b ?c)) (not (clear ?b)) (holding hand ?b) (on_none ?b) (clear ?c)))
 (:action stack__0
  :parameters (?b - block ?c - block)
  :precondition (and (holding hand ?b) (clear ?c) (on_none ?b))
  :effect (and (not (holding hand ?b)) (not (on_none ?b)) (not (clear ?c)) (holding_none hand) (on ?b ?c) (clear ?b)))
 (:action stack__1
  :parameters (?b - block ?c - block ?old1)
  :precondition (and (holding hand ?b) (clear ?c) (on ?b ?old1))
  :effect (and (not (holding hand ?b)) (not (on ?b ?old1)) (not (clear ?c)) (holding_none hand) (on ?b ?c) (clear ?b)))
)
