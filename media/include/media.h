/* media/media.h — the granular medium: stress laws (paper §III-C, granular RFT),
 * layers and free surface, the facet-integration kernel that turns a body's
 * surface mesh, pose and twist into a wrench plus stick/slip bounds, and the
 * disturbed-soil map. Knows nothing of ODE. SI units throughout; world z up,
 * depth d = surface_z_m - z. */
#ifndef BW_MEDIA_H
#define BW_MEDIA_H

#include <stddef.h>

#include "core.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- medium definition ---------------------------------------------------- */

/* the stress laws; adding one means one row here and one law_<name>.c file
 * (its bw_law table entry, see media_internal.h) */
#define BW_MEDIUM_LAWS(X)                                                     \
  X(BW_LAW_PAPER, paper, bw_law_paper) /* σ = γρg d, Coulomb friction */      \
  X(BW_LAW_RFT, rft, bw_law_rft)       /* Li, Zhang & Goldman 2013 + 3D */

typedef enum {
#define BW_LAW_ENUM(id, name, table) id,
  BW_MEDIUM_LAWS(BW_LAW_ENUM)
#undef BW_LAW_ENUM
  BW_LAW_COUNT
} bw_medium_law;

/* how RFT weighs the out-of-plane (v1) and in-plane (v23) parts of a facet's
 * unit velocity (Treers, Cao & Stuart, RA-L 2021) */
typedef enum {
  BW_RFT_SUPERPOSE = 0, /* f1(x) = f23(x) = x: plain superposition (default) */
  BW_RFT_FITTED = 1     /* Treers et al.'s fitted tanh / atanh weights */
} bw_rft_weights;

#define BW_MEDIUM_MAX_LAYERS 8

/* a layer below the top one: it starts at top_depth_m and reaches down to the
 * next layer's top (or forever). The top layer (surface down to the first
 * layer) uses the fields of bw_medium_def itself. Stress is the overburden
 * integral, continuous in depth: S(d) = ∫0^d k(z) dz with k = γρg (paper) or
 * ζ·1e6 N/m^3 (rft) of the layer at z; μ is the layer's own (a step). */
typedef struct {
  double top_depth_m;   /* depth of this layer's top, m (> previous top)  */
  double density_kg_m3; /* bulk density ρ, kg/m^3                          */
  double gamma;         /* paper's drag coefficient γ in σ = γρg d, 1      */
  double friction;      /* Coulomb coefficient μ, 1                        */
  double rft_zeta;      /* RFT medium scale ζ, 1                           */
} bw_medium_layer;

/* Axial resistance of a 32 mm x 0.2 m flat-ended cylinder under `rft` equals
 * the paper's friction drag μ2 γρg d (2πRL + 2πR²) (μ2 = 0.2, γ = 0.5,
 * ρ = 1510, g = 9.81) at every depth when
 *   ζ = μ2 γρg · 2πR(L + R) / (α_x(π/2, 0) · 1e6 N/m³ · πR²)
 * because only the front cap (a vertical plate moving horizontally: β = π/2,
 * γ = 0) leads, and both sides are linear in d. α_x(π/2, 0) = 0.370 N/cm³.
 * = 0.108096 (test_media_rft checks a meshed cylinder against the drag). */
#define BW_RFT_ZETA_PAPER                                                     \
  (0.2 * 0.5 * 1510.0 * 9.81 * 2.0 * (0.2 + 0.016) / (0.370e6 * 0.016))

/* α_y of the 3D extension: Li et al.'s α_x(β = 0, γ = 0) = C11 + C01 + C-11
 * = 0.136 N/cm^3 (Treers, Cao & Stuart's public code uses 0.2035) */
#define BW_RFT_ALPHA_Y_LI (-0.124 + 0.253 + 0.007)

/* The RFT coefficient functions as Li, Zhang & Goldman's (Science 2013)
 * first-order Fourier series, N/cm^3 at ζ = 1 (β the plate's attack angle, γ
 * the direction of motion in the vertical plane, γ > 0 downward):
 *   α_z = a00 + a10 cos 2β + b11 sin(2β+γ) + b01 sin γ + bm11 sin(-2β+γ)
 *   α_x = c11 cos(2β+γ) + c01 cos γ + cm11 cos(-2β+γ) + d10 sin 2β
 * Li's generic values (bw_rft_coeffs_li2013) are the default; a medium
 * measured by plates (a DEM bed: burrow dem-plates) gives its own through a
 * coefficient table (bw_rft_table, fitted by bw_rft_coeffs_fit). */
typedef struct {
  double a00, a10, b11, b01, bm11; /* α_z, N/cm^3 */
  double c11, c01, cm11, d10;      /* α_x, N/cm^3 */
} bw_rft_coeffs;

/* Li et al. 2013's generic coefficients (the C-11 term a cosine) */
BW_API bw_rft_coeffs bw_rft_coeffs_li2013(void);
/* α_z and α_x of a coefficient set, N/cm^3 at ζ = 1 */
BW_API double bw_rft_coeffs_alpha_z(const bw_rft_coeffs *c, double beta_rad, double gamma_rad);
BW_API double bw_rft_coeffs_alpha_x(const bw_rft_coeffs *c, double beta_rad, double gamma_rad);

/* a table of measured stresses per unit depth: n rows of a plate at attack
 * angle β and intrusion angle γ at depth d (the rows of one (β, γ) at two
 * depths check the law's linearity in depth) */
typedef struct {
  int n, cap;
  double *beta_rad, *gamma_rad, *depth_m;  /* (n) */
  double *alpha_x, *alpha_z;               /* mean stress / depth, N/cm^3 (n) */
  double *alpha_x_sd, *alpha_z_sd;         /* their spread (sd over beds or samples), N/cm^3;
                                              0 = not given (n) */
} bw_rft_table;

/* add a row (grows the table; BW_ENOMEM) */
BW_API bw_status bw_rft_table_add(bw_rft_table *t, double beta_rad, double gamma_rad, double depth_m,
                                  double alpha_x, double alpha_z, double alpha_x_sd, double alpha_z_sd,
                                  char *err, size_t errlen);
BW_API void bw_rft_table_free(bw_rft_table *t); /* NULL-safe; leaves it empty */

/* The table as CSV, atomically: a '#' comment header (what it is, and the
 * coefficients fitted to it), then the header row
 *   beta_deg,gamma_deg,depth_m,alpha_x_n_cm3,alpha_z_n_cm3,alpha_x_sd_n_cm3,alpha_z_sd_n_cm3
 * and one row per entry (17 significant digits: a read gives the same doubles). */
BW_API bw_status bw_rft_table_write(const char *path, const bw_rft_table *t, const char *what, char *err,
                                    size_t errlen);
/* read what bw_rft_table_write wrote (comments and blank lines skipped, the
 * header row required); BW_EIO unreadable, BW_EINPUT naming file:line and the
 * column for a bad row (angles within [-90, 90] deg, depth > 0, finite values,
 * sd >= 0) */
BW_API bw_status bw_rft_table_read(const char *path, bw_rft_table *t, char *err, size_t errlen);

/* The nine coefficients fitted to a table by linear least squares (GSL's
 * gsl_multifit_linear; α_x and α_z each in their own basis, every row weighing
 * the same: a row's sd is its spread over one plate's travel, which grows with
 * the stress, not the uncertainty of its mean, and weighting by 1/sd^2 let the
 * quiet rows near zero decide the fit). Edge-on rows (sin(β + γ) = 0: the
 * plate moves in its own plane, its force is its edges', which a face law does
 * not model; Li's form is not zero there) stay in the table and are not fitted.
 * rms_x, rms_z (may be NULL): the RMS residuals over the fitted rows, N/cm^3.
 * BW_EINPUT with fewer than 5 rows fitted or a basis the rows do not
 * determine (e.g. every row at one β). */
BW_API bw_status bw_rft_coeffs_fit(const bw_rft_table *t, bw_rft_coeffs *out, double *rms_x,
                                   double *rms_z, char *err, size_t errlen);

typedef struct {
  double gravity_m_s2;    /* g, m/s^2; default 9.81                               */
  double surface_z_m;     /* free surface: the plane z = surface_z_m; default 0   */
  bw_medium_law law;      /* default BW_LAW_PAPER                                 */
  double density_kg_m3;   /* ρ, kg/m^3; default 1510 (Table II)                   */
  double gamma;           /* γ, 1; default 0.5 (Table II)                         */
  double friction;        /* μ, 1; default 0.2 (Table II's μ2)                    */
  double rft_zeta;        /* ζ, 1; default BW_RFT_ZETA_PAPER                      */
  bw_rft_weights rft_weights;    /* default BW_RFT_SUPERPOSE                      */
  bw_rft_coeffs rft_coeffs; /* α_z, α_x; default bw_rft_coeffs_li2013()           */
  double rft_alpha_y;     /* tangential (out-of-plane) coefficient α_y, N/cm^3 at
                             ζ = 1; default BW_RFT_ALPHA_Y_LI                     */
  /* the overburden on the faces the motion does not lead (resistive-force
   * theory loads only leading faces): normal stress
   *   σ = ζ (A0 + A1 n_z) (1 + n·v̂) d,  n·v̂ in [-1, 0],
   * A0 = rft_overburden, A1 = rft_overburden_nz (N/cm^3 at ζ = 1, like α;
   * n_z the normal's vertical part), pressing along -n, with Coulomb friction
   * μ σ (medium.friction) against the face's slip; a leading face takes the
   * share (1 - its leading weight) of it at n·v̂ = 0. Default 0, 0: none */
  double rft_overburden;
  double rft_overburden_nz;
  double rft_smooth_rad;  /* leading-facet switch ramps over n·v̂ in [0, sin θ];
                             0 = the published sharp rule (default), rad         */
  double slip_eps_m_s;    /* paper law (and rft's overburden): friction ramps in linearly over this much
                             slip speed (0 at rest), m/s; default 1e-9            */
  double disturbed_factor; /* stress scale inside disturbed soil, 1; default 1
                              (no effect, no map queries)                         */
  int nlayer;             /* layers below the top one, 0..BW_MEDIUM_MAX_LAYERS   */
  bw_medium_layer layer[BW_MEDIUM_MAX_LAYERS];
} bw_medium_def;

/* the defaults listed above (paper Table II, flat surface at z = 0, no layers) */
BW_API bw_medium_def bw_medium_default(void);

/* validate a definition; BW_EINPUT with a message naming the field
 * ("medium.layer[1].top_depth_m = 0.01: must be > previous layer's 0.02") */
BW_API bw_status bw_medium_def_check(const bw_medium_def *def, char *err, size_t errlen);

/* name of a law ("paper", "rft"); NULL for an unknown value */
BW_API const char *bw_medium_law_name(bw_medium_law law);
/* parse a law name; BW_EINPUT if unknown */
BW_API bw_status bw_medium_law_parse(const char *name, bw_medium_law *out, char *err,
                                     size_t errlen);

struct bw_law;

/* the validated, immutable medium (a value: no allocation, shareable by threads) */
typedef struct {
  bw_medium_def def;
  const struct bw_law *law;
  /* stress scale S(d) = k0 d + Σ_j dk[j] max(d - top[j], 0), Pa: the overburden
   * integral of the per-layer gradient k (paper: γρg, rft: ζ·1e6 N/m^3) */
  double k0;
  double mu0;
  int nbound;
  double top[BW_MEDIUM_MAX_LAYERS];
  double dk[BW_MEDIUM_MAX_LAYERS];
  double dmu[BW_MEDIUM_MAX_LAYERS];
  double smooth_inv; /* 1 / sin(rft_smooth_rad), huge when 0 */
} bw_medium;

/* check def and build the medium; BW_EINPUT with a message on a bad field */
BW_API bw_status bw_medium_init(bw_medium *m, const bw_medium_def *def, char *err, size_t errlen);

/* stress scale S(d), Pa, at depth d_m (0 above the surface) */
BW_API double bw_medium_stress_scale(const bw_medium *m, double depth_m);

/* ---- poses and twists -------------------------------------------------------- */

typedef struct {
  double pos_m[3]; /* body origin in the world, m                     */
  double rot[9];   /* rotation body -> world, row-major 3x3            */
} bw_pose;

typedef struct {
  double v_m_s[3];     /* linear velocity of the reference point, world, m/s */
  double w_rad_s[3];   /* angular velocity, world, rad/s                     */
} bw_twist;

/* pose from a position (m) and a unit quaternion (w, x, y, z; normalised here;
 * BW_EINPUT if zero or not finite) */
BW_API bw_status bw_pose_from_quat(bw_pose *p, const double pos_m[3], const double q_wxyz[4],
                                   char *err, size_t errlen);
/* pose from a position (m) and roll, pitch, yaw (rad): R = Rz(yaw) Ry(pitch) Rx(roll) */
BW_API void bw_pose_from_rpy(bw_pose *p, const double pos_m[3], double roll_rad, double pitch_rad,
                             double yaw_rad);

/* ---- surface meshes ---------------------------------------------------------- */

#define BW_MESH_BLOCK 8 /* facet arrays are padded to a multiple of this */

/* a triangle surface mesh in the body frame, structure of arrays.
 * Facet arrays have nfacet_pad entries; the padding facets have zero area. */
typedef struct {
  int nvert;        /* number of vertices                                  */
  int nfacet;       /* number of triangles                                 */
  int nfacet_pad;   /* nfacet rounded up to BW_MESH_BLOCK                  */
  double *vert;     /* vertices, body frame, m              (nvert x 3)    */
  int *tri;         /* vertex indices, CCW seen from outside (nfacet x 3)  */
  double *cx, *cy, *cz; /* facet centroids, body frame, m   (nfacet_pad)   */
  double *nx, *ny, *nz; /* unit outward normals, body frame (nfacet_pad)   */
  double *area;     /* facet areas, m^2                     (nfacet_pad)   */
  /* vertex k of facet i minus its centroid, coordinate j, body frame, m:
   * voff[(3k + j) * nfacet_pad + i] (9 x nfacet_pad). Gives each facet's exact
   * depth range and the centre of pressure of a stress linear in depth. */
  double *voff;
  /* per-facet constants of the kernel's fast path (nfacet_pad each):
   * ext = max_k |δ_k| per coordinate (1 + 1e-9), the half-extents of a box
   * about the centroid holding the facet, m; and the vertex-offset second
   * moments M = Σ_k δ_k δ_kᵀ (symmetric: xx, yy, zz, xy, xz, yz), m^2, which
   * give the centre of pressure of a stress linear in depth */
  double *extx, *exty, *extz;
  double *sxx, *syy, *szz, *sxy, *sxz, *syz;
  /* the leading test's tolerance (nfacet_pad each): rft counts a facet as
   * leading only if n·v̂ > Σ_k |t_k·v̂| + BW_LEAD_TOL_MIN, the bound on the
   * error of n·v̂ from the rounding of the vertices: moving vertex k by δ
   * off the plane tilts n by δ ∇λ_k (λ_k its barycentric coordinate), so
   * t_k = √3 δ ∇λ_k with δ = vert_rel_eps · max |vertex coordinate| of the
   * facet (t_2 = -(t_0 + t_1) is not stored). A facet tangent to the motion
   * in exact arithmetic is never leading by accident of rounding, and the
   * tolerance is directional: along a long facet it is δ over its length
   * (docs/medium.md) */
  double *t0x, *t0y, *t0z, *t1x, *t1y, *t1z;
  double vert_rel_eps; /* relative precision of the vertices: 2^-52 for meshes
                          built in double, 2^-24 for imported (float) files */
  double area_m2;   /* total surface area, m^2                             */
  double volume_m3; /* enclosed (signed) volume, m^3; meaningful if closed */
  double centre_m[3]; /* centre of volume, body frame, m (closed meshes)   */
} bw_mesh;

/* build a mesh from vert (nvert x 3, m, body frame) and tri (ntri x 3 indices,
 * counter-clockwise seen from outside). Rejects with BW_EMESH: no triangles,
 * bad indices, non-finite vertices, zero-area facets. Does not require the mesh
 * to be closed (an open plate is a valid RFT body): see bw_mesh_check_closed.
 * out is zeroed first; free it with bw_mesh_free. */
BW_API bw_status bw_mesh_from_triangles(const double *vert, int nvert, const int *tri, int ntri,
                                        bw_mesh *out, char *err, size_t errlen);

/* the smallest leading tolerance (the exact-arithmetic threshold), 1 */
#define BW_LEAD_TOL_MIN 1e-9

/* rft: the tilt below which a facet's vertical plane blends from its
 * normal's into its velocity's (docs/medium.md, "Horizontal facets"), rad
 * (1 deg), and its sine */
#define BW_RFT_FLAT_RAD 0.017453292519943295
#define BW_RFT_FLAT_SIN 0.01745240643728351

/* set the vertices' relative precision (> 0) and recompute the leading
 * tolerance vectors t_k from it (bw_mesh_from_triangles sets 2^-52) */
BW_API void bw_mesh_set_precision(bw_mesh *m, double vert_rel_eps);

/* watertightness and orientation: every edge shared by exactly two facets that
 * traverse it in opposite directions, and a positive enclosed volume (outward
 * normals). BW_EMESH naming the first offending edge / facet otherwise. */
BW_API bw_status bw_mesh_check_closed(const bw_mesh *m, char *err, size_t errlen);

/* import an STL or OBJ file through Assimp (vertices welded by position),
 * scale_m_per_unit converts file units to metres (1 for files in metres), and
 * run bw_mesh_check_closed. BW_EIO if unreadable, BW_EMESH if bad. */
BW_API bw_status bw_mesh_load(const char *path, double scale_m_per_unit, bw_mesh *out, char *err,
                              size_t errlen);

/* release a mesh's arrays (NULL-safe); leaves it zeroed */
BW_API void bw_mesh_free(bw_mesh *m);

/* ---- disturbed soil (OctoMap shim, media/disturbed.cpp) ----------------------- */

typedef struct bw_disturbed bw_disturbed;

/* a body's shape for sweeping: a cylinder along the body's +x axis from
 * x = 0 to x = length_m (radius radius_m), or a convex mesh when mesh != NULL */
typedef struct {
  double radius_m;
  double length_m;
  const bw_mesh *mesh; /* convex closed mesh, or NULL for the cylinder */
} bw_disturbed_body;

/* create an empty map with voxels of resolution_m (default 0.002); BW_EINPUT
 * if resolution_m <= 0, BW_ENOMEM */
BW_API bw_status bw_disturbed_create(double resolution_m, bw_disturbed **out, char *err,
                                     size_t errlen);
/* free a map (NULL-safe) */
BW_API void bw_disturbed_free(bw_disturbed *map);
/* voxel edge, m */
BW_API double bw_disturbed_resolution(const bw_disturbed *map);

/* mark every voxel whose centre the body covers while moving from pose a to
 * pose b (poses interpolated so no body point moves more than half a voxel
 * between samples). nmarked (may be NULL) receives the new voxels. */
BW_API bw_status bw_disturbed_sweep(bw_disturbed *map, const bw_disturbed_body *body,
                                    const bw_pose *a, const bw_pose *b, long *nmarked,
                                    char *err, size_t errlen);

/* follow one body over a run: the first call marks the body at pose; later calls
 * sweep from the last marked pose, but only once some body point has moved by at
 * least one voxel (otherwise nothing happens, *nmarked = 0). */
BW_API bw_status bw_disturbed_track(bw_disturbed *map, const bw_disturbed_body *body,
                                    const bw_pose *pose, long *nmarked, char *err,
                                    size_t errlen);

/* how sweeps find the voxels to mark; both mark the same set (the voxels whose
 * centre the body covers at a sub-pose). COLUMNS (the default): per sub-pose,
 * the run of covered voxel centres along each column of the body's box is
 * found in closed form, and only its part the previous sub-pose did not cover
 * is visited: the cost grows with the box's cross-section and the voxels
 * added. SCAN: every voxel of the box is tested at every sub-pose (the
 * original method, kept as the reference for tests and benchmarks). */
typedef enum { BW_DISTURBED_COLUMNS = 0, BW_DISTURBED_SCAN = 1 } bw_disturbed_method;
BW_API void bw_disturbed_set_method(bw_disturbed *map, bw_disturbed_method method);

/* voxel sets compared: *only_a voxels are marked in a but not in b, *only_b
 * the other way round. BW_EINPUT if the resolutions differ. */
BW_API bw_status bw_disturbed_compare(const bw_disturbed *a, const bw_disturbed *b, long *only_a,
                                      long *only_b, char *err, size_t errlen);

/* 1 if the world point p_m (m) lies in a disturbed voxel, else 0 (cached: the map
 * is mutated, one map per thread) */
BW_API int bw_disturbed_query(bw_disturbed *map, const double p_m[3]);

/* disturbed volume, m^3: sum of getSize()^3 over occupied leaves */
BW_API double bw_disturbed_volume(const bw_disturbed *map);
/* the map's tree nodes (leaves and inner nodes; O(1)), 0 for NULL: what its
 * memory grows with, about BW_DISTURBED_NODE_BYTES each */
BW_API double bw_disturbed_nodes(const bw_disturbed *map);
#define BW_DISTURBED_NODE_BYTES 48.0

/* write the map as an OctoMap binary .bt file (atomic: temporary + rename) */
BW_API bw_status bw_disturbed_write(const bw_disturbed *map, const char *path, char *err,
                                    size_t errlen);
/* read a .bt file into a new map */
BW_API bw_status bw_disturbed_read(const char *path, bw_disturbed **out, char *err,
                                   size_t errlen);

/* ---- the kernel ----------------------------------------------------------------- */

struct bw_kernel_scratch;

/* scratch memory for one mesh, made once (not per call); one per thread */
typedef struct {
  int cap;              /* facets it can serve (nfacet_pad)      */
  struct bw_kernel_scratch *scratch; /* the kernel's chunk buffers (32 kB +
                                        20 bytes per facet) */
} bw_medium_work;

/* allocate scratch for mesh; BW_ENOMEM */
BW_API bw_status bw_medium_work_init(bw_medium_work *w, const bw_mesh *mesh, char *err,
                                     size_t errlen);
BW_API void bw_medium_work_free(bw_medium_work *w);

/* what bw_medium_eval should compute besides the wrench */
enum {
  BW_EVAL_AXIAL = 1 /* rft: the wrenches of unit motion along ±e too (in the same pass) */
};

typedef struct {
  double force_n[3];          /* total force on the body, world, N                 */
  double moment_nm[3];        /* total moment about ref_m, world, N m              */
  double pressure_force_n[3]; /* force without kinetic friction (paper: the
                                 pressure resultant; rft: equals force_n, the
                                 overburden's friction included), N              */
  double pressure_moment_nm[3]; /* its moment about ref_m, N m                     */
  double buried_area_m2;      /* surface area below the free surface, m^2          */
  double buried_volume_m3;    /* volume below the free surface (closed mesh), m^3  */
  double friction_bound_n;    /* Σ μ σ A over buried facets (paper; 0 for rft,
                                 whose overburden friction is kinetic only), N    */
  /* resistance to axial motion along e (the body's +x axis in the world):
   * paper: both equal friction_bound_n (the pressure resultant is reported
   * separately); rft (only with BW_EVAL_AXIAL, else 0): -F·e for unit velocity +e
   * and F·e for unit velocity -e, with ω = 0 — they differ for a bevel tip */
  double axial_fwd_n;
  double axial_back_n;
  double axial_fwd_force_n[3];  /* rft, BW_EVAL_AXIAL: full force for v = +e, N  */
  double axial_back_force_n[3]; /* rft, BW_EVAL_AXIAL: full force for v = -e, N  */
  double axial_fwd_moment_nm[3];  /* and the moments about ref_m, N m            */
  double axial_back_moment_nm[3];
  int nclipped;               /* facets integrated by exact clipping               */
} bw_medium_result;

/* The resistive wrench on a body (thread-safe: one work per thread; m and mesh
 * are read only): mesh (body frame) placed at pose, moving with
 * twist (v of the point ref_m and ω, world frame), moments about ref_m (world, m).
 * Buried facets are integrated exactly by clipping at the free surface and at
 * layer tops (a linear law over a planar polygon: stress at its centroid times
 * area). Paper law: pressure σ(d) on every buried facet plus kinetic friction
 * μσA opposing the facet's slip; at zero slip no friction is added (set-valued)
 * and friction_bound_n reports the bound. RFT: leading facets only, plus the
 * overburden on the others when def.rft_overburden > 0 (kinetic friction only).
 * work: from bw_medium_work_init for this mesh. disturbed may be NULL (ignored
 * when def.disturbed_factor == 1). facet_force_n may be NULL, else nfacet x 3
 * world forces, N. twist NULL means at rest. Deterministic summation order; no
 * allocation; no threads. BW_EINPUT if work is too small or ref/pose not finite. */
BW_API bw_status bw_medium_eval(const bw_medium *m, const bw_mesh *mesh, bw_medium_work *work,
                                const bw_pose *pose, const bw_twist *twist, const double ref_m[3],
                                bw_disturbed *disturbed, unsigned flags, double *facet_force_n,
                                bw_medium_result *out, char *err, size_t errlen);

/* most twists one bw_medium_eval_twists call takes */
#define BW_MEDIUM_MAX_TWISTS 16

/* The wrench of the same body at the same pose for ntwist twists (1 ..
 * BW_MEDIUM_MAX_TWISTS) in one pass over the mesh: out[t] is exactly (bit for
 * bit) what bw_medium_eval gives for twists[t] with flags 0 and no facet
 * forces. Done once: the disturbed-soil factors, the fast path's geometry
 * (depths, layers, stress, areas, centres of pressure) and which facets are
 * re-checked; without layers and disturbed soil also the re-checked facets'
 * surface clipping. With layers or disturbed soil the re-checked facets share
 * only the decision (fast rule or clipping): their geometry, and the polygon
 * clipping of the clipped ones, is redone per twist. The law runs per twist.
 * Cheaper than ntwist calls. twists NULL: ntwist times at rest. */
BW_API bw_status bw_medium_eval_twists(const bw_medium *m, const bw_mesh *mesh, bw_medium_work *work,
                                       const bw_pose *pose, int ntwist, const bw_twist *twists,
                                       const double ref_m[3], bw_disturbed *disturbed,
                                       bw_medium_result *out, char *err, size_t errlen);

/* Generic RFT coefficients of Li, Zhang & Goldman (Science 2013), N/cm^3 at
 * ζ = 1: β the plate's attack angle, γ the motion angle (γ > 0 downward), rad */
BW_API double bw_rft_alpha_z(double beta_rad, double gamma_rad);
BW_API double bw_rft_alpha_x(double beta_rad, double gamma_rad);

#ifdef __cplusplus
}
#endif
#endif
