burrow dem --set robot.bevel_deg=90 --set robot.length_m=0.06 --position -0.03,0,-0.045 --velocity 0.02,0,0 --set dem.seed=86028121 --set dem.wall_clearance_m=0.09 --out out/dem-conv/walls_c90_s1
