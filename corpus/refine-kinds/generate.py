"""Writes each domain's files and its experience: `exact.jsonl` without an
argument, `noisy.jsonl` with the readings' noise sd (0.3 here). Run from
this folder."""
import json, random, os, sys
noise = float(sys.argv[1]) if len(sys.argv) > 1 else 0.0
tag = "noisy" if noise else "exact"
rnd = random.Random(7)
def write(name, domain, problem, rows):
    os.makedirs(name, exist_ok=True)
    open(f"{name}/domain.pddl","w").write(domain)
    open(f"{name}/p01.pddl","w").write(problem)
    with open(f"{name}/{tag}.jsonl","w") as f:
        for r in rows: f.write(json.dumps(r)+"\n")
# crane: truth mass <= 10 - 0.5 reach (reach 0..12), KB mass <= 10
crane_d = """(define (domain crane)
 (:requirements :strips :typing :numeric-fluents)
 (:types crane load)
 (:predicates (lifted ?l - load) (free ?c - crane))
 (:functions (reach ?c - crane) (mass ?l - load) (capacity ?c - crane) (max-reach ?c - crane))
 (:action lift :parameters (?c - crane ?l - load)
   :precondition (and (free ?c) (<= (reach ?c) (max-reach ?c)) (<= (mass ?l) (capacity ?c)))
   :effect (and (lifted ?l))))
"""
crane_p = """(define (problem lift1) (:domain crane)
 (:objects c1 - crane l1 - load)
 (:init (free c1) (= (reach c1) 6) (= (mass l1) 5) (= (capacity c1) 10) (= (max-reach c1) 12))
 (:goal (lifted l1)))
"""
rows=[]
for i in range(80):
    reach = round(rnd.uniform(0,12),2); mass = round(rnd.uniform(0,10),2)
    ok = mass <= 10 - 0.5*reach
    rows.append({"action":"lift","args":["c1","l1"],"outcome":"succeeded" if ok else "failed",
      "observed":{"(reach c1)":round(reach+rnd.gauss(0,noise),3),"(mass l1)":round(mass+rnd.gauss(0,noise),3)}})
write("crane", crane_d, crane_p, rows)
# warehouse: truth payload+weight <= 40, KB max-payload 50
wh_d = """(define (domain warehouse)
 (:requirements :strips :typing :numeric-fluents)
 (:types robot parcel)
 (:predicates (carried ?p - parcel))
 (:functions (payload ?r - robot) (weight ?p - parcel) (max-payload ?r - robot))
 (:action pick :parameters (?r - robot ?p - parcel)
   :precondition (and (not (carried ?p)) (<= (+ (payload ?r) (weight ?p)) (max-payload ?r)))
   :effect (and (carried ?p) (increase (payload ?r) (weight ?p)))))
"""
wh_p = """(define (problem pick1) (:domain warehouse)
 (:objects r1 - robot p1 - parcel)
 (:init (= (payload r1) 10) (= (weight p1) 5) (= (max-payload r1) 50))
 (:goal (carried p1)))
"""
rows=[]
for i in range(60):
    payload = round(rnd.uniform(0,30),1); weight = round(rnd.uniform(1,20),1)
    ok = payload + weight <= 40
    rows.append({"action":"pick","args":["r1","p1"],"outcome":"succeeded" if ok else "failed",
      "observed":{"(payload r1)":round(payload+rnd.gauss(0,noise),3),"(weight p1)":round(weight+rnd.gauss(0,noise),3)}})
write("warehouse", wh_d, wh_p, rows)
# drone: truth altitude <= 100, KB literal 120
dr_d = """(define (domain drone)
 (:requirements :strips :typing :numeric-fluents)
 (:types drone)
 (:predicates (photographed ?d - drone))
 (:functions (altitude ?d - drone))
 (:action photograph :parameters (?d - drone)
   :precondition (and (<= (altitude ?d) 120))
   :effect (and (photographed ?d))))
"""
dr_p = """(define (problem photo1) (:domain drone)
 (:objects d1 - drone)
 (:init (= (altitude d1) 50))
 (:goal (photographed d1)))
"""
rows=[]
for i in range(50):
    alt = round(rnd.uniform(20,120),1)
    ok = alt <= 100
    rows.append({"action":"photograph","args":["d1"],"outcome":"succeeded" if ok else "failed",
      "observed":{"(altitude d1)":round(alt+rnd.gauss(0,noise),3)}})
write("drone", dr_d, dr_p, rows)
