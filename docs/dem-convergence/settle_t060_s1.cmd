burrow dem --set robot.bevel_deg=90 --set robot.length_m=0.06 --position -0.03,0,-0.045 --velocity 0.02,0,0 --set dem.seed=86028121 --set dem.settle_s=0.6 --out out/dem-conv/settle_t060_s1
