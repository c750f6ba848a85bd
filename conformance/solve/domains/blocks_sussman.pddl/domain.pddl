(define (domain abpl_problem-domain)
 (:requirements :strips :typing)
 (:types
    object_ - object
    block hand table - object_
 )
 (:constants
   hand_1 - hand
   table_1 - table
 )
 (:predicates 
             (on ?x0 - block ?x1 - object_)
             (on_none ?x0 - block)
             (clear ?x0 - block)
             (holding ?x0_0 - hand ?x1_0 - block)
             (holding_none ?x0_0 - hand)
 )
 (:action pick_up
  :parameters ( ?b - block)
  :precondition (and (holding_none hand_1) (clear ?b) (on ?b table_1))
  :effect (and (not (holding_none hand_1)) (not (on ?b table_1)) (not (clear ?b)) (holding hand_1 ?b) (on_none ?b)))
 (:action put_down__0
  :parameters ( ?b - block)
  :precondition (and (holding hand_1 ?b) (on_none ?b))
  :effect (and (not (holding hand_1 ?b)) (not (on_none ?b)) (holding_none hand_1) (on ?b table_1) (clear ?b)))
 (:action put_down__1
  :parameters ( ?b - block ?old1 - object_)
  :precondition (and (holding hand_1 ?b) (on ?b ?old1))
  :effect (and (not (holding hand_1 ?b)) (not (on ?b ?old1)) (holding_none hand_1) (on ?b table_1) (clear ?b)))
 (:action unstack
  :parameters ( ?b - block ?c - block)
  :precondition (and (holding_none hand_1) (clear ?b) (on ?b ?c))
  :effect (and (not (holding_none hand_1)) (not (on ?b ?c)) (not (clear ?b)) (holding hand_1 ?b) (on_none ?b) (clear ?c)))
 (:action stack__0
  :parameters ( ?b - block ?c - block)
  :precondition (and (holding hand_1 ?b) (clear ?c) (on_none ?b))
  :effect (and (not (holding hand_1 ?b)) (not (on_none ?b)) (not (clear ?c)) (holding_none hand_1) (on ?b ?c) (clear ?b)))
 (:action stack__1
  :parameters ( ?b - block ?c - block ?old1 - object_)
  :precondition (and (holding hand_1 ?b) (clear ?c) (on ?b ?old1))
  :effect (and (not (holding hand_1 ?b)) (not (on ?b ?old1)) (not (clear ?c)) (holding_none hand_1) (on ?b ?c) (clear ?b)))
)
