; optimal-cost: 11
; cost-model: plan length (no :metric)
; reasoning: case and pen at the shop, d1 and d2 at home, capacity 5, weights
;   pen 1, documents 2. Best: put-in p1 shop, move shop home, put-in d1,
;   put-in d2 (load 5), move home office, take-out d1, take-out d2, take-out p1,
;   sign d1 office, sign d2 office (both filed), lock-office = 11. Signing at
;   home instead needs the pen out of the case at home and each document
;   filed separately (13); a capacity of 5 forbids carrying more. Verified by
;   exhaustive search (see corpus/README.md).
(define (problem cond-quant-p03)
  (:domain cond-quant)
  (:objects home shop - location d1 d2 - document p1 - pen)
  (:init
    (case-at shop)
    (at p1 shop)
    (at d1 home)
    (at d2 home)
    (= (load) 0)
    (= (capacity) 5)
    (= (weight d1) 2)
    (= (weight d2) 2)
    (= (weight p1) 1))
  (:goal (locked)))
