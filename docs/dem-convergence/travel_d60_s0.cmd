burrow dem --set robot.bevel_deg=90 --set robot.length_m=0.06 --position -0.03,0,-0.045 --velocity 0.02,0,0 --set dem.seed=15485863 --set dem.travel_m=0.06 --out out/dem-conv/travel_d60_s0
