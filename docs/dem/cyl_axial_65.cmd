burrow dem --set dem.wall_clearance_m=0.07 --set robot.bevel_deg=90 --set robot.length_m=0.06 --position -0.03,0,-0.065 --velocity 0.02,0,0 --out out/dem/cyl_axial_65
