import sys, time, numpy as np
sys.path.insert(0, "/work/main/tests")
import farsa
from test_reach_grasp import placements, scripted_grasp
out = {}
for engine in (["engine=dynamic"], ["engine=warp", "engine.device=cpu"]):
    e = farsa.compile(farsa.compose(["+robot=icub", "+task=reach_grasp"] + engine))
    balls = placements(e.task)[:5]
    t = time.time(); _, per_trial, details = scripted_grasp(e, balls); print(engine, "wall", round(time.time() - t, 1), flush=True)
    out[engine[0]] = (per_trial[0], details)
    print(" per trial", np.round(per_trial[0], 4), "success", details["success"][0], "o_z", np.round(details["o_z"][0], 3), flush=True)
a, b = out["engine=dynamic"][0], out["engine=warp"][0]
print("max |fitness diff|", np.abs(a - b).max())
