"""Writes each domain's experience: `exact.jsonl` without an argument,
`noisy.jsonl` with the readings' noise sd (0.3 here). Run from this
folder; the PDDL files are kept by hand (in `fmt`'s layout)."""
import json, random, os, sys
noise = float(sys.argv[1]) if len(sys.argv) > 1 else 0.0
tag = "noisy" if noise else "exact"
rnd = random.Random(7)
def write(name, rows):
    with open(f"{name}/{tag}.jsonl","w") as f:
        for r in rows: f.write(json.dumps(r)+"\n")
# crane: truth mass <= 10 - 0.5 reach (reach 0..12), KB mass <= 10
rows=[]
for i in range(80):
    reach = round(rnd.uniform(0,12),2); mass = round(rnd.uniform(0,10),2)
    ok = mass <= 10 - 0.5*reach
    rows.append({"action":"lift","args":["c1","l1"],"outcome":"succeeded" if ok else "failed",
      "observed":{"(reach c1)":round(reach+rnd.gauss(0,noise),3),"(mass l1)":round(mass+rnd.gauss(0,noise),3)}})
write("crane", rows)
# warehouse: truth payload+weight <= 40, KB max-payload 50
rows=[]
for i in range(60):
    payload = round(rnd.uniform(0,30),1); weight = round(rnd.uniform(1,20),1)
    ok = payload + weight <= 40
    rows.append({"action":"pick","args":["r1","p1"],"outcome":"succeeded" if ok else "failed",
      "observed":{"(payload r1)":round(payload+rnd.gauss(0,noise),3),"(weight p1)":round(weight+rnd.gauss(0,noise),3)}})
write("warehouse", rows)
# drone: truth altitude <= 100, KB literal 120
rows=[]
for i in range(50):
    alt = round(rnd.uniform(20,120),1)
    ok = alt <= 100
    rows.append({"action":"photograph","args":["d1"],"outcome":"succeeded" if ok else "failed",
      "observed":{"(altitude d1)":round(alt+rnd.gauss(0,noise),3)}})
write("drone", rows)
