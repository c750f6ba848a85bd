"""`ikeabot trials`: many seeded demo runs with faults, in parallel on Ray, and a summary."""
