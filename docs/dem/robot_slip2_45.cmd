burrow dem --set dem.wall_clearance_m=0.07 --set robot.length_m=0.12 --position -0.06,0,-0.045 --velocity 0.0199878165404,0.00069798993405,0 --out out/dem/robot_slip2_45
