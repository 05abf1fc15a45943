/* robot/include/geometry.h — the parametric robot: a cylindrical shell with a flat rear
 * end and a rotating bevel tip, meshed as closed, watertight triangle surfaces;
 * the analytic volume and area of that shape; mass properties from the mesh
 * (polyhedral integrals) and for the inner mass.
 *
 * Body frame (all vertices): origin on the axis at the rear face, +x along the
 * axis toward the tip (the robot axis e), the tip's sharp point at
 * (length_m, +radius_m, 0). At roll psi = 0 the bevel face looks toward -y and
 * forward (outward normal (sin a, -cos a, 0), a = bevel angle): the medium
 * pressing on the face pushes the tip toward +y, the sharp side, which is the
 * turn toward +y of the kinematic convention (kinematics.h). Rolling the tip by
 * psi about +x rotates the sharp point to (y, z) = R (cos psi, sin psi).
 *
 *   x = 0            x = shell_len     x = heel      x = length_m
 *   |---- shell -----|----- tip collar --|--- bevel ---> sharp point (+y)
 *
 * The bevel is a full-diameter cut: a plane at bevel angle a to the axis from the
 * heel (on -y) to the sharp point (on +y), so the face is an ellipse with
 * semi-axes R / sin a and R, and its axial extent is 2 R / tan a (derived). */
#ifndef BW_ROBOT_GEOMETRY_H
#define BW_ROBOT_GEOMETRY_H

#include "core.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  double radius_m;        /* R, outer radius of shell and tip, m (default 0.016: 32 mm) */
  double length_m;        /* total length, rear face to sharp point, m (default 0.2) */
  double bevel_angle_rad; /* angle between bevel face and axis, rad, in (0, pi/2]
                             (default 30 deg); pi/2 is a flat front */
  double tip_collar_m;    /* cylindrical length of the rotating tip before the
                             heel of the bevel, m, > 0 (default 0.01) */
  double mesh_edge_m;     /* target edge length, m (default 0.002: volume within
                             0.25 % and area within 0.1 % of the analytic shape) */
  /* the "extended contact area" (the paper's fig. 8): a flat plate continuing the
   * bevel face forward beyond the sharp point, rigid with the tip. Its front face
   * lies in the bevel plane; it spans fin_length_m along the face's slope from the
   * sharp point, fin_width_m across (centred, along z at psi = 0) and
   * fin_thickness_m behind the face. It is its own closed part
   * (BW_ROBOT_PART_FIN) that touches the tip only at the sharp point: no volume
   * is shared, so no facet of either part lies inside the other. length_m does
   * not include it. */
  double fin_length_m;    /* m, 0 = no fin (default 0) */
  double fin_width_m;     /* m, 0 = the shell diameter 2 R (default 0) */
  double fin_thickness_m; /* m, > 0 when the fin is on (default 0.002) */
} bw_robot_geometry_def;

/* the defaults above */
BW_API bw_robot_geometry_def bw_robot_geometry_default(void);

/* Check a def: every length > 0 and finite, the tip (collar + bevel) shorter than
 * the body, mesh_edge_m no larger than R (a coarser mesh is not this shape).
 * Returns BW_OK or BW_EINPUT with a message naming the field. */
BW_API bw_status bw_robot_geometry_check(const bw_robot_geometry_def *def, char *err, size_t errlen);

/* derived lengths of the shape, m */
typedef struct {
  double bevel_len_m; /* axial extent of the bevel, 2 R / tan a */
  double tip_len_m;   /* collar + bevel */
  double shell_len_m; /* length - tip_len: the fixed shell incl. its front face */
  double heel_x_m;    /* x where the bevel starts (on -y) */
} bw_robot_dims;

/* the derived lengths of a def (checked by the caller) */
BW_API bw_robot_dims bw_robot_geometry_dims(const bw_robot_geometry_def *def);

/* An indexed triangle mesh: one closed, watertight part. */
typedef struct {
  int nvert;
  double *vert; /* vertices, body frame, m            (nvert x 3) */
  int ntri;
  int *tri;     /* vertex indices, CCW seen from outside (ntri x 3) */
} bw_robot_surface;

/* the robot's two rigid parts */
typedef enum {
  BW_ROBOT_PART_SHELL = 0, /* fixed body: rear face, cylinder, front face at shell_len */
  BW_ROBOT_PART_TIP = 1,   /* rotating tip: rear face at shell_len, collar, bevel face */
  BW_ROBOT_PART_FIN = 2,   /* the tip's plate extension; empty (0 vertices) when off */
  BW_ROBOT_PART_COUNT
} bw_robot_part;

typedef struct {
  bw_robot_surface part[BW_ROBOT_PART_COUNT]; /* indexed by bw_robot_part */
} bw_robot_mesh;

/* Mesh the parts at def->mesh_edge_m: no edge much longer than the target
 * (the bevel face and rim use a finer spacing so their 3D edges stay near it),
 * every edge shared by exactly two triangles with opposite orientation.
 * mesh is overwritten; free with bw_robot_mesh_free. BW_EINPUT on a bad def,
 * BW_ENOMEM on allocation failure (mesh left empty). */
BW_API bw_status bw_robot_mesh_build(const bw_robot_geometry_def *def, bw_robot_mesh *mesh, char *err,
                                     size_t errlen);

/* what bw_robot_mesh_build makes, counted without building it (doubles, so
 * that a def whose mesh could never be built is counted too) */
typedef struct {
  double nvert[BW_ROBOT_PART_COUNT]; /* vertices per part */
  double ntri[BW_ROBOT_PART_COUNT];  /* triangles per part */
  double scratch_bytes;              /* working memory while building (the fin's lattice) */
} bw_robot_mesh_count;
/* the counts of bw_robot_mesh_build's parts for def; BW_EINPUT on a bad def */
BW_API bw_status bw_robot_mesh_size(const bw_robot_geometry_def *def, bw_robot_mesh_count *out,
                             char *err, size_t errlen);

/* free what bw_robot_mesh_build allocated and zero the struct (NULL is fine) */
BW_API void bw_robot_mesh_free(bw_robot_mesh *mesh);

/* analytic volume (m^3) and surface area (m^2) of one part of the exact shape
 * (either output may be NULL):
 *   shell: V = pi R^2 Ls,                       A = 2 pi R Ls + 2 pi R^2
 *   tip:   V = pi R^2 (c + Lb / 2),             A = pi R^2 + 2 pi R c + pi R Lb + pi R^2 / sin a
 *   fin:   V = l w t,                           A = 2 (l w + l t + w t)   (0 when off)
 * with Ls the shell length, c the collar, Lb = 2 R / tan a. */
BW_API void bw_robot_geometry_analytic(const bw_robot_geometry_def *def, bw_robot_part part,
                                       double *volume_m3, double *area_m2);

/* volume (m^3, by the divergence theorem, > 0 for outward normals) and area
 * (m^2) of a closed mesh; either output may be NULL */
BW_API void bw_robot_surface_measure(const bw_robot_surface *s, double *volume_m3, double *area_m2);

/* ---- mass properties ---- */

typedef struct {
  double mass_kg;
  double com_m[3];      /* centre of mass, body frame, m */
  double inertia[9];    /* inertia tensor about the centre of mass, body axes,
                           kg m^2, row-major (I_xx, -P_xy, ...) */
} bw_robot_mass;

/* how a part's mass is spread */
typedef enum {
  BW_ROBOT_MASS_SOLID = 0, /* uniform density over the enclosed volume */
  BW_ROBOT_MASS_SHELL      /* uniform surface density over the surface (thin wall) */
} bw_robot_mass_model;

/* Mass properties of a closed mesh of total mass mass_kg (> 0) under the given
 * model: SOLID by the polyhedral volume integrals (Mirtich 1996, in Eberly's
 * form), SHELL by exact integrals over each flat triangle. BW_EMESH if the
 * mesh encloses no positive volume (SOLID) or has no area (SHELL). */
BW_API bw_status bw_robot_surface_mass(const bw_robot_surface *s, double mass_kg,
                                       bw_robot_mass_model model, bw_robot_mass *out, char *err,
                                       size_t errlen);

/* Combine two rigid bodies (parallel-axis theorem); out may alias a or b. */
BW_API void bw_robot_mass_combine(const bw_robot_mass *a, const bw_robot_mass *b, bw_robot_mass *out);

/* Analytic solid cylinder of mass_kg, radius_m, length_m along +x, centred at
 * (centre_x_m, 0, 0): I_xx = m R^2 / 2, I_yy = I_zz = m (3 R^2 + L^2) / 12. */
BW_API void bw_robot_mass_cylinder(double mass_kg, double radius_m, double length_m,
                                   double centre_x_m, bw_robot_mass *out);

/* Mass properties of the robot's bodies: the shell body s1 (all parts, total
 * shell_mass_kg spread uniformly over them under model), the fixed shell part
 * and the rotating tip (tip + fin when present), each with its share of that
 * mass (by volume for SOLID, by area for SHELL). Any output may be NULL. The
 * inner mass is a separate body: use bw_robot_mass_cylinder with its own
 * dimensions. */
BW_API bw_status bw_robot_mass_properties(const bw_robot_mesh *mesh, double shell_mass_kg,
                                          bw_robot_mass_model model, bw_robot_mass *shell_body,
                                          bw_robot_mass *shell_part, bw_robot_mass *tip_part,
                                          char *err, size_t errlen);

#ifdef __cplusplus
}
#endif
#endif
