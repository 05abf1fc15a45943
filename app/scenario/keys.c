/* app/scenario/keys.c — the one table of scenario keys.
 *
 * Defaults are the paper's Table II with the mass assignment of
 * docs/reduced-models.md (m1 = 0.164 kg is the shell, as the paper's symbols
 * and text say; Table II's descriptions swap them). Ranges: lo > hi means unbounded. */
#include <math.h>
#include <stddef.h>

#include "scenario.h"

#define R(lo, hi, lo_open, hi_open) lo, hi, lo_open, hi_open
#define NONE 1.0, 0.0, 0, 0 /* no range */
#define POS 0.0, INFINITY, 1, 0 /* > 0 */
#define NONNEG 0.0, INFINITY, 0, 0 /* >= 0 */

#define FIELD(sec, field) offsetof(bw_spec, sec.field), sizeof(((bw_spec *)0)->sec.field)
#define K(sec, field, type, unit, def, range, choices, doc) \
  {#sec, #field, type, unit, def, range, choices, doc, FIELD(sec, field)}

static const bw_key keys[] = {
    K(scenario, name, BW_KEY_STRING, "", "", NONE, NULL,
      "scenario name used for the default output folder (default: the file's base name)"),
    K(scenario, description, BW_KEY_STRING, "", "", NONE, NULL, "free text, copied to summaries"),

    K(sim, model, BW_KEY_ENUM, "", "cosim", NONE, "reduced|cosim|dem",
      "model `burrow run` uses: cosim = the 3D co-simulation; reduced = thrust model + kinematics; "
      "dem = the 3D co-simulation in a LIGGGHTS bed (docs/dem-cosim.md)"),
    K(sim, duration_s, BW_KEY_REAL, "s", "60", POS, NULL, "simulated time of a run"),
    K(sim, dt_s, BW_KEY_REAL, "s", "5e-4", POS, NULL,
      "fixed time step of the 3D simulation (convergence study: docs/cosim.md)"),
    K(sim, cycles, BW_KEY_INT, "", "200", R(1.0, 1e8, 0, 0), NULL,
      "actuator cycles the thrust model runs (burrow thrust, sweeps)"),
    K(sim, skip_cycles, BW_KEY_INT, "", "50", NONNEG, NULL,
      "first cycles left out of mean velocities (the undamped model's transient)"),
    K(sim, sample_hz, BW_KEY_REAL, "Hz", "1000", POS, NULL, "output sample rate"),
    K(sim, threads, BW_KEY_INT, "", "0", R(0.0, 1024.0, 0, 0), NULL,
      "worker threads of sweeps (0 = all cores); results do not depend on it"),

    K(robot, radius_m, BW_KEY_REAL, "m", "0.016", POS, NULL,
      "shell radius (the paper does not give it; 32 mm diameter assumed)"),
    K(robot, length_m, BW_KEY_REAL, "m", "0.2", POS, NULL, "shell length including the tip"),
    K(robot, constraint_length_m, BW_KEY_REAL, "m", "0.2", POS, NULL,
      "L, distance between the two no-slip constraints of the bicycle model (Table II)"),
    K(robot, shell_mass_kg, BW_KEY_REAL, "kg", "0.164", POS, NULL,
      "mass of the shell with the steering tip (unset: Table II's value under robot.masses)"),
    K(robot, inner_mass_kg, BW_KEY_REAL, "kg", "0.3", POS, NULL,
      "mass of the inner thrusting body (unset: Table II's value under robot.masses)"),
    K(robot, masses, BW_KEY_ENUM, "", "text", NONE, "text|table",
      "which body gets which Table II mass: text = its symbols and text (m1 = 0.164 kg is the "
      "shell); table = its descriptions (m1 \"inner body mass\", m2 = 0.3 kg \"outer body mass\": "
      "shell 0.3 kg)"),
    K(robot, inner_friction, BW_KEY_REAL, "", "0.05", NONNEG, NULL,
      "mu1, friction of the inner mass on the shell (Table II: 0.05); the paper's simulations "
      "neglect it (Sec. III-D: \"the friction f2 can be neglected\"): 0 for them"),
    K(robot, spring_n_m, BW_KEY_REAL, "N/m", "244", POS, NULL, "k1, spring between shell and inner mass"),
    K(robot, impact_spring_n_m, BW_KEY_REAL, "N/m", "2500", NONNEG, NULL,
      "k2, stiff impact spring engaged at the stop"),
    K(robot, impact_gap_m, BW_KEY_REAL, "m", "0", NONNEG, NULL, "x_c, free travel before the stop engages"),
    K(robot, stop_side, BW_KEY_ENUM, "", "inequality", NONE,
      "inequality|heaviside|rear=inequality|front=heaviside",
      "reading of Sec. III-B's \"The hybrid spring condition is s2 - s1 < 0, denoted J(s2 - s1), a "
      "Heaviside step function\": inequality = the stop engages while s1 - s2 > x_c (alias rear); "
      "heaviside = while s2 - s1 > x_c (alias front)"),
    K(robot, depth_m, BW_KEY_REAL, "m", "0.045", POS, NULL, "depth of the robot's axis below the free surface"),
    K(robot, start_position_m, BW_KEY_VEC3, "m", "0, 0, -0.045", NONE, NULL,
      "start of the shell's rear-face centre, world (unset: (0, 0, surface - depth); with the "
      "container on, x at its rear wall + 10 mm so the robot has room ahead)"),
    K(robot, start_rpy_deg, BW_KEY_VEC3, "deg", "0, 0, 0", NONE, NULL,
      "start roll, pitch and yaw of the robot: R = Rz(yaw) Ry(pitch) Rx(roll), pitch > 0 nose "
      "down (as --rpy-deg and obstacle.NAME.rpy_deg)"),
    K(robot, bevel_deg, BW_KEY_REAL, "deg", "30", R(0.0, 90.0, 1, 0), NULL,
      "angle between the bevel face and the axis (90 = flat front, no bevel)"),
    K(robot, tip_collar_m, BW_KEY_REAL, "m", "0.01", POS, NULL,
      "cylindrical length of the rotating tip behind the bevel"),
    K(robot, fin_length_m, BW_KEY_REAL, "m", "0", NONNEG, NULL,
      "extended contact area (the paper's fig. 8): plate continuing the bevel face (0 = none)"),
    K(robot, fin_width_m, BW_KEY_REAL, "m", "0", NONNEG, NULL, "width of the fin (0 = the shell diameter)"),
    K(robot, fin_thickness_m, BW_KEY_REAL, "m", "0.002", POS, NULL, "thickness of the fin"),
    K(robot, mesh_edge_m, BW_KEY_REAL, "m", "0.002", POS, NULL,
      "target edge length of the parametric robot's surface mesh"),
    K(robot, mesh, BW_KEY_STRING, "", "", NONE, NULL,
      "STL/OBJ file of the shell surface (replaces the parametric shell; relative to the scenario file)"),
    K(robot, tip_mesh, BW_KEY_STRING, "", "", NONE, NULL,
      "STL/OBJ file of the rotating tip (with robot.mesh)"),
    K(robot, mesh_scale, BW_KEY_REAL, "m/unit", "1", POS, NULL,
      "metres per unit of the mesh files (0.001 for files in mm)"),

    K(actuator, freq_hz, BW_KEY_REAL, "Hz", "10", POS, NULL, "square-wave frequency f of eta(t)"),
    K(actuator, fmax_n, BW_KEY_REAL, "N", "2", NONNEG, NULL, "F_max of eq. (7)"),
    K(actuator, duty, BW_KEY_REAL, "", "0.5", R(0.0, 1.0, 1, 1), NULL, "on fraction of the square wave (on at t = 0)"),
    K(actuator, solenoid_coeff_n_m, BW_KEY_REAL, "N/m", "200", NONNEG, NULL,
      "alpha_s of eq. (7): F = eta (F_max - alpha_s x)"),
    K(actuator, volts, BW_KEY_REAL, "V", "0", NONNEG, NULL,
      "solenoid supply voltage; > 0 sets F_max = volts x newtons_per_volt, or through volts_table (0 = use fmax_n)"),
    K(actuator, newtons_per_volt, BW_KEY_REAL, "N/V", "0.2", NONNEG, NULL,
      "F_max per volt (the paper gives no map; 0.2 makes its 10 V the 2 N of fig. 5)"),
    K(actuator, volts_table, BW_KEY_STRING, "V:N", "", NONE, NULL,
      "measured F_max per voltage \"V:N, V:N, ...\" (2 to 16 points, volts increasing), "
      "interpolated linearly and held outside; replaces newtons_per_volt when set"),
    K(actuator, tip_rate_deg_s, BW_KEY_REAL, "deg/s", "360", POS, NULL,
      "rate limit of the tip motor's roll (the paper does not give its motor's speed)"),
    K(actuator, tip_torque_nm, BW_KEY_REAL, "N m", "0.2", POS, NULL,
      "torque limit (stall torque) of the tip motor against the medium's roll torque on the tip "
      "(the paper gives no motor; below about 0.055 N m the tip of the paper's scenarios stalls "
      "under rft, which psi_deg shows)"),
    K(actuator, saturate, BW_KEY_BOOL, "", "true", NONE, NULL,
      "limit the solenoid force to [0, F_max] (false: the paper's unbounded linear law)"),
    K(actuator, eq7_sign, BW_KEY_ENUM, "", "as_printed", NONE, "as_printed|softening",
      "sign in eq. (7) F = eta (F_max - alpha (s1 - s2)): as_printed (stiffness k1 + alpha_s); "
      "softening = F_max + alpha_s (s1 - s2), the force growing as the gap closes (k1 - alpha_s; "
      "needs alpha_s < k1)"),

    K(medium, law, BW_KEY_ENUM, "", "paper", NONE, "paper|rft",
      "stress law: paper = gamma rho g d with Coulomb friction; rft = resistive force theory"),
    K(medium, density_kg_m3, BW_KEY_REAL, "kg/m^3", "1510", POS, NULL, "rho, bulk density of the medium"),
    K(medium, gamma, BW_KEY_REAL, "", "0.5", POS, NULL, "gamma of sigma(d) = gamma rho g d"),
    K(medium, friction, BW_KEY_REAL, "", "0.2", NONNEG, NULL, "mu2, friction of the shell on the medium"),
    K(medium, surface_z_m, BW_KEY_REAL, "m", "0", NONE, NULL, "height of the flat free surface (z up)"),
    K(medium, rft_zeta, BW_KEY_REAL, "", "", POS, NULL,
      "RFT medium scale zeta (unset: 0.108, calibrated so the axial RFT drag of a 32 mm x 0.2 m "
      "cylinder equals the paper's friction drag; see docs/medium.md)"),
    K(medium, rft_weights, BW_KEY_ENUM, "", "superpose", NONE, "superpose|fitted",
      "3D RFT: plain superposition of velocity parts, or Treers et al.'s fitted weights"),
    K(medium, rft_coefficients, BW_KEY_STRING, "", "li2013", NONE, NULL,
      "RFT alpha_x, alpha_z: li2013 (Li, Zhang & Goldman 2013's generic fit) or a plate table "
      "file (CSV as burrow's RFT coefficient tables; Li's Fourier form fitted to its rows; "
      "docs/medium.md)"),
    K(medium, rft_alpha_y, BW_KEY_REAL, "N/cm^3", "0.136", NONNEG, NULL,
      "3D RFT tangential coefficient alpha_y (0.136 = alpha_x(0,0) of Li's fit; Treers' code: 0.2035)"),
    K(medium, rft_overburden, BW_KEY_REAL, "N/cm^3", "0", NONNEG, NULL,
      "RFT: normal stress per unit depth on the faces the motion does not lead, "
      "zeta (A0 + A1 n_z)(1 + n.v) d, with Coulomb friction (medium.friction); A0 here, 0 = none "
      "(plain RFT); docs/medium.md"),
    K(medium, rft_overburden_nz, BW_KEY_REAL, "N/cm^3", "0", NONE, NULL,
      "RFT overburden's slope A1 in the normal's vertical part n_z (within +-rft_overburden)"),
    K(medium, rft_smooth_deg, BW_KEY_REAL, "deg", "0", R(0.0, 0.5 / BW_DEG, 0, 0), NULL,
      "RFT leading-facet switch ramped over this angle (0 = the published sharp rule)"),
    K(medium, disturbed_factor, BW_KEY_REAL, "", "1", NONNEG, NULL,
      "stress scale inside soil the robot has disturbed (1 = no effect)"),
    K(medium, layers, BW_KEY_STRING, "depth_m:rho:gamma:mu:zeta", "", NONE, NULL,
      "layers below the top one: \"top_depth:density:gamma:friction:zeta, ...\""),
    K(medium, gravity_m_s2, BW_KEY_REAL, "m/s^2", "9.81", POS, NULL, "gravitational acceleration g"),

    K(steering, phi0_deg, BW_KEY_REAL, "deg", "22", R(0.0, 90.0, 0, 1), NULL,
      "phi0, steering angle of the kinematic models; R = L / tan(phi0)"),
    K(steering, roll_deg, BW_KEY_REAL, "deg", "0", NONE, NULL,
      "constant tip roll angle psi: the bevel turns the robot toward cos(psi) e2 + sin(psi) e3 "
      "(0: body +y, 90: up for a level robot, 180: -y, -90: down); see docs/cosim.md"),
    K(steering, schedule, BW_KEY_STRING, "s:deg", "", NONE, NULL,
      "roll schedule \"t:psi, t:psi, ...\" (psi held until the next time; overrides roll_deg)"),
    K(steering, spin_deg_s, BW_KEY_REAL, "deg/s", "0", NONE, NULL,
      "constant spin rate of the tip (0 = no spin)"),
    K(steering, spin_period_s, BW_KEY_REAL, "s", "0", NONNEG, NULL,
      "duty-cycled spinning: period (0 = off)"),
    K(steering, spin_period_m, BW_KEY_REAL, "m", "0", NONNEG, NULL,
      "duty-cycled spinning by distance: period in metres slid forward (0 = off; excludes "
      "spin_period_s); the tip turns only while the robot slides forward"),
    K(steering, spin_duty, BW_KEY_REAL, "", "0", R(0.0, 1.0, 0, 0), NULL,
      "duty-cycled spinning: fraction of each period (time or distance) spent spinning"),

    K(reduced, speed_m_s, BW_KEY_REAL, "m/s", "", NONE, NULL,
      "forward speed of the kinematic models (unset: the thrust model's mean velocity); "
      "kinematics = table or pose: the speed at the start pose with the tip at psi = 0, "
      "scaled by the rows' speeds relative to it"),
    K(reduced, kinematics, BW_KEY_ENUM, "", "needle", NONE, "needle|bicycle|table|pose",
      "kinematic model: needle = 3D on SE(3) (Webster et al.), bicycle = 2D eq. (3), binary +-phi0; "
      "table = the needle model moved by the co-simulation's quasi-static steering balance "
      "(sideslip and turn rates per metre slid) and the thrust model's speed, tabulated over psi "
      "at the start pose (rft only; docs/reduced-models.md); pose = the same balance and speed "
      "at the pose the path is at (roll, pitch, depth), solved on a grid as the path reaches it "
      "and interpolated (rft only)"),
    K(reduced, table_step_deg, BW_KEY_REAL, "deg", "15", R(1.0, 180.0, 0, 0), NULL,
      "kinematics = table: psi step of the turn table (rows at 0, step, ... below 360 deg, "
      "linear between them)"),
    K(reduced, pose_pitch_step_deg, BW_KEY_REAL, "deg", "2.5", R(0.5, 30.0, 0, 0), NULL,
      "kinematics = pose: pitch step of the pose table (nodes at the start's pitch +- steps, "
      "up to 60 deg)"),
    K(reduced, pose_depth_step_m, BW_KEY_REAL, "m", "0.005", R(0.001, 0.1, 0, 0), NULL,
      "kinematics = pose: depth step of the pose table (nodes at the start's depth of the axis "
      "centre +- steps, from the free surface down)"),
    K(reduced, pose_strokes, BW_KEY_ENUM, "", "resolved", NONE, "resolved|mean",
      "kinematics = pose: resolved = the thrust model stroke by stroke over the whole run, its "
      "bounds, the balances for forward and backward sliding and the tip's resistance read at "
      "the pose and the tip's roll at each step, the tip lagging as the motor does; mean = each "
      "cell's mean speed of steady strokes with the tip held at its roll, the first stroke from "
      "rest resolved (docs/reduced-models.md)"),
    K(reduced, pose_table_file, BW_KEY_STRING, "", "", NONE, NULL,
      "kinematics = pose: a cache of the pose table's cells (relative to the working folder): "
      "read when it holds this scenario's (its keys but [scenario], [output], [target], "
      "steering.schedule and roll_deg, and one cell solved again to match), written back "
      "with the cells solved by burrow plan, run --target and run --model reduced (not by "
      "sweeps; \"\" = none)"),
    K(reduced, table_scale, BW_KEY_REAL, "", "1", NONNEG, NULL,
      "kinematics = table: lambda, multiplies the table's sideslip and turn rates together "
      "(burrow compare --fit fits it)"),
    K(reduced, drag_fwd_n, BW_KEY_REAL, "N", "", NONNEG, NULL,
      "f_fwd, medium resistance to forward shell motion (unset: from the medium law at robot.depth_m)"),
    K(reduced, drag_back_n, BW_KEY_REAL, "N", "", NONNEG, NULL,
      "f_back, medium resistance to backward shell motion (unset: from the medium law)"),
    K(reduced, table_i, BW_KEY_ENUM, "", "consistent", NONE, "consistent|as_printed",
      "Table I of the thrust model: consistent = a contact whose velocity reaches zero sticks if "
      "it can; as_printed = its Slip-Slip row as printed (shell at rest -> Slip-Stick, relative "
      "rest -> Stick-Slip; the other contact is arrested; a run stops where arrests accumulate)"),

    K(output, plots, BW_KEY_BOOL, "", "true", NONE, NULL, "write PNG plots"),

    K(container, enabled, BW_KEY_BOOL, "", "false", NONE, NULL,
      "the container's walls (open top at the surface, centred on x = y = 0) in the 3D simulation"),
    K(container, size_m, BW_KEY_VEC3, "m", "0.5, 0.3, 0.8", POS, NULL,
      "inner size x, y, z of the container (the paper's 0.5 x 0.3 x 0.8 m box; it names no axes: "
      "this order is assumed)"),
    K(container, friction, BW_KEY_REAL, "", "0.5", NONNEG, NULL, "friction coefficient of the walls"),
    K(target, position_m, BW_KEY_VEC3, "m", "0, 0, 0", NONE, NULL,
      "burrow plan / run --target: the point the nose is steered to (world; --target X,Y,Z "
      "overrides it; one of the two must be given)"),
    K(target, tol_m, BW_KEY_REAL, "m", "0.005", POS, NULL,
      "the target counts as reached when the nose is within this distance"),
    K(target, margin_m, BW_KEY_REAL, "m", "0.005", NONNEG, NULL,
      "clearance the planned robot (its axis inflated by robot.radius_m) keeps from obstacles "
      "and the container's walls"),
    K(target, max_length_m, BW_KEY_REAL, "m", "1", POS, NULL,
      "the longest plan, in distance slid forward"),
    K(target, max_pitch_deg, BW_KEY_REAL, "deg", "30", R(1.0, 89.0, 0, 0), NULL,
      "the plans keep the robot's pitch within this (a start pitched further keeps its own): "
      "with reduced.kinematics = pose every pose a search reaches costs cells of the pose table"),
    K(target, replan_m, BW_KEY_REAL, "m", "0.01", POS, NULL,
      "burrow run --target: the closed loop measures the pose and replans every this much slid"),
    K(target, keep_m, BW_KEY_REAL, "m", "0.005", NONNEG, NULL,
      "burrow run --target: the hysteresis: a replan keeps the held roll being executed while a "
      "plan that starts with it brings the nose within 0.6 target.tol_m and is at most this much "
      "longer than the best plan (0: off, every replan commands the best plan)"),
    /* the co-simulation (cosim/cosim.c; defaults from the convergence study
     * in docs/cosim.md) */
    K(cosim, mesh_edge_m, BW_KEY_REAL, "m", "0.008", POS, NULL,
      "target edge of the robot mesh the medium sees in the 3D run (at most robot.radius_m)"),
    K(cosim, disturbed_res_m, BW_KEY_REAL, "m", "0.002", POS, NULL,
      "voxel edge of the disturbed-soil map (disturbed.bt)"),
    K(cosim, medium_every, BW_KEY_INT, "", "40", R(1.0, 1e6, 0, 0), NULL,
      "time steps between evaluations of the medium (axial bounds, drive wrench) at the current pose"),
    K(cosim, medium_every_deg, BW_KEY_REAL, "deg", "2", POS, NULL,
      "the medium is also evaluated whenever the tip's roll moved this much since the last "
      "evaluation (a spinning tip)"),
    K(cosim, bounds_every, BW_KEY_INT, "", "400", R(1.0, 1e6, 0, 0), NULL,
      "time steps between refreshes of the shell's lateral and angular stick bounds (rft)"),
    K(cosim, hold_n, BW_KEY_REAL, "N", "100", NONNEG, NULL,
      "paper law: bound of the lateral stick rows (the law has no lateral bearing capacity)"),
    K(cosim, hold_nm, BW_KEY_REAL, "N m", "10", NONNEG, NULL,
      "paper law: bound of the angular stick rows"),
    K(cosim, check_1d, BW_KEY_BOOL, "", "false", NONE, NULL,
      "1-D check mode: the robot rides a rail along its axis against the reduced model's drag"),
    K(cosim, snapshot_every, BW_KEY_INT, "", "10", R(0.0, 1e9, 0, 0), NULL,
      "samples between robot-surface snapshots (robot.pvd; 0 = none)"),
    K(cosim, snapshot_max, BW_KEY_INT, "", "200", R(0.0, 1e9, 0, 0), NULL,
      "the most robot-surface snapshots a run writes (0 = no limit): a longer run spaces them "
      "by a multiple of snapshot_every (200 snapshots of the default robot are ~16 MB)"),
    K(cosim, weight, BW_KEY_ENUM, "", "balance", NONE, "held|bearing|balance",
      "how the weight is carried while sliding under rft: held = heave and pitch held (planar "
      "steering), bearing = the bed carries it statically, balance = it enters the steering "
      "balance (docs/cosim.md)"),
    K(cosim, axial_resistance, BW_KEY_ENUM, "", "axial", NONE, "axial|twist",
      "the axial row's resistance while sliding under rft: the pure-axial one, or the law's at "
      "the solved steering twist"),
    /* the DEM reference bed (burrow dem, docs/dem.md): defaults are a 5 mm
     * glass-bead bed known to settle and drag well on a 2-core machine */
    K(dem, radius_m, BW_KEY_VEC3, "m", "0.00225, 0.0025, 0.00275", POS, NULL,
      "bead radii of the three size classes"),
    K(dem, mass_fraction, BW_KEY_VEC3, "", "0.24, 0.33, 0.43", NONNEG, NULL,
      "mass fractions of the three size classes (normalised to sum 1)"),
    K(dem, bead_density_kg_m3, BW_KEY_REAL, "kg/m^3", "2500", POS, NULL, "solid density of the beads (glass)"),
    K(dem, youngs_pa, BW_KEY_REAL, "Pa", "5e6", POS, NULL,
      "Young's modulus of beads and body (Hertz contact; softened for the time step)"),
    K(dem, poisson, BW_KEY_REAL, "", "0.3", R(0.0, 0.5, 0, 1), NULL, "Poisson's ratio of beads and body"),
    K(dem, restitution, BW_KEY_REAL, "", "0.5", R(0.0, 1.0, 1, 0), NULL, "coefficient of restitution"),
    K(dem, friction, BW_KEY_REAL, "", "0.5", NONNEG, NULL, "bead-bead (and box wall) sliding friction"),
    K(dem, rolling_friction, BW_KEY_REAL, "", "0.1", NONNEG, NULL,
      "bead-bead rolling friction (constant directional torque model)"),
    K(dem, body_friction, BW_KEY_REAL, "", "0.2", NONNEG, NULL, "bead-body sliding friction"),
    K(dem, body_rolling_friction, BW_KEY_REAL, "", "0.05", NONNEG, NULL, "bead-body rolling friction"),
    K(dem, dt_s, BW_KEY_REAL, "s", "5e-5", POS, NULL, "DEM time step (about 18 % of the Rayleigh time)"),
    K(dem, settle_s, BW_KEY_REAL, "s", "0.15", POS, NULL,
      "settling time after each of the two pours (below and around the body)"),
    K(dem, insert_fraction, BW_KEY_REAL, "", "0.3", R(0.0, 0.45, 1, 0), NULL,
      "solid fraction at which the beads are inserted before they fall"),
    K(dem, packing, BW_KEY_REAL, "", "0.59", R(0.0, 0.74, 1, 0), NULL,
      "expected settled solid fraction: sizes the poured mass so the bed reaches the surface"),
    K(dem, wall_clearance_m, BW_KEY_REAL, "m", "0.07", POS, NULL,
      "least distance of the box walls and floor from the body over its whole travel"),
    K(dem, travel_m, BW_KEY_REAL, "m", "0.03", POS, NULL, "distance the body is driven; --model dem: how far the bed reaches ahead of the robot's start"),
    K(dem, steady_from_m, BW_KEY_REAL, "m", "0.02", NONNEG, NULL,
      "the steady window (means and deviations) runs from this travel to the end"),
    K(dem, sample_m, BW_KEY_REAL, "m", "0.0005", POS, NULL,
      "travel per output sample (the force is averaged over every step of it)"),
    K(dem, snapshots, BW_KEY_INT, "", "8", R(0.0, 1000.0, 0, 0), NULL,
      "VTK snapshots of the per-facet stress over the drag (0 = none)"),
    K(dem, seed, BW_KEY_INT, "", "15485863", R(10001.0, 2147483647.0, 0, 0), NULL,
      "random seed of the pour (LIGGGHTS wants a prime > 10000)"),
    K(dem, couple_steps, BW_KEY_INT, "", "1", R(1.0, 1000.0, 0, 0), NULL,
      "--model dem: DEM steps per coupling step (the engine step is couple_steps x dt_s)"),
    K(dem, max_beads, BW_KEY_REAL, "", "2e5", POS, NULL,
      "--model dem: a bed needing more beads is refused with its estimate"),
    K(dem, max_wall_s, BW_KEY_REAL, "s", "0", NONNEG, NULL,
      "--model dem: a run estimated to take longer (wall time) is refused with the estimate; 0 = "
      "no limit"),
};

#define OFIELD(field) offsetof(bw_obstacle_spec, field), sizeof(((bw_obstacle_spec *)0)->field)
#define OK_(field, type, unit, def, range, choices, doc) \
  {"obstacle.NAME", #field, type, unit, def, range, choices, doc, OFIELD(field)}

/* [obstacle.NAME]: any number of sections (up to BW_MAX_OBSTACLES), one each */
static const bw_key obstacle_keys[] = {
    OK_(type, BW_KEY_ENUM, "", "box", NONE, "box|sphere|hull", "shape of the static obstacle"),
    OK_(center_m, BW_KEY_VEC3, "m", "0.1, 0, -0.045", NONE, NULL, "centre (hull: origin of its points), world"),
    OK_(rpy_deg, BW_KEY_VEC3, "deg", "0, 0, 0", NONE, NULL, "orientation roll, pitch, yaw"),
    OK_(size_m, BW_KEY_VEC3, "m", "0.05, 0.05, 0.05", POS, NULL, "box: full side lengths"),
    OK_(radius_m, BW_KEY_REAL, "m", "0.025", POS, NULL, "sphere: radius"),
    OK_(points_m, BW_KEY_STRING, "m", "", NONE, NULL, "hull: \"x,y,z; x,y,z; ...\" (at least 4 points)"),
    OK_(friction, BW_KEY_REAL, "", "0.5", NONNEG, NULL, "contact friction coefficient"),
};

const bw_key *bw_obstacle_keys(int *n) {
  *n = (int)(sizeof obstacle_keys / sizeof obstacle_keys[0]);
  return obstacle_keys;
}

_Static_assert(sizeof obstacle_keys / sizeof obstacle_keys[0] <= sizeof((bw_obstacle_spec *)0)->key_line / sizeof(int),
               "bw_obstacle_spec.key_line must hold every obstacle key");
_Static_assert(sizeof keys / sizeof keys[0] <= sizeof((bw_spec *)0)->set,
               "bw_spec.set and .origin must hold every key");

const bw_key *bw_keys(int *n) {
  *n = (int)(sizeof keys / sizeof keys[0]);
  return keys;
}
