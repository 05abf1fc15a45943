/* engine/engine.c — the ODE wrapper: worlds, bodies, joints, stick rows,
 * obstacles, contacts, stepping, divergence checks, save/restore.
 * The only file of burrow that includes <ode/ode.h>. */
#define _POSIX_C_SOURCE 200809L
#include "engine.h"

#include <math.h>
#include <ode/ode.h>
#include <pthread.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "engine_internal.h"

#define NAME_MAX_LEN 48
#define N_WALLS 5

/* ---- process and thread set-up ----
 * ODE's init is process-global; a mutex makes the reference count safe from
 * OpenMP workers. The same lock serialises QuickStep, whose constraint
 * shuffling uses ODE's process-global random generator. */
static pthread_mutex_t ode_lock = PTHREAD_MUTEX_INITIALIZER;
static int ode_refs;
static int ode_inits;             /* how many times ODE was opened (under the lock) */
static atomic_int ode_generation; /* ode_inits while ODE is open, 0 when closed */
static _Thread_local int thread_generation;

/* has this thread been prepared since ODE was last opened */
static int thread_ready(void) {
  int g = atomic_load(&ode_generation);
  return g != 0 && thread_generation == g;
}

/* ---- ODE's error, debug and message handlers ----
 * ODE has one handler of each kind for the whole process, and its error and
 * debug handlers must not return (dError/dDebug abort after them). They are
 * installed once (pthread_once) and dispatch per thread: inside a guarded
 * ODE call (guard_enter) the thread's guard records the message and
 * siglongjmps back to the guard's sigsetjmp; outside one they print ODE's
 * message and abort, as ODE itself would. Messages (warnings; the handler
 * returns) are counted on the world being stepped by this thread. */
typedef struct {
  sigjmp_buf jmp;
  bw_engine *world;  /* for messages; may be NULL */
  char msg[256];     /* the error or debug text */
} ode_guard;
static _Thread_local ode_guard *thread_guard;
static pthread_once_t handlers_once = PTHREAD_ONCE_INIT;

static void world_message(bw_engine *e, const char *text); /* below */

static void ode_fatal(const char *kind, int num, const char *fmt, va_list ap) {
  ode_guard *g = thread_guard;
  if (g) {
    int n = snprintf(g->msg, sizeof g->msg, "ODE %s %d: ", kind, num);
    if (n < 0) n = 0;
    if ((size_t)n < sizeof g->msg) vsnprintf(g->msg + n, sizeof g->msg - (size_t)n, fmt, ap);
    thread_guard = NULL;
    siglongjmp(g->jmp, 1);
  }
  fprintf(stderr, "ODE %s %d: ", kind, num);
  vfprintf(stderr, fmt, ap);
  fputc('\n', stderr);
  abort();
}
static void ode_error_handler(int num, const char *fmt, va_list ap) { ode_fatal("error", num, fmt, ap); }
static void ode_debug_handler(int num, const char *fmt, va_list ap) {
  ode_fatal("internal error", num, fmt, ap);
}
static void ode_message_handler(int num, const char *fmt, va_list ap) {
  char text[256];
  int n = snprintf(text, sizeof text, "ODE message %d: ", num);
  if (n < 0) n = 0;
  if ((size_t)n < sizeof text) vsnprintf(text + n, sizeof text - (size_t)n, fmt, ap);
  ode_guard *g = thread_guard;
  if (g && g->world)
    world_message(g->world, text);
  else
    fprintf(stderr, "%s\n", text);
}
static void install_handlers(void) {
  dSetErrorHandler(ode_error_handler);
  dSetDebugHandler(ode_debug_handler);
  dSetMessageHandler(ode_message_handler);
}

bw_status bw_engine_init(char *err, size_t errlen) {
  pthread_once(&handlers_once, install_handlers);
  pthread_mutex_lock(&ode_lock);
  int ok = 1;
  if (ode_refs == 0) {
    ok = dInitODE2(0);
    if (ok) atomic_store(&ode_generation, ++ode_inits);
  }
  if (ok) ++ode_refs;
  pthread_mutex_unlock(&ode_lock);
  if (!ok) return bw_errorf(BW_EINTERNAL, err, errlen, "ODE initialisation failed");
  return bw_engine_thread_init(err, errlen);
}

bw_status bw_engine_thread_init(char *err, size_t errlen) {
  if (thread_ready()) return BW_OK;
  int g = atomic_load(&ode_generation);
  if (g == 0)
    return bw_errorf(BW_EINPUT, err, errlen, "bw_engine_thread_init before bw_engine_init");
  if (!dAllocateODEDataForThread(dAllocateMaskAll))
    return bw_errorf(BW_ENOMEM, err, errlen, "ODE thread data could not be allocated");
  thread_generation = g;
  return BW_OK;
}

void bw_engine_shutdown(void) {
  pthread_mutex_lock(&ode_lock);
  if (ode_refs > 0 && --ode_refs == 0) {
    /* dCloseODE releases every thread's data: all threads must prepare again */
    atomic_store(&ode_generation, 0);
    dCloseODE();
  }
  pthread_mutex_unlock(&ode_lock);
}

/* ---- records ---- */
typedef struct {
  dBodyID id;
  char name[NAME_MAX_LEN];
  bw_engine_mass mass;
} body_rec;

typedef struct {
  dGeomID g;
  int body; /* -1 for an obstacle */
  bw_engine_shape_type type;
  double radius_m;  /* SPHERE, CAPSULE */
  dGeomID ends[2];  /* CAPSULE: its end-cap spheres (see collide_shape) */
  bw_hull hull;
} geom_rec;

typedef enum { J_SLIDER, J_HINGE, J_FIXED } joint_kind;
typedef struct {
  joint_kind kind;
  dJointID id;
  int b1, b2;
  int enabled;
  double motor_vel, motor_fmax;
  double motor_axis[3]; /* slider: the axis the last step's motor row was built on */
  dJointFeedback fb;
} joint_rec;

typedef struct {
  int body;
  dJointID lm, am;
  dJointFeedback fb_l, fb_a;
  int enabled;
  bw_engine_stick_bounds bd;
  double cf[3], ct[3]; /* constant asymmetric part, world */
} stick_rec;

typedef struct {
  geom_rec geom;
  char name[NAME_MAX_LEN];
  bw_engine_shape_def shape; /* points_m cleared; the hull keeps them */
  double mu;
} obstacle_rec;

typedef struct {
  bw_engine_contact c;
  dJointFeedback fb;
} contact_rec;

struct bw_engine {
  bw_engine_def def;
  dWorldID world;
  dJointGroupID contact_group;
  dThreadingImplementationID threading;
  double time_s;
  double nstep;
  unsigned long seed;
  double contact_erp, contact_cfm;

  body_rec **bodies;
  int nbodies, capbodies;
  geom_rec **geoms; /* body shapes, in creation order */
  int ngeoms, capgeoms;
  joint_rec **joints;
  int njoints, capjoints;
  stick_rec **sticks;
  int nsticks, capsticks;
  obstacle_rec **obstacles;
  int nobstacles, capobstacles;
  dGeomID walls[N_WALLS];

  contact_rec *contacts; /* max_contacts, allocated once */
  int ncontacts;
  long contacts_dropped; /* contacts past max_contacts since creation */
  dContactGeom *cbuf;    /* max_contacts_per_pair */

  /* failures and warnings (see bw_engine_failed) */
  int failed;            /* an ODE error or debug assertion ended a step */
  char failure[400];
  long nmessages;        /* ODE messages (warnings) during this world's calls */
  char first_message[256];
  long ndegenerate;      /* collider contacts dropped for a degenerate normal */
};

static void world_message(bw_engine *e, const char *text) {
  if (e->nmessages++ == 0) snprintf(e->first_message, sizeof e->first_message, "%s", text);
}

int bw_ode_guarded(bw_engine *e, void (*fn)(void *), void *arg, char *msg, size_t msglen) {
  ode_guard g;
  g.world = e;
  g.msg[0] = '\0';
  ode_guard *volatile prev = thread_guard;
  if (sigsetjmp(g.jmp, 0)) {
    thread_guard = prev;
    if (msg && msglen) snprintf(msg, msglen, "%s", g.msg);
    return 1;
  }
  thread_guard = &g;
  fn(arg);
  thread_guard = prev;
  return 0;
}

/* grow an array of record pointers (creation time only) */
static int grow(void ***arr, int *cap, int n) {
  if (n < *cap) return 1;
  int nc = *cap ? 2 * *cap : 8;
  void **p = realloc(*arr, sizeof(void *) * (size_t)nc);
  if (!p) return 0;
  *arr = p;
  *cap = nc;
  return 1;
}

static int finite3(const double *v) {
  return isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]);
}
static double norm3(const double *v) { return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

static void copy_name(char *dst, const char *src, const char *fallback, int index) {
  if (src && src[0])
    snprintf(dst, NAME_MAX_LEN, "%s", src);
  else
    snprintf(dst, NAME_MAX_LEN, "%s%d", fallback, index);
}

/* world = R * body, R from a unit quaternion (w,x,y,z) */
static void quat_rot(const double *q, const double *v, double *o) {
  dQuaternion qq = {q[0], q[1], q[2], q[3]};
  dMatrix3 R;
  dQtoR(qq, R);
  for (int i = 0; i < 3; ++i) o[i] = R[4 * i] * v[0] + R[4 * i + 1] * v[1] + R[4 * i + 2] * v[2];
}

/* ---- defaults ---- */
bw_engine_def bw_engine_default(void) {
  bw_engine_def d;
  memset(&d, 0, sizeof d);
  d.gravity_m_s2[2] = -9.81;
  d.dt_s = 1e-4;
  d.stepper = BW_ENGINE_WORLDSTEP;
  d.quickstep_iters = 0;
  d.quickstep_seed = 0;
  d.erp = 0.2;
  d.cfm = 1e-10;
  d.contact_stiffness_n_m = 1e6;
  d.contact_damping_n_s_m = 200;
  d.max_contacts_per_pair = 8;
  d.max_contacts = 256;
  d.max_speed_m_s = 50;
  d.max_omega_rad_s = 1e4;
  d.max_energy_gain_j = 10;
  d.max_penetration_m = 0.01;
  d.container.enabled = 0;
  d.container.size_m[0] = 0.5;
  d.container.size_m[1] = 0.3;
  d.container.size_m[2] = 0.8;
  d.container.mu = 0.5;
  return d;
}

bw_engine_body_def bw_engine_body_default(void) {
  bw_engine_body_def d;
  memset(&d, 0, sizeof d);
  bw_engine_mass_sphere(1.0, 1.0, &d.mass); /* 1 kg, I = 0.4 kg m^2 */
  d.quat[0] = 1;
  d.gravity = 1;
  return d;
}

bw_engine_shape_def bw_engine_shape_default(bw_engine_shape_type type) {
  bw_engine_shape_def s;
  memset(&s, 0, sizeof s);
  s.type = type;
  s.radius_m = 0.01;
  s.length_m = 0.1;
  s.sides_m[0] = s.sides_m[1] = s.sides_m[2] = 0.1;
  s.quat[0] = 1;
  return s;
}

bw_engine_obstacle_def bw_engine_obstacle_default(bw_engine_shape_type type) {
  bw_engine_obstacle_def d;
  memset(&d, 0, sizeof d);
  d.shape = bw_engine_shape_default(type);
  d.mu = 0.5;
  return d;
}

/* ---- mass properties ---- */
void bw_engine_mass_cylinder(double mass_kg, double radius_m, double length_m, int axis,
                             bw_engine_mass *out) {
  memset(out, 0, sizeof *out);
  out->mass_kg = mass_kg;
  double ia = 0.5 * mass_kg * radius_m * radius_m;
  double ip = mass_kg * (3 * radius_m * radius_m + length_m * length_m) / 12.0;
  for (int k = 0; k < 3; ++k) out->inertia[k] = (k == axis) ? ia : ip;
}

void bw_engine_mass_box(double mass_kg, const double s[3], bw_engine_mass *out) {
  memset(out, 0, sizeof *out);
  out->mass_kg = mass_kg;
  out->inertia[0] = mass_kg * (s[1] * s[1] + s[2] * s[2]) / 12.0;
  out->inertia[1] = mass_kg * (s[0] * s[0] + s[2] * s[2]) / 12.0;
  out->inertia[2] = mass_kg * (s[0] * s[0] + s[1] * s[1]) / 12.0;
}

void bw_engine_mass_sphere(double mass_kg, double radius_m, bw_engine_mass *out) {
  memset(out, 0, sizeof *out);
  out->mass_kg = mass_kg;
  out->inertia[0] = out->inertia[1] = out->inertia[2] = 0.4 * mass_kg * radius_m * radius_m;
}

/* ODE aborts on a mass it rejects: check positive definiteness first
 * (Sylvester's criterion on the leading minors) */
static int inertia_ok(const double *I) {
  double a = I[0], b = I[1], c = I[2], xy = I[3], xz = I[4], yz = I[5];
  double m1 = a, m2 = a * b - xy * xy;
  double m3 = a * (b * c - yz * yz) - xy * (xy * c - yz * xz) + xz * (xy * yz - b * xz);
  double s = fmax(a, fmax(b, c));
  for (int k = 0; k < 6; ++k)
    if (!isfinite(I[k])) return 0;
  return m1 > 1e-12 * s && m2 > 1e-12 * s * s && m3 > 1e-12 * s * s * s;
}

/* ---- world ---- */
static bw_status check_def(const bw_engine_def *d, char *err, size_t errlen) {
  if (!finite3(d->gravity_m_s2))
    return bw_errorf(BW_EINPUT, err, errlen, "engine gravity must be finite");
  if (!(d->dt_s > 0) || !isfinite(d->dt_s))
    return bw_errorf(BW_EINPUT, err, errlen, "engine dt = %g s: must be > 0", d->dt_s);
  if (d->stepper != BW_ENGINE_WORLDSTEP && d->stepper != BW_ENGINE_QUICKSTEP)
    return bw_errorf(BW_EINPUT, err, errlen, "engine stepper %d unknown", (int)d->stepper);
  if (d->stepper == BW_ENGINE_QUICKSTEP && d->quickstep_iters <= 0)
    return bw_errorf(BW_EINPUT, err, errlen,
                     "QuickStep needs an explicit iteration count > 0 (got %d) and seed",
                     d->quickstep_iters);
  if (!(d->erp >= 0 && d->erp <= 1))
    return bw_errorf(BW_EINPUT, err, errlen, "engine erp = %g: must be in [0, 1]", d->erp);
  if (!(d->cfm >= 0) || !isfinite(d->cfm))
    return bw_errorf(BW_EINPUT, err, errlen, "engine cfm = %g: must be >= 0", d->cfm);
  if (!(d->contact_stiffness_n_m > 0) || !(d->contact_damping_n_s_m >= 0) ||
      !isfinite(d->contact_stiffness_n_m) || !isfinite(d->contact_damping_n_s_m))
    return bw_errorf(BW_EINPUT, err, errlen,
                     "contact stiffness %g N/m must be > 0 and damping %g N s/m >= 0",
                     d->contact_stiffness_n_m, d->contact_damping_n_s_m);
  if (d->max_contacts_per_pair < 1 || d->max_contacts_per_pair > 64)
    return bw_errorf(BW_EINPUT, err, errlen, "max_contacts_per_pair = %d: must be 1..64",
                     d->max_contacts_per_pair);
  if (d->max_contacts < 1 || d->max_contacts > 1000000)
    return bw_errorf(BW_EINPUT, err, errlen, "max_contacts = %d: must be 1..1000000",
                     d->max_contacts);
  if (!(d->max_speed_m_s > 0) || !(d->max_omega_rad_s > 0) || !(d->max_energy_gain_j > 0) ||
      !(d->max_penetration_m > 0))
    return bw_errorf(BW_EINPUT, err, errlen, "engine divergence limits must be > 0");
  if (d->container.enabled) {
    for (int k = 0; k < 3; ++k)
      if (!(d->container.size_m[k] > 0) || !isfinite(d->container.size_m[k]))
        return bw_errorf(BW_EINPUT, err, errlen, "container size must be > 0");
    if (!finite3(d->container.top_m) || !(d->container.mu >= 0))
      return bw_errorf(BW_EINPUT, err, errlen, "container top must be finite and mu >= 0");
  }
  return BW_OK;
}

bw_engine *bw_engine_create(const bw_engine_def *def, char *err, size_t errlen) {
  if (!def) {
    bw_errorf(BW_EINPUT, err, errlen, "engine def is NULL");
    return NULL;
  }
  if (!thread_ready()) {
    bw_errorf(BW_EINPUT, err, errlen,
              "engine used in a thread without bw_engine_init/bw_engine_thread_init");
    return NULL;
  }
  if (check_def(def, err, errlen) != BW_OK) return NULL;
  bw_engine *e = calloc(1, sizeof *e);
  if (!e) {
    bw_errorf(BW_ENOMEM, err, errlen, "out of memory creating a world");
    return NULL;
  }
  e->def = *def;
  e->contacts = calloc((size_t)def->max_contacts, sizeof *e->contacts);
  e->cbuf = calloc((size_t)def->max_contacts_per_pair, sizeof *e->cbuf);
  e->world = dWorldCreate();
  e->contact_group = dJointGroupCreate(0);
  e->threading = dThreadingAllocateSelfThreadedImplementation();
  if (!e->contacts || !e->cbuf || !e->world || !e->contact_group || !e->threading) {
    bw_engine_destroy(e);
    bw_errorf(BW_ENOMEM, err, errlen, "out of memory creating a world");
    return NULL;
  }
  /* each world its own threading implementation: worlds on separate
   * threads then share nothing inside ODE's stepper */
  dWorldSetStepThreadingImplementation(e->world, dThreadingImplementationGetFunctions(e->threading),
                                       e->threading);
  dWorldSetGravity(e->world, def->gravity_m_s2[0], def->gravity_m_s2[1], def->gravity_m_s2[2]);
  dWorldSetERP(e->world, def->erp);
  dWorldSetCFM(e->world, def->cfm);
  dWorldSetAutoDisableFlag(e->world, 0);
  dWorldSetContactSurfaceLayer(e->world, 0);
  if (def->stepper == BW_ENGINE_QUICKSTEP) dWorldSetQuickStepNumIterations(e->world, def->quickstep_iters);
  e->seed = def->quickstep_seed;
  /* spring-damper contact (k, c) as ERP/CFM for step h: ERP = hk/(hk + c),
   * CFM = 1/(hk + c) (ODE manual, "soft constraint and constraint force mixing") */
  double hk = def->dt_s * def->contact_stiffness_n_m;
  e->contact_erp = hk / (hk + def->contact_damping_n_s_m);
  e->contact_cfm = 1.0 / (hk + def->contact_damping_n_s_m);

  if (def->container.enabled) {
    const double *s = def->container.size_m, *t = def->container.top_m;
    /* inward normals; ODE's plane n.p = d is solid where n.p < d */
    e->walls[0] = dCreatePlane(0, 0, 0, 1, t[2] - s[2]);
    e->walls[1] = dCreatePlane(0, 1, 0, 0, t[0] - 0.5 * s[0]);
    e->walls[2] = dCreatePlane(0, -1, 0, 0, -(t[0] + 0.5 * s[0]));
    e->walls[3] = dCreatePlane(0, 0, 1, 0, t[1] - 0.5 * s[1]);
    e->walls[4] = dCreatePlane(0, 0, -1, 0, -(t[1] + 0.5 * s[1]));
  }
  return e;
}

/* A step that ODE left by its error handler leaves its job list in the
 * world's threading implementation, and freeing that asserts (and aborts):
 * the implementation of a failed world is kept, reachable, for the rest of
 * the process (a few hundred bytes per failed world) */
static dThreadingImplementationID *abandoned;
static size_t nabandoned, capabandoned;

static void abandon_threading(dThreadingImplementationID t) {
  pthread_mutex_lock(&ode_lock);
  if (nabandoned == capabandoned) {
    size_t nc = capabandoned ? 2 * capabandoned : 4;
    void *p = realloc(abandoned, nc * sizeof *abandoned);
    if (p) abandoned = p, capabandoned = nc;
  }
  if (nabandoned < capabandoned) abandoned[nabandoned++] = t;
  pthread_mutex_unlock(&ode_lock);
}

void bw_engine_destroy(bw_engine *e) {
  if (!e) return;
  for (int i = 0; i < e->ngeoms; ++i) {
    dGeomDestroy(e->geoms[i]->g);
    for (int k = 0; k < 2; ++k)
      if (e->geoms[i]->ends[k]) dGeomDestroy(e->geoms[i]->ends[k]);
    bw_hull_free(&e->geoms[i]->hull);
    free(e->geoms[i]);
  }
  for (int i = 0; i < e->nobstacles; ++i) {
    dGeomDestroy(e->obstacles[i]->geom.g);
    bw_hull_free(&e->obstacles[i]->geom.hull);
    free(e->obstacles[i]);
  }
  for (int i = 0; i < N_WALLS; ++i)
    if (e->walls[i]) dGeomDestroy(e->walls[i]);
  for (int i = 0; i < e->njoints; ++i) {
    dJointDestroy(e->joints[i]->id);
    free(e->joints[i]);
  }
  for (int i = 0; i < e->nsticks; ++i) {
    dJointDestroy(e->sticks[i]->lm);
    dJointDestroy(e->sticks[i]->am);
    free(e->sticks[i]);
  }
  if (e->contact_group) dJointGroupDestroy(e->contact_group);
  for (int i = 0; i < e->nbodies; ++i) {
    dBodyDestroy(e->bodies[i]->id);
    free(e->bodies[i]);
  }
  if (e->world) {
    dWorldSetStepThreadingImplementation(e->world, NULL, NULL);
    dWorldDestroy(e->world);
  }
  if (e->threading) {
    if (e->failed)
      abandon_threading(e->threading);
    else
      dThreadingFreeImplementation(e->threading);
  }
  free(e->geoms);
  free(e->obstacles);
  free(e->joints);
  free(e->sticks);
  free(e->bodies);
  free(e->contacts);
  free(e->cbuf);
  free(e);
}

double bw_engine_time(const bw_engine *e) { return e->time_s; }
double bw_engine_dt(const bw_engine *e) { return e->def.dt_s; }

/* ---- bodies ---- */
static body_rec *body_of(const bw_engine *e, bw_engine_body b) {
  if (!e || b.id < 0 || b.id >= e->nbodies) return NULL;
  return e->bodies[b.id];
}

typedef struct {
  dBodyID id;
  double mass_kg;
  const double *inertia;
} set_mass_call;
static void set_mass(void *arg) {
  const set_mass_call *c = arg;
  dMass m;
  const double *I = c->inertia;
  dMassSetParameters(&m, c->mass_kg, 0, 0, 0, I[0], I[1], I[2], I[3], I[4], I[5]);
  dBodySetMass(c->id, &m);
}

bw_status bw_engine_body_create(bw_engine *e, const bw_engine_body_def *d, bw_engine_body *out,
                                char *err, size_t errlen) {
  if (!e || !d || !out) return bw_errorf(BW_EINPUT, err, errlen, "body: NULL argument");
  const char *nm = d->name ? d->name : "";
  if (!(d->mass.mass_kg > 0) || !isfinite(d->mass.mass_kg))
    return bw_errorf(BW_EINPUT, err, errlen, "body '%s': mass %g kg must be > 0", nm,
                     d->mass.mass_kg);
  if (!inertia_ok(d->mass.inertia))
    return bw_errorf(BW_EINPUT, err, errlen,
                     "body '%s': inertia tensor must be finite and positive definite", nm);
  double qn = sqrt(d->quat[0] * d->quat[0] + d->quat[1] * d->quat[1] + d->quat[2] * d->quat[2] +
                   d->quat[3] * d->quat[3]);
  if (!finite3(d->mass.com_m) || !finite3(d->pos_m) || !finite3(d->vel_m_s) ||
      !finite3(d->omega_rad_s) || !(qn > 0) || !isfinite(qn))
    return bw_errorf(BW_EINPUT, err, errlen,
                     "body '%s': pose and velocities must be finite, quaternion non-zero", nm);
  if (!grow((void ***)&e->bodies, &e->capbodies, e->nbodies))
    return bw_errorf(BW_ENOMEM, err, errlen, "out of memory adding a body");
  body_rec *r = calloc(1, sizeof *r);
  if (!r) return bw_errorf(BW_ENOMEM, err, errlen, "out of memory adding a body");
  copy_name(r->name, d->name, "body", e->nbodies);
  r->mass = d->mass;
  r->id = dBodyCreate(e->world);
  /* ODE needs the centre of mass at the body origin: the ODE body sits at
   * the COM and the caller's frame origin is offset by -com */
  set_mass_call mc = {r->id, d->mass.mass_kg, d->mass.inertia};
  char msg[256];
  if (bw_ode_guarded(e, set_mass, &mc, msg, sizeof msg)) {
    dBodyDestroy(r->id);
    free(r);
    return bw_errorf(BW_EINPUT, err, errlen, "body '%s': mass refused by the engine: %s", nm, msg);
  }
  dBodySetGravityMode(r->id, d->gravity ? 1 : 0);
  e->bodies[e->nbodies] = r;
  out->id = e->nbodies++;
  bw_engine_body_set_pose(e, *out, d->pos_m, d->quat);
  bw_engine_body_set_velocity(e, *out, d->vel_m_s, d->omega_rad_s);
  return BW_OK;
}

bw_status bw_engine_body_get(const bw_engine *e, bw_engine_body b, bw_engine_body_state *out) {
  body_rec *r = body_of(e, b);
  if (!r || !out) return BW_EINPUT;
  const dReal *p = dBodyGetPosition(r->id), *q = dBodyGetQuaternion(r->id);
  const dReal *R = dBodyGetRotation(r->id);
  const dReal *v = dBodyGetLinearVel(r->id), *w = dBodyGetAngularVel(r->id);
  for (int i = 0; i < 3; ++i) {
    out->com_m[i] = p[i];
    out->vel_m_s[i] = v[i];
    out->omega_rad_s[i] = w[i];
    for (int k = 0; k < 3; ++k) out->rot[3 * i + k] = R[4 * i + k];
  }
  for (int i = 0; i < 4; ++i) out->quat[i] = q[i];
  const double *c = r->mass.com_m;
  for (int i = 0; i < 3; ++i)
    out->pos_m[i] = p[i] - (out->rot[3 * i] * c[0] + out->rot[3 * i + 1] * c[1] +
                            out->rot[3 * i + 2] * c[2]);
  return BW_OK;
}

bw_status bw_engine_body_set_pose(bw_engine *e, bw_engine_body b, const double pos_m[3],
                                  const double quat[4]) {
  body_rec *r = body_of(e, b);
  if (!r || !pos_m || !quat || !finite3(pos_m)) return BW_EINPUT;
  double n = sqrt(quat[0] * quat[0] + quat[1] * quat[1] + quat[2] * quat[2] + quat[3] * quat[3]);
  if (!(n > 0) || !isfinite(n)) return BW_EINPUT;
  dQuaternion q = {quat[0] / n, quat[1] / n, quat[2] / n, quat[3] / n};
  double cw[3];
  quat_rot(q, r->mass.com_m, cw);
  dBodySetQuaternion(r->id, q);
  dBodySetPosition(r->id, pos_m[0] + cw[0], pos_m[1] + cw[1], pos_m[2] + cw[2]);
  return BW_OK;
}

bw_status bw_engine_body_set_velocity(bw_engine *e, bw_engine_body b, const double v[3],
                                      const double w[3]) {
  body_rec *r = body_of(e, b);
  if (!r || !v || !w || !finite3(v) || !finite3(w)) return BW_EINPUT;
  dBodySetLinearVel(r->id, v[0], v[1], v[2]);
  dBodySetAngularVel(r->id, w[0], w[1], w[2]);
  return BW_OK;
}

bw_status bw_engine_body_point_velocity(const bw_engine *e, bw_engine_body b,
                                        const double point_m[3], double out[3]) {
  body_rec *r = body_of(e, b);
  if (!r || !point_m || !out) return BW_EINPUT;
  dVector3 v;
  dBodyGetPointVel(r->id, point_m[0], point_m[1], point_m[2], v);
  for (int i = 0; i < 3; ++i) out[i] = v[i];
  return BW_OK;
}

bw_status bw_engine_body_add_force(bw_engine *e, bw_engine_body b, const double f[3],
                                   const double point_m[3]) {
  body_rec *r = body_of(e, b);
  if (!r || !f) return BW_EINPUT;
  if (point_m)
    dBodyAddForceAtPos(r->id, f[0], f[1], f[2], point_m[0], point_m[1], point_m[2]);
  else
    dBodyAddForce(r->id, f[0], f[1], f[2]);
  return BW_OK;
}

bw_status bw_engine_body_add_torque(bw_engine *e, bw_engine_body b, const double t[3]) {
  body_rec *r = body_of(e, b);
  if (!r || !t) return BW_EINPUT;
  dBodyAddTorque(r->id, t[0], t[1], t[2]);
  return BW_OK;
}

bw_status bw_engine_body_mass(const bw_engine *e, bw_engine_body b, bw_engine_mass *out) {
  body_rec *r = body_of(e, b);
  if (!r || !out) return BW_EINPUT;
  *out = r->mass;
  return BW_OK;
}

const char *bw_engine_body_name(const bw_engine *e, bw_engine_body b) {
  body_rec *r = body_of(e, b);
  return r ? r->name : "";
}

int bw_engine_body_count(const bw_engine *e) { return e ? e->nbodies : 0; }

/* ---- shapes ---- */
static void create_convex(void *arg) {
  geom_rec *gr = arg;
  gr->g = dCreateConvex(0, gr->hull.planes, (unsigned)gr->hull.nplanes, gr->hull.pts,
                        (unsigned)gr->hull.npts, gr->hull.polys);
}

static bw_status make_geom(const bw_engine_shape_def *s, int allow_capsule, geom_rec *gr,
                           char *err, size_t errlen) {
  double qn = sqrt(s->quat[0] * s->quat[0] + s->quat[1] * s->quat[1] + s->quat[2] * s->quat[2] +
                   s->quat[3] * s->quat[3]);
  if (!finite3(s->pos_m) || !(qn > 0) || !isfinite(qn))
    return bw_errorf(BW_EINPUT, err, errlen, "shape pose must be finite");
  switch (s->type) {
  case BW_ENGINE_SHAPE_SPHERE:
    if (!(s->radius_m > 0) || !isfinite(s->radius_m))
      return bw_errorf(BW_EINPUT, err, errlen, "sphere radius %g m must be > 0", s->radius_m);
    gr->g = dCreateSphere(0, s->radius_m);
    break;
  case BW_ENGINE_SHAPE_BOX:
    for (int k = 0; k < 3; ++k)
      if (!(s->sides_m[k] > 0) || !isfinite(s->sides_m[k]))
        return bw_errorf(BW_EINPUT, err, errlen, "box sides must be > 0");
    gr->g = dCreateBox(0, s->sides_m[0], s->sides_m[1], s->sides_m[2]);
    break;
  case BW_ENGINE_SHAPE_CAPSULE:
  case BW_ENGINE_SHAPE_CYLINDER:
    if (!allow_capsule)
      return bw_errorf(BW_EINPUT, err, errlen, "obstacles are spheres, boxes or hulls");
    if (!(s->radius_m > 0) || !(s->length_m > 0) || !isfinite(s->radius_m) ||
        !isfinite(s->length_m))
      return bw_errorf(BW_EINPUT, err, errlen, "capsule/cylinder radius and length must be > 0");
    gr->g = s->type == BW_ENGINE_SHAPE_CAPSULE ? dCreateCapsule(0, s->radius_m, s->length_m)
                                               : dCreateCylinder(0, s->radius_m, s->length_m);
    break;
  case BW_ENGINE_SHAPE_HULL: {
    bw_status st = bw_hull_build(s->points_m, s->npoints, &gr->hull, err, errlen);
    if (st != BW_OK) return st;
    /* ODE keeps these arrays by pointer: the hull owns them; its argument
     * checks abort, so the call runs inside the failure guard */
    char msg[256];
    if (bw_ode_guarded(NULL, create_convex, gr, msg, sizeof msg)) {
      bw_hull_free(&gr->hull);
      return bw_errorf(BW_EINPUT, err, errlen, "convex hull refused by the engine: %s", msg);
    }
    break;
  }
  default:
    return bw_errorf(BW_EINPUT, err, errlen, "shape type %d unknown", (int)s->type);
  }
  if (!gr->g) {
    bw_hull_free(&gr->hull);
    return bw_errorf(BW_ENOMEM, err, errlen, "ODE could not create a shape");
  }
  gr->type = s->type;
  gr->radius_m = s->radius_m;
  return BW_OK;
}

bw_status bw_engine_body_add_shape(bw_engine *e, bw_engine_body b, const bw_engine_shape_def *s,
                                   char *err, size_t errlen) {
  body_rec *r = body_of(e, b);
  if (!r || !s) return bw_errorf(BW_EINPUT, err, errlen, "shape: bad body or NULL shape");
  if (!grow((void ***)&e->geoms, &e->capgeoms, e->ngeoms))
    return bw_errorf(BW_ENOMEM, err, errlen, "out of memory adding a shape");
  geom_rec *gr = calloc(1, sizeof *gr);
  if (!gr) return bw_errorf(BW_ENOMEM, err, errlen, "out of memory adding a shape");
  bw_status st = make_geom(s, 1, gr, err, errlen);
  if (st != BW_OK) {
    free(gr);
    return st;
  }
  gr->body = b.id;
  double qn = sqrt(s->quat[0] * s->quat[0] + s->quat[1] * s->quat[1] + s->quat[2] * s->quat[2] +
                   s->quat[3] * s->quat[3]);
  dQuaternion q = {s->quat[0] / qn, s->quat[1] / qn, s->quat[2] / qn, s->quat[3] / qn};
  dGeomSetBody(gr->g, r->id);
  /* offsets are relative to the ODE body, i.e. the COM */
  const double *c = r->mass.com_m;
  dGeomSetOffsetPosition(gr->g, s->pos_m[0] - c[0], s->pos_m[1] - c[1], s->pos_m[2] - c[2]);
  dGeomSetOffsetQuaternion(gr->g, q);
  if (s->type == BW_ENGINE_SHAPE_CAPSULE) {
    double ax[3];
    quat_rot(q, (const double[3]){0, 0, 0.5 * s->length_m}, ax);
    for (int k = 0; k < 2; ++k) {
      double sg = k ? -1.0 : 1.0;
      gr->ends[k] = dCreateSphere(0, s->radius_m);
      if (!gr->ends[k]) {
        for (int m = 0; m < k; ++m) dGeomDestroy(gr->ends[m]);
        dGeomDestroy(gr->g);
        free(gr);
        return bw_errorf(BW_ENOMEM, err, errlen, "ODE could not create a shape");
      }
      dGeomSetBody(gr->ends[k], r->id);
      dGeomSetOffsetPosition(gr->ends[k], s->pos_m[0] + sg * ax[0] - c[0],
                             s->pos_m[1] + sg * ax[1] - c[1], s->pos_m[2] + sg * ax[2] - c[2]);
    }
  }
  e->geoms[e->ngeoms++] = gr;
  return BW_OK;
}

/* ---- joints ---- */
static joint_rec *joint_of(const bw_engine *e, bw_engine_joint j) {
  if (!e || j.id < 0 || j.id >= e->njoints) return NULL;
  return e->joints[j.id];
}

static bw_status new_joint(bw_engine *e, joint_kind kind, bw_engine_body b1, bw_engine_body b2,
                           joint_rec **out, char *err, size_t errlen) {
  if (!body_of(e, b1))
    return bw_errorf(BW_EINPUT, err, errlen, "joint: body1 id %d is not a body", b1.id);
  if (b2.id != -1 && !body_of(e, b2))
    return bw_errorf(BW_EINPUT, err, errlen, "joint: body2 id %d is not a body (or -1)", b2.id);
  if (b1.id == b2.id) return bw_errorf(BW_EINPUT, err, errlen, "joint: body1 == body2");
  if (!grow((void ***)&e->joints, &e->capjoints, e->njoints))
    return bw_errorf(BW_ENOMEM, err, errlen, "out of memory adding a joint");
  joint_rec *r = calloc(1, sizeof *r);
  if (!r) return bw_errorf(BW_ENOMEM, err, errlen, "out of memory adding a joint");
  r->kind = kind;
  r->b1 = b1.id;
  r->b2 = b2.id;
  r->enabled = 1;
  switch (kind) {
  case J_SLIDER: r->id = dJointCreateSlider(e->world, 0); break;
  case J_HINGE: r->id = dJointCreateHinge(e->world, 0); break;
  case J_FIXED: r->id = dJointCreateFixed(e->world, 0); break;
  }
  dJointAttach(r->id, e->bodies[b1.id]->id, b2.id >= 0 ? e->bodies[b2.id]->id : 0);
  dJointSetFeedback(r->id, &r->fb);
  e->joints[e->njoints] = r;
  *out = r;
  return BW_OK;
}

static int unit_axis(const double *a, double *u) {
  double n = a ? norm3(a) : 0;
  if (!(n > 0) || !isfinite(n)) return 0;
  for (int i = 0; i < 3; ++i) u[i] = a[i] / n;
  return 1;
}

bw_status bw_engine_slider_create(bw_engine *e, bw_engine_body b1, bw_engine_body b2,
                                  const double axis[3], bw_engine_joint *out, char *err,
                                  size_t errlen) {
  double u[3];
  if (!out || !unit_axis(axis, u))
    return bw_errorf(BW_EINPUT, err, errlen, "slider: axis must be finite and non-zero");
  joint_rec *r = NULL;
  bw_status st = new_joint(e, J_SLIDER, b1, b2, &r, err, errlen);
  if (st != BW_OK) return st;
  dJointSetSliderAxis(r->id, u[0], u[1], u[2]);
  out->id = e->njoints++;
  return BW_OK;
}

bw_status bw_engine_slider_position(const bw_engine *e, bw_engine_joint j, double *pos_m,
                                    double *rate_m_s) {
  joint_rec *r = joint_of(e, j);
  if (!r || r->kind != J_SLIDER) return BW_EINPUT;
  if (pos_m) *pos_m = dJointGetSliderPosition(r->id);
  if (rate_m_s) *rate_m_s = dJointGetSliderPositionRate(r->id);
  return BW_OK;
}

bw_status bw_engine_slider_axis(const bw_engine *e, bw_engine_joint j, double axis[3]) {
  joint_rec *r = joint_of(e, j);
  if (!r || r->kind != J_SLIDER || !axis) return BW_EINPUT;
  dVector3 a;
  dJointGetSliderAxis(r->id, a);
  for (int i = 0; i < 3; ++i) axis[i] = a[i];
  return BW_OK;
}

bw_status bw_engine_slider_add_force(bw_engine *e, bw_engine_joint j, double force_n) {
  joint_rec *r = joint_of(e, j);
  if (!r || r->kind != J_SLIDER || !isfinite(force_n)) return BW_EINPUT;
  /* ODE applies it along the slider's current axis (+ on body1, - on body2) */
  dJointAddSliderForce(r->id, force_n);
  return BW_OK;
}

bw_status bw_engine_hinge_create(bw_engine *e, bw_engine_body b1, bw_engine_body b2,
                                 const double anchor_m[3], const double axis[3],
                                 bw_engine_joint *out, char *err, size_t errlen) {
  double u[3];
  if (!out || !anchor_m || !finite3(anchor_m) || !unit_axis(axis, u))
    return bw_errorf(BW_EINPUT, err, errlen, "hinge: anchor and axis must be finite, axis non-zero");
  joint_rec *r = NULL;
  bw_status st = new_joint(e, J_HINGE, b1, b2, &r, err, errlen);
  if (st != BW_OK) return st;
  dJointSetHingeAnchor(r->id, anchor_m[0], anchor_m[1], anchor_m[2]);
  dJointSetHingeAxis(r->id, u[0], u[1], u[2]);
  out->id = e->njoints++;
  return BW_OK;
}

bw_status bw_engine_hinge_angle(const bw_engine *e, bw_engine_joint j, double *angle_rad,
                                double *rate_rad_s) {
  joint_rec *r = joint_of(e, j);
  if (!r || r->kind != J_HINGE) return BW_EINPUT;
  if (angle_rad) *angle_rad = dJointGetHingeAngle(r->id);
  if (rate_rad_s) *rate_rad_s = dJointGetHingeAngleRate(r->id);
  return BW_OK;
}

static void apply_motor(joint_rec *r) {
  if (r->kind == J_HINGE) {
    dJointSetHingeParam(r->id, dParamVel, r->motor_vel);
    dJointSetHingeParam(r->id, dParamFMax, r->motor_fmax);
  } else if (r->kind == J_SLIDER) {
    /* a velocity row with CFM = 0, like the stick rows: a held slider stays
     * exactly held */
    dJointSetSliderParam(r->id, dParamCFM, 0.0);
    dJointSetSliderParam(r->id, dParamVel, r->motor_vel);
    dJointSetSliderParam(r->id, dParamFMax, r->motor_fmax);
  }
}

bw_status bw_engine_slider_motor(bw_engine *e, bw_engine_joint j, double vel_m_s,
                                 double max_force_n) {
  joint_rec *r = joint_of(e, j);
  if (!r || r->kind != J_SLIDER || !isfinite(vel_m_s) || !(max_force_n >= 0) ||
      !isfinite(max_force_n))
    return BW_EINPUT;
  r->motor_vel = vel_m_s;
  r->motor_fmax = max_force_n;
  apply_motor(r);
  return BW_OK;
}

bw_status bw_engine_slider_motor_force(const bw_engine *e, bw_engine_joint j, double *force_n) {
  joint_rec *r = joint_of(e, j);
  if (!r || r->kind != J_SLIDER || !force_n) return BW_EINPUT;
  /* the slider's other rows act across the axis the step started with (and
   * as torques), so the part of its force on body1 along that axis is the
   * motor's (the axis after the step is turned by the step's rotation, and
   * the rows across it carry the inner body's weight) */
  const double *a = r->motor_axis;
  *force_n = r->motor_fmax > 0 ? r->fb.f1[0] * a[0] + r->fb.f1[1] * a[1] + r->fb.f1[2] * a[2] : 0.0;
  return BW_OK;
}

bw_status bw_engine_hinge_motor(bw_engine *e, bw_engine_joint j, double vel_rad_s,
                                double max_torque_nm) {
  joint_rec *r = joint_of(e, j);
  if (!r || r->kind != J_HINGE || !isfinite(vel_rad_s) || !(max_torque_nm >= 0) ||
      !isfinite(max_torque_nm))
    return BW_EINPUT;
  r->motor_vel = vel_rad_s;
  r->motor_fmax = max_torque_nm;
  apply_motor(r);
  return BW_OK;
}

bw_status bw_engine_hinge_add_torque(bw_engine *e, bw_engine_joint j, double torque_nm) {
  joint_rec *r = joint_of(e, j);
  if (!r || r->kind != J_HINGE || !isfinite(torque_nm)) return BW_EINPUT;
  dJointAddHingeTorque(r->id, torque_nm);
  return BW_OK;
}

bw_status bw_engine_hinge_axis(const bw_engine *e, bw_engine_joint j, double axis[3]) {
  joint_rec *r = joint_of(e, j);
  if (!r || r->kind != J_HINGE || !axis) return BW_EINPUT;
  dVector3 a;
  dJointGetHingeAxis(r->id, a);
  for (int i = 0; i < 3; ++i) axis[i] = a[i];
  return BW_OK;
}

bw_status bw_engine_fixed_create(bw_engine *e, bw_engine_body b1, bw_engine_body b2,
                                 bw_engine_joint *out, char *err, size_t errlen) {
  if (!out) return bw_errorf(BW_EINPUT, err, errlen, "fixed joint: NULL out");
  joint_rec *r = NULL;
  bw_status st = new_joint(e, J_FIXED, b1, b2, &r, err, errlen);
  if (st != BW_OK) return st;
  dJointSetFixed(r->id);
  out->id = e->njoints++;
  return BW_OK;
}

bw_status bw_engine_joint_enable(bw_engine *e, bw_engine_joint j, int on) {
  joint_rec *r = joint_of(e, j);
  if (!r) return BW_EINPUT;
  r->enabled = on ? 1 : 0;
  if (r->enabled)
    dJointEnable(r->id);
  else
    dJointDisable(r->id);
  return BW_OK;
}

bw_status bw_engine_joint_feedback(const bw_engine *e, bw_engine_joint j, bw_engine_feedback *out) {
  joint_rec *r = joint_of(e, j);
  if (!r || !out) return BW_EINPUT;
  for (int i = 0; i < 3; ++i) {
    out->f1_n[i] = r->fb.f1[i];
    out->t1_nm[i] = r->fb.t1[i];
    out->f2_n[i] = r->b2 >= 0 ? r->fb.f2[i] : 0;
    out->t2_nm[i] = r->b2 >= 0 ? r->fb.t2[i] : 0;
  }
  return BW_OK;
}

/* ---- stick/slip rows ---- */
static stick_rec *stick_of(const bw_engine *e, bw_engine_stick s) {
  if (!e || s.id < 0 || s.id >= e->nsticks) return NULL;
  return e->sticks[s.id];
}

bw_status bw_engine_stick_create(bw_engine *e, bw_engine_body b, bw_engine_stick *out, char *err,
                                 size_t errlen) {
  body_rec *br = body_of(e, b);
  if (!br || !out) return bw_errorf(BW_EINPUT, err, errlen, "stick: bad body or NULL out");
  if (!grow((void ***)&e->sticks, &e->capsticks, e->nsticks))
    return bw_errorf(BW_ENOMEM, err, errlen, "out of memory adding a stick constraint");
  stick_rec *r = calloc(1, sizeof *r);
  if (!r) return bw_errorf(BW_ENOMEM, err, errlen, "out of memory adding a stick constraint");
  r->body = b.id;
  r->lm = dJointCreateLMotor(e->world, 0);
  r->am = dJointCreateAMotor(e->world, 0);
  dJointAttach(r->lm, br->id, 0);
  dJointAttach(r->am, br->id, 0);
  dJointSetAMotorMode(r->am, dAMotorUser);
  dJointSetFeedback(r->lm, &r->fb_l);
  dJointSetFeedback(r->am, &r->fb_a);
  dJointDisable(r->lm);
  dJointDisable(r->am);
  e->sticks[e->nsticks] = r;
  out->id = e->nsticks++;
  return BW_OK;
}

/* push a stick record's bounds into its ODE motors and constant parts */
static void stick_apply(stick_rec *r) {
  const bw_engine_stick_bounds *b = &r->bd;
  for (int i = 0; i < 3; ++i) r->cf[i] = r->ct[i] = 0;
  dJointSetLMotorNumAxes(r->lm, b->nlin);
  for (int i = 0; i < b->nlin; ++i) {
    const double *a = b->lin_axis[i];
    dJointSetLMotorAxis(r->lm, i, 0, a[0], a[1], a[2]);
    int g = dParamGroup * i;
    /* [-fwd, +back] = symmetric (fwd+back)/2 row plus constant (back-fwd)/2 */
    dJointSetLMotorParam(r->lm, dParamVel + g, 0);
    dJointSetLMotorParam(r->lm, dParamFMax + g, 0.5 * (b->lin_fwd_n[i] + b->lin_back_n[i]));
    dJointSetLMotorParam(r->lm, dParamCFM + g, 0);
    double c = 0.5 * (b->lin_back_n[i] - b->lin_fwd_n[i]);
    for (int k = 0; k < 3; ++k) r->cf[k] += c * a[k];
  }
  dJointSetAMotorNumAxes(r->am, b->nang);
  for (int i = 0; i < b->nang; ++i) {
    const double *a = b->ang_axis[i];
    dJointSetAMotorAxis(r->am, i, 0, a[0], a[1], a[2]);
    int g = dParamGroup * i;
    dJointSetAMotorParam(r->am, dParamVel + g, 0);
    dJointSetAMotorParam(r->am, dParamFMax + g, 0.5 * (b->ang_fwd_nm[i] + b->ang_back_nm[i]));
    dJointSetAMotorParam(r->am, dParamCFM + g, 0);
    double c = 0.5 * (b->ang_back_nm[i] - b->ang_fwd_nm[i]);
    for (int k = 0; k < 3; ++k) r->ct[k] += c * a[k];
  }
  if (r->enabled && b->nlin > 0)
    dJointEnable(r->lm);
  else
    dJointDisable(r->lm);
  if (r->enabled && b->nang > 0)
    dJointEnable(r->am);
  else
    dJointDisable(r->am);
}

static int check_axes(int n, const double ax[3][3], const double *f1, const double *f2,
                      double out[3][3]) {
  if (n < 0 || n > 3) return 0;
  for (int i = 0; i < n; ++i) {
    if (!unit_axis(ax[i], out[i])) return 0;
    if (!(f1[i] >= 0) || !(f2[i] >= 0) || !isfinite(f1[i]) || !isfinite(f2[i])) return 0;
    for (int j = 0; j < i; ++j) {
      double d = out[i][0] * out[j][0] + out[i][1] * out[j][1] + out[i][2] * out[j][2];
      if (fabs(d) > 1e-9) return 0;
    }
  }
  return 1;
}

bw_status bw_engine_stick_set(bw_engine *e, bw_engine_stick s, const bw_engine_stick_bounds *bd,
                              char *err, size_t errlen) {
  stick_rec *r = stick_of(e, s);
  if (!r || !bd) return bw_errorf(BW_EINPUT, err, errlen, "stick: bad handle or NULL bounds");
  bw_engine_stick_bounds b = *bd;
  if (!check_axes(bd->nlin, bd->lin_axis, bd->lin_fwd_n, bd->lin_back_n, b.lin_axis) ||
      !check_axes(bd->nang, bd->ang_axis, bd->ang_fwd_nm, bd->ang_back_nm, b.ang_axis))
    return bw_errorf(BW_EINPUT, err, errlen,
                     "stick on body '%s': 0..3 finite, orthogonal, non-zero axes per kind and "
                     "bounds >= 0 expected",
                     e->bodies[r->body]->name);
  r->bd = b;
  r->enabled = 1;
  stick_apply(r);
  return BW_OK;
}

bw_status bw_engine_stick_enable(bw_engine *e, bw_engine_stick s, int on) {
  stick_rec *r = stick_of(e, s);
  if (!r) return BW_EINPUT;
  r->enabled = on ? 1 : 0;
  stick_apply(r);
  return BW_OK;
}

bw_status bw_engine_stick_force(const bw_engine *e, bw_engine_stick s, double force_n[3],
                                double torque_nm[3]) {
  stick_rec *r = stick_of(e, s);
  if (!r) return BW_EINPUT;
  int lon = r->enabled && r->bd.nlin > 0, aon = r->enabled && r->bd.nang > 0;
  for (int i = 0; i < 3; ++i) {
    if (force_n) force_n[i] = r->enabled ? (lon ? r->fb_l.f1[i] : 0) + r->cf[i] : 0;
    if (torque_nm) torque_nm[i] = r->enabled ? (aon ? r->fb_a.t1[i] : 0) + r->ct[i] : 0;
  }
  return BW_OK;
}

/* ---- obstacles ---- */
bw_status bw_engine_obstacle_create(bw_engine *e, const bw_engine_obstacle_def *d,
                                    bw_engine_obstacle *out, char *err, size_t errlen) {
  if (!e || !d || !out) return bw_errorf(BW_EINPUT, err, errlen, "obstacle: NULL argument");
  if (!(d->mu >= 0) || !isfinite(d->mu))
    return bw_errorf(BW_EINPUT, err, errlen, "obstacle '%s': mu = %g must be >= 0",
                     d->name ? d->name : "", d->mu);
  if (!grow((void ***)&e->obstacles, &e->capobstacles, e->nobstacles))
    return bw_errorf(BW_ENOMEM, err, errlen, "out of memory adding an obstacle");
  obstacle_rec *r = calloc(1, sizeof *r);
  if (!r) return bw_errorf(BW_ENOMEM, err, errlen, "out of memory adding an obstacle");
  char sub[200];
  bw_status st = make_geom(&d->shape, 0, &r->geom, sub, sizeof sub);
  if (st != BW_OK) {
    free(r);
    return bw_errorf(st, err, errlen, "obstacle '%s': %s", d->name ? d->name : "", sub);
  }
  r->geom.body = -1;
  copy_name(r->name, d->name, "obstacle", e->nobstacles);
  r->shape = d->shape;
  r->shape.points_m = NULL;
  const double *q = d->shape.quat;
  double qn = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (int i = 0; i < 4; ++i) r->shape.quat[i] = q[i] / qn;
  r->mu = d->mu;
  dGeomSetPosition(r->geom.g, d->shape.pos_m[0], d->shape.pos_m[1], d->shape.pos_m[2]);
  dGeomSetQuaternion(r->geom.g, r->shape.quat);
  e->obstacles[e->nobstacles] = r;
  out->id = e->nobstacles++;
  return BW_OK;
}

int bw_engine_obstacle_count(const bw_engine *e) { return e ? e->nobstacles : 0; }

bw_status bw_engine_obstacle_describe(const bw_engine *e, bw_engine_obstacle o,
                                      bw_engine_obstacle_info *out, double *verts_m,
                                      size_t vert_cap, int *tris, size_t tri_cap) {
  if (!e || o.id < 0 || o.id >= e->nobstacles || !out) return BW_EINPUT;
  const obstacle_rec *r = e->obstacles[o.id];
  memset(out, 0, sizeof *out);
  out->type = r->shape.type;
  snprintf(out->name, sizeof out->name, "%s", r->name);
  for (int i = 0; i < 3; ++i) {
    out->pos_m[i] = r->shape.pos_m[i];
    out->sides_m[i] = r->shape.sides_m[i];
  }
  for (int i = 0; i < 4; ++i) out->quat[i] = r->shape.quat[i];
  out->radius_m = r->shape.radius_m;
  if (r->shape.type == BW_ENGINE_SHAPE_HULL) {
    const bw_hull *h = &r->geom.hull;
    out->nvert = h->npts;
    out->ntri = h->ntri;
    if (verts_m && vert_cap >= (size_t)h->npts)
      memcpy(verts_m, h->pts, sizeof(double) * 3 * (size_t)h->npts);
    if (tris && tri_cap >= (size_t)h->ntri) memcpy(tris, h->tris, sizeof(int) * 3 * (size_t)h->ntri);
  }
  return BW_OK;
}

bw_engine_container_def bw_engine_container(const bw_engine *e) { return e->def.container; }

int bw_engine_contact_count(const bw_engine *e) { return e ? e->ncontacts : 0; }

long bw_engine_contacts_dropped(const bw_engine *e) { return e ? e->contacts_dropped : 0; }

bw_status bw_engine_contact_get(const bw_engine *e, int i, bw_engine_contact *out) {
  if (!e || i < 0 || i >= e->ncontacts || !out) return BW_EINPUT;
  *out = e->contacts[i].c;
  for (int k = 0; k < 3; ++k) out->force_n[k] = e->contacts[i].fb.f1[k];
  return BW_OK;
}

/* ---- stepping ---- */
static double body_ke(const body_rec *r) {
  const dReal *v = dBodyGetLinearVel(r->id), *w = dBodyGetAngularVel(r->id);
  const dReal *R = dBodyGetRotation(r->id);
  const double *I = r->mass.inertia;
  /* body-frame angular velocity wb = R^T w */
  double wb[3];
  for (int i = 0; i < 3; ++i) wb[i] = R[i] * w[0] + R[4 + i] * w[1] + R[8 + i] * w[2];
  double Iw[3] = {I[0] * wb[0] + I[3] * wb[1] + I[4] * wb[2],
                  I[3] * wb[0] + I[1] * wb[1] + I[5] * wb[2],
                  I[4] * wb[0] + I[5] * wb[1] + I[2] * wb[2]};
  return 0.5 * r->mass.mass_kg * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) +
         0.5 * (wb[0] * Iw[0] + wb[1] * Iw[1] + wb[2] * Iw[2]);
}

double bw_engine_kinetic_energy(const bw_engine *e) {
  double ke = 0;
  for (int i = 0; i < e->nbodies; ++i) ke += body_ke(e->bodies[i]);
  return ke;
}

/* move a round shape's contact point onto the line through its centre (or
 * axis) along the normal: libccd's MPR places convex contacts up to tens of
 * um off that line, and a vertical force off a ball's centre spins it */
static void round_contact(dGeomID g, double radius, int is_capsule, dContactGeom *cg) {
  const dReal *p = dGeomGetPosition(g);
  double c[3] = {p[0], p[1], p[2]};
  if (is_capsule) {
    dReal radius_r, len;
    dGeomCapsuleGetParams(g, &radius_r, &len);
    const dReal *R = dGeomGetRotation(g);
    double a[3] = {R[2], R[6], R[10]}; /* the capsule's local z in the world */
    double t = (cg->pos[0] - c[0]) * a[0] + (cg->pos[1] - c[1]) * a[1] + (cg->pos[2] - c[2]) * a[2];
    t = fmax(-0.5 * len, fmin(0.5 * len, t));
    for (int k = 0; k < 3; ++k) c[k] += t * a[k];
  }
  double off = radius - 0.5 * cg->depth;
  for (int k = 0; k < 3; ++k) cg->pos[k] = c[k] - off * cg->normal[k];
}

static void add_contact(bw_engine *e, const geom_rec *gb, const dContactGeom *cg, int oid,
                        double mu) {
  /* libccd (hull against sphere, box or hull) returns a zero normal for a
   * contact at zero depth (a body resting exactly on an obstacle): ODE's
   * friction directions from it are NaN, the step's velocities NaN, and the
   * quaternion update then fails ODE's assertion. Such a contact carries no
   * direction and no force: it is dropped and counted; a deeper one in the
   * next step has a normal again. */
  double nn = norm3(cg->normal);
  if (!(fabs(nn - 1.0) < 1e-3) || !finite3(cg->pos) || !isfinite(cg->depth)) {
    e->ndegenerate++;
    return;
  }
  if (e->ncontacts >= e->def.max_contacts) {
    e->contacts_dropped++; /* past max_contacts: counted, not stored */
    return;
  }
  contact_rec *cr = &e->contacts[e->ncontacts++];
  dContact c;
  memset(&c, 0, sizeof c);
  c.surface.mode = dContactSoftERP | dContactSoftCFM | dContactApprox1;
  c.surface.mu = mu;
  c.surface.soft_erp = e->contact_erp;
  c.surface.soft_cfm = e->contact_cfm;
  c.geom = *cg;
  /* ODE's normal pushes the first geom (the body's) out of the second */
  dJointID j = dJointCreateContact(e->world, e->contact_group, &c);
  dJointAttach(j, e->bodies[gb->body]->id, 0);
  memset(&cr->fb, 0, sizeof cr->fb);
  dJointSetFeedback(j, &cr->fb);
  for (int i = 0; i < 3; ++i) {
    cr->c.pos_m[i] = cg->pos[i];
    cr->c.normal[i] = cg->normal[i];
  }
  cr->c.depth_m = cg->depth;
  cr->c.body = gb->body;
  cr->c.obstacle = oid;
}

/* contacts of one ODE geom with an obstacle; a contact closer than skip_m
 * to one already made for this pair (from index first) is dropped */
static void collide_geom(bw_engine *e, const geom_rec *gb, dGeomID g, int kind, dGeomID other,
                         int oid, double mu, int first, double skip_m) {
  /* the whole pair's contacts, also when the step's buffer is full: those
   * past max_contacts are counted by add_contact */
  int n = dCollide(g, other, e->def.max_contacts_per_pair, e->cbuf, sizeof(dContactGeom));
  for (int k = 0; k < n; ++k) {
    dContactGeom *cg = &e->cbuf[k];
    if (kind == BW_ENGINE_SHAPE_SPHERE || kind == BW_ENGINE_SHAPE_CAPSULE)
      round_contact(g, gb->radius_m, kind == BW_ENGINE_SHAPE_CAPSULE, cg);
    int dup = 0;
    for (int m = first; m < e->ncontacts && !dup; ++m) {
      const double *q = e->contacts[m].c.pos_m;
      double d2 = (q[0] - cg->pos[0]) * (q[0] - cg->pos[0]) + (q[1] - cg->pos[1]) * (q[1] - cg->pos[1]) +
                  (q[2] - cg->pos[2]) * (q[2] - cg->pos[2]);
      dup = d2 < skip_m * skip_m;
    }
    if (!dup) add_contact(e, gb, cg, oid, mu);
  }
}

/* world pose of a geom: position and row-major 3x3 rotation */
static void geom_pose(dGeomID g, double c[3], double R[9]) {
  const dReal *p = dGeomGetPosition(g), *r = dGeomGetRotation(g);
  for (int i = 0; i < 3; ++i) {
    c[i] = p[i];
    for (int k = 0; k < 3; ++k) R[3 * i + k] = r[4 * i + k];
  }
}

/* A hull body against a box or hull obstacle: libccd's MPR gives a single
 * contact per pair, so a hull resting on a face hops between its corners
 * and creeps. Each hull vertex inside the obstacle adds a contact on the
 * obstacle face it is least deep behind (the vertex-face manifold). */
static void hull_vertex_contacts(bw_engine *e, const geom_rec *gb, const obstacle_rec *ob, int oid,
                                 int first) {
  if (gb->type != BW_ENGINE_SHAPE_HULL) return;
  int box = ob->shape.type == BW_ENGINE_SHAPE_BOX;
  if (!box && ob->shape.type != BW_ENGINE_SHAPE_HULL) return;
  double cb[3], Rb[9], co[3], Ro[9];
  geom_pose(gb->g, cb, Rb);
  geom_pose(ob->geom.g, co, Ro);
  const bw_hull *hb = &gb->hull, *ho = &ob->geom.hull;
  for (int v = 0; v < hb->npts; ++v) {
    const double *q = hb->pts + 3 * v;
    double pw[3], d[3], pl[3];
    for (int i = 0; i < 3; ++i) pw[i] = cb[i] + Rb[3 * i] * q[0] + Rb[3 * i + 1] * q[1] + Rb[3 * i + 2] * q[2];
    for (int i = 0; i < 3; ++i) d[i] = pw[i] - co[i];
    for (int i = 0; i < 3; ++i) pl[i] = Ro[i] * d[0] + Ro[3 + i] * d[1] + Ro[6 + i] * d[2];
    double depth = INFINITY, nl[3] = {0, 0, 0};
    if (box) {
      for (int i = 0; i < 3; ++i) {
        double h = 0.5 * ob->shape.sides_m[i], dd = h - fabs(pl[i]);
        if (dd < depth) {
          depth = dd;
          nl[0] = nl[1] = nl[2] = 0;
          nl[i] = pl[i] >= 0 ? 1 : -1;
        }
      }
    } else {
      for (int f = 0; f < ho->nplanes; ++f) {
        const double *pn = ho->planes + 4 * f;
        double dd = pn[3] - (pn[0] * pl[0] + pn[1] * pl[1] + pn[2] * pl[2]);
        if (dd < depth) {
          depth = dd;
          nl[0] = pn[0], nl[1] = pn[1], nl[2] = pn[2];
        }
      }
    }
    if (!(depth > 0)) continue; /* outside (or on) the obstacle */
    dContactGeom cg;
    memset(&cg, 0, sizeof cg);
    for (int i = 0; i < 3; ++i) {
      cg.normal[i] = Ro[3 * i] * nl[0] + Ro[3 * i + 1] * nl[1] + Ro[3 * i + 2] * nl[2];
      cg.pos[i] = pw[i] + 0.5 * depth * cg.normal[i];
    }
    cg.depth = depth;
    cg.g1 = gb->g;
    cg.g2 = ob->geom.g;
    int dup = 0;
    for (int m = first; m < e->ncontacts && !dup; ++m) {
      const double *c = e->contacts[m].c.pos_m;
      double d2 = (c[0] - cg.pos[0]) * (c[0] - cg.pos[0]) + (c[1] - cg.pos[1]) * (c[1] - cg.pos[1]) +
                  (c[2] - cg.pos[2]) * (c[2] - cg.pos[2]);
      dup = d2 < 1e-12; /* MPR sometimes reports the vertex itself */
    }
    if (!dup) add_contact(e, gb, &cg, oid, ob->mu);
  }
}

/* ODE's capsule-box and capsule-convex colliders give one contact per pair,
 * so a capsule lying on a face rocks from end to end. Its two end spheres
 * give the two end contacts; the capsule itself adds contacts along its
 * middle (an edge under the shaft) that are not already there. */
static void collide_shape(bw_engine *e, const geom_rec *gb, dGeomID other, int oid, double mu) {
  int first = e->ncontacts;
  if (gb->type == BW_ENGINE_SHAPE_CAPSULE) {
    for (int k = 0; k < 2; ++k)
      collide_geom(e, gb, gb->ends[k], BW_ENGINE_SHAPE_SPHERE, other, oid, mu, first, 0);
    collide_geom(e, gb, gb->g, BW_ENGINE_SHAPE_CAPSULE, other, oid, mu, first, 0.5 * gb->radius_m);
  } else {
    collide_geom(e, gb, gb->g, gb->type, other, oid, mu, first, 0);
  }
}

static int aabb_overlap(dGeomID a, dGeomID b) {
  dReal x[6], y[6];
  dGeomGetAABB(a, x);
  dGeomGetAABB(b, y);
  for (int k = 0; k < 3; ++k)
    if (x[2 * k] > y[2 * k + 1] || y[2 * k] > x[2 * k + 1]) return 0;
  return 1;
}

/* every body shape against every obstacle, then the walls, in creation
 * order: the contact list and the LCP's row order are the same every run */
static void collide_all(bw_engine *e) {
  dJointGroupEmpty(e->contact_group);
  e->ncontacts = 0;
  for (int i = 0; i < e->ngeoms; ++i) {
    const geom_rec *gb = e->geoms[i];
    for (int o = 0; o < e->nobstacles; ++o)
      if (aabb_overlap(gb->g, e->obstacles[o]->geom.g)) {
        int first = e->ncontacts;
        collide_shape(e, gb, e->obstacles[o]->geom.g, o, e->obstacles[o]->mu);
        hull_vertex_contacts(e, gb, e->obstacles[o], o, first);
      }
    for (int w = 0; w < N_WALLS; ++w)
      if (e->walls[w]) collide_shape(e, gb, e->walls[w], -1 - w, e->def.container.mu);
  }
}

static bw_status diverged(const bw_engine *e, int body, char *err, size_t errlen,
                          const char *what, double value, double limit) {
  return bw_errorf(BW_EDIVERGED, err, errlen,
                   "diverged at t = %.9g s (step %.0f): body '%s': %s = %g (limit %g)",
                   e->time_s, e->nstep, body >= 0 ? e->bodies[body]->name : "?", what, value,
                   limit);
}

/* the part of a step that runs inside ODE, guarded by bw_ode_guarded */
typedef struct {
  bw_engine *e;
  int ok;              /* ODE's step result (0: out of memory) */
  volatile int locked; /* holds ode_lock (QuickStep): released if ODE fails */
} step_call;

static void step_in_ode(void *arg) {
  step_call *c = arg;
  bw_engine *e = c->e;
  collide_all(e);
  if (e->def.stepper == BW_ENGINE_QUICKSTEP) {
    /* ODE's random generator is process-global: set and read back this
     * world's seed under the lock so the world's sequence is its own */
    pthread_mutex_lock(&ode_lock);
    c->locked = 1;
    dRandSetSeed(e->seed);
    c->ok = dWorldQuickStep(e->world, e->def.dt_s);
    e->seed = dRandGetSeed();
    c->locked = 0;
    pthread_mutex_unlock(&ode_lock);
  } else {
    c->ok = dWorldStep(e->world, e->def.dt_s);
  }
}

/* the first body whose state ODE left non-finite, or -1 */
static int nonfinite_body(const bw_engine *e) {
  for (int i = 0; i < e->nbodies; ++i) {
    dBodyID b = e->bodies[i]->id;
    const dReal *p = dBodyGetPosition(b), *q = dBodyGetQuaternion(b);
    const dReal *v = dBodyGetLinearVel(b), *w = dBodyGetAngularVel(b);
    double qq[3] = {q[1], q[2], q[3]};
    if (!finite3(p) || !finite3(v) || !finite3(w) || !finite3(qq) || !isfinite(q[0])) return i;
  }
  return -1;
}

bw_status bw_engine_step(bw_engine *e, char *err, size_t errlen) {
  if (!e) return bw_errorf(BW_EINPUT, err, errlen, "step: NULL world");
  if (!thread_ready())
    return bw_errorf(BW_EINPUT, err, errlen,
                     "engine stepped in a thread without bw_engine_thread_init");
  if (e->failed) return bw_errorf(BW_EDIVERGED, err, errlen, "%s", e->failure);
  /* forces and torques ODE would integrate into a NaN state: refused here,
   * naming the body, before ODE sees them */
  for (int i = 0; i < e->nbodies; ++i) {
    const dReal *f = dBodyGetForce(e->bodies[i]->id), *t = dBodyGetTorque(e->bodies[i]->id);
    if (!finite3(f) || !finite3(t))
      return bw_errorf(BW_EDIVERGED, err, errlen,
                       "diverged at t = %.9g s (step %.0f): body '%s': non-finite applied "
                       "force (%g, %g, %g) N or torque (%g, %g, %g) N m",
                       e->time_s, e->nstep, e->bodies[i]->name, f[0], f[1], f[2], t[0], t[1],
                       t[2]);
  }
  double ke0 = bw_engine_kinetic_energy(e);
  /* constant parts of asymmetric stick bounds */
  for (int i = 0; i < e->nsticks; ++i) {
    const stick_rec *s = e->sticks[i];
    if (!s->enabled) continue;
    dBodyID b = e->bodies[s->body]->id;
    if (s->bd.nlin > 0) dBodyAddForce(b, s->cf[0], s->cf[1], s->cf[2]);
    if (s->bd.nang > 0) dBodyAddTorque(b, s->ct[0], s->ct[1], s->ct[2]);
  }
  /* the sliders' motor rows act along the axis at the start of the step */
  for (int i = 0; i < e->njoints; ++i) {
    joint_rec *r = e->joints[i];
    if (r->kind != J_SLIDER || !(r->motor_fmax > 0)) continue;
    dVector3 a;
    dJointGetSliderAxis(r->id, a);
    for (int k = 0; k < 3; ++k) r->motor_axis[k] = a[k];
  }
  step_call call = {e, 0, 0};
  char msg[256];
  double t0 = e->time_s;
  int failed = bw_ode_guarded(e, step_in_ode, &call, msg, sizeof msg);
  if (failed && call.locked) pthread_mutex_unlock(&ode_lock);
  e->time_s += e->def.dt_s;
  e->nstep += 1;
  if (failed) {
    /* ODE stopped inside its step: its internal state is not trusted again */
    int b = nonfinite_body(e);
    e->failed = 1;
    snprintf(e->failure, sizeof e->failure,
             "engine failure in the step from t = %.9g s (step %.0f): body '%s': %s; the world "
             "cannot be stepped further",
             t0, e->nstep, b >= 0 ? e->bodies[b]->name : "?", msg);
    return bw_errorf(BW_EDIVERGED, err, errlen, "%s", e->failure);
  }
  if (!call.ok)
    return bw_errorf(BW_ENOMEM, err, errlen, "ODE step ran out of memory at t = %g s", e->time_s);

  /* divergence: non-finite state, runaway speed, energy or penetration */
  for (int i = 0; i < e->nbodies; ++i) {
    dBodyID b = e->bodies[i]->id;
    const dReal *p = dBodyGetPosition(b), *q = dBodyGetQuaternion(b);
    const dReal *v = dBodyGetLinearVel(b), *w = dBodyGetAngularVel(b);
    double qq[3] = {q[1], q[2], q[3]};
    if (!finite3(p) || !finite3(v) || !finite3(w) || !finite3(qq) || !isfinite(q[0]))
      return diverged(e, i, err, errlen, "non-finite state (|v|)", norm3(v), e->def.max_speed_m_s);
    double sp = norm3(v), om = norm3(w);
    if (sp > e->def.max_speed_m_s)
      return diverged(e, i, err, errlen, "speed m/s", sp, e->def.max_speed_m_s);
    if (om > e->def.max_omega_rad_s)
      return diverged(e, i, err, errlen, "angular speed rad/s", om, e->def.max_omega_rad_s);
  }
  for (int k = 0; k < e->ncontacts; ++k)
    if (e->contacts[k].c.depth_m > e->def.max_penetration_m)
      return diverged(e, e->contacts[k].c.body, err, errlen, "penetration m",
                      e->contacts[k].c.depth_m, e->def.max_penetration_m);
  double ke1 = bw_engine_kinetic_energy(e);
  if (ke1 - ke0 > e->def.max_energy_gain_j) {
    int worst = 0;
    double kw = -1;
    for (int i = 0; i < e->nbodies; ++i) {
      double k = body_ke(e->bodies[i]);
      if (k > kw) kw = k, worst = i;
    }
    return diverged(e, worst, err, errlen, "kinetic energy gain in one step J", ke1 - ke0,
                    e->def.max_energy_gain_j);
  }
  return BW_OK;
}

int bw_engine_failed(const bw_engine *e, const char **why) {
  if (why) *why = e && e->failed ? e->failure : "";
  return e ? e->failed : 0;
}

long bw_engine_messages(const bw_engine *e, const char **first) {
  if (first) *first = e && e->nmessages ? e->first_message : "";
  return e ? e->nmessages : 0;
}

long bw_engine_degenerate_contacts(const bw_engine *e) { return e ? e->ndegenerate : 0; }

/* ---- save / restore ---- */
#define STATE_MAGIC 7.0e6 /* tags a buffer as an engine state, layout version 1 */
#define BODY_DOUBLES 19   /* pos 3, quat 4, vel 3, omega 3, force 3, torque 3 */
#define JOINT_DOUBLES 3   /* enabled, motor vel, motor fmax */
#define STICK_DOUBLES 33  /* enabled, nlin, nang, 6 axes (18), 12 bounds */

size_t bw_engine_state_size(const bw_engine *e) {
  return 8 + (size_t)e->nbodies * BODY_DOUBLES + (size_t)e->njoints * JOINT_DOUBLES +
         (size_t)e->nsticks * STICK_DOUBLES;
}

bw_status bw_engine_save(const bw_engine *e, double *buf, size_t n, char *err, size_t errlen) {
  if (!e || !buf) return bw_errorf(BW_EINPUT, err, errlen, "save: NULL argument");
  size_t need = bw_engine_state_size(e);
  if (n < need)
    return bw_errorf(BW_EINPUT, err, errlen, "save: buffer of %zu doubles, %zu needed", n, need);
  double *o = buf;
  *o++ = STATE_MAGIC;
  *o++ = e->nbodies;
  *o++ = e->njoints;
  *o++ = e->nsticks;
  *o++ = e->time_s;
  *o++ = e->nstep;
  *o++ = (double)e->seed;
  *o++ = 0;
  for (int i = 0; i < e->nbodies; ++i) {
    dBodyID b = e->bodies[i]->id;
    const dReal *p = dBodyGetPosition(b), *q = dBodyGetQuaternion(b);
    const dReal *v = dBodyGetLinearVel(b), *w = dBodyGetAngularVel(b);
    const dReal *f = dBodyGetForce(b), *t = dBodyGetTorque(b);
    for (int k = 0; k < 3; ++k) *o++ = p[k];
    for (int k = 0; k < 4; ++k) *o++ = q[k];
    for (int k = 0; k < 3; ++k) *o++ = v[k];
    for (int k = 0; k < 3; ++k) *o++ = w[k];
    for (int k = 0; k < 3; ++k) *o++ = f[k];
    for (int k = 0; k < 3; ++k) *o++ = t[k];
  }
  for (int i = 0; i < e->njoints; ++i) {
    *o++ = e->joints[i]->enabled;
    *o++ = e->joints[i]->motor_vel;
    *o++ = e->joints[i]->motor_fmax;
  }
  for (int i = 0; i < e->nsticks; ++i) {
    const stick_rec *s = e->sticks[i];
    *o++ = s->enabled;
    *o++ = s->bd.nlin;
    *o++ = s->bd.nang;
    for (int a = 0; a < 3; ++a)
      for (int k = 0; k < 3; ++k) *o++ = s->bd.lin_axis[a][k];
    for (int a = 0; a < 3; ++a)
      for (int k = 0; k < 3; ++k) *o++ = s->bd.ang_axis[a][k];
    for (int a = 0; a < 3; ++a) *o++ = s->bd.lin_fwd_n[a];
    for (int a = 0; a < 3; ++a) *o++ = s->bd.lin_back_n[a];
    for (int a = 0; a < 3; ++a) *o++ = s->bd.ang_fwd_nm[a];
    for (int a = 0; a < 3; ++a) *o++ = s->bd.ang_back_nm[a];
  }
  return BW_OK;
}

/* dBodySetQuaternion renormalises, which moves the last bits of a quaternion
 * that ODE's own step normalised (and for about one normalised quaternion in
 * six no pre-image within 2 ulps per component exists). So
 * set it through ODE (which moves the body's geoms), then put the saved
 * quaternion back bit for bit, with the rotation matrix ODE's step derives
 * from it (dRfromQ): the body's own storage, written here only, inside the
 * one module that wraps ODE. */
static void set_quat_exact(dBodyID b, const double *q) {
  dQuaternion t = {q[0], q[1], q[2], q[3]};
  dBodySetQuaternion(b, t);
  dReal *bq = (dReal *)dBodyGetQuaternion(b), *br = (dReal *)dBodyGetRotation(b);
  for (int k = 0; k < 4; ++k) bq[k] = q[k];
  dRfromQ(br, bq);
}

bw_status bw_engine_restore(bw_engine *e, const double *buf, size_t n, char *err, size_t errlen) {
  if (!e || !buf) return bw_errorf(BW_EINPUT, err, errlen, "restore: NULL argument");
  if (e->failed) return bw_errorf(BW_EDIVERGED, err, errlen, "restore: %s", e->failure);
  size_t need = bw_engine_state_size(e);
  if (n < need || buf[0] != STATE_MAGIC || buf[1] != e->nbodies || buf[2] != e->njoints ||
      buf[3] != e->nsticks)
    return bw_errorf(BW_EINPUT, err, errlen,
                     "restore: the state does not belong to a world of this shape "
                     "(%d bodies, %d joints, %d sticks, %zu doubles)",
                     e->nbodies, e->njoints, e->nsticks, need);
  const double *p = buf + 8;
  for (const double *s = buf + 4; s < buf + need; ++s)
    if (!isfinite(*s)) return bw_errorf(BW_EINPUT, err, errlen, "restore: non-finite value");
  /* check everything before changing anything */
  const double *sk = buf + 8 + (size_t)e->nbodies * BODY_DOUBLES + (size_t)e->njoints * JOINT_DOUBLES;
  for (int i = 0; i < e->nsticks; ++i, sk += STICK_DOUBLES)
    if (!(sk[1] >= 0 && sk[1] <= 3 && sk[2] >= 0 && sk[2] <= 3))
      return bw_errorf(BW_EINPUT, err, errlen, "restore: bad stick axis count");
  e->time_s = buf[4];
  e->nstep = buf[5];
  e->seed = (unsigned long)buf[6];
  for (int i = 0; i < e->nbodies; ++i) {
    dBodyID b = e->bodies[i]->id;
    set_quat_exact(b, p + 3);
    dBodySetPosition(b, p[0], p[1], p[2]);
    dBodySetLinearVel(b, p[7], p[8], p[9]);
    dBodySetAngularVel(b, p[10], p[11], p[12]);
    dBodySetForce(b, p[13], p[14], p[15]);
    dBodySetTorque(b, p[16], p[17], p[18]);
    p += BODY_DOUBLES;
  }
  for (int i = 0; i < e->njoints; ++i) {
    joint_rec *r = e->joints[i];
    bw_engine_joint j = {i};
    bw_engine_joint_enable(e, j, p[0] != 0);
    r->motor_vel = p[1];
    r->motor_fmax = p[2];
    apply_motor(r);
    p += JOINT_DOUBLES;
  }
  for (int i = 0; i < e->nsticks; ++i) {
    stick_rec *s = e->sticks[i];
    s->enabled = p[0] != 0;
    s->bd.nlin = (int)p[1];
    s->bd.nang = (int)p[2];
    const double *q = p + 3;
    for (int a = 0; a < 3; ++a)
      for (int k = 0; k < 3; ++k) s->bd.lin_axis[a][k] = *q++;
    for (int a = 0; a < 3; ++a)
      for (int k = 0; k < 3; ++k) s->bd.ang_axis[a][k] = *q++;
    for (int a = 0; a < 3; ++a) s->bd.lin_fwd_n[a] = *q++;
    for (int a = 0; a < 3; ++a) s->bd.lin_back_n[a] = *q++;
    for (int a = 0; a < 3; ++a) s->bd.ang_fwd_nm[a] = *q++;
    for (int a = 0; a < 3; ++a) s->bd.ang_back_nm[a] = *q++;
    stick_apply(s);
    p += STICK_DOUBLES;
  }
  e->ncontacts = 0;
  return BW_OK;
}
