// media/disturbed.cpp — the disturbed-soil map: a thin extern "C" shim over an
// OctoMap OcTree. The only file in burrow that includes OctoMap; compiled
// without -fopenmp (OctoMap's headers carry OpenMP pragmas): one map per thread.
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <memory>
#include <mutex>
#include <new>
#include <sstream>
#include <string>
#include <vector>

// OctoMap's header templates print progress on stderr unless this is set
#define OCTOMAP_NODEBUGOUT
#include <octomap/OcTree.h>

#include "media.h"

namespace {

// std::cerr is process-wide: one lock for every muted OctoMap call
std::mutex cerr_mutex;

const int kCacheSize = 4096; // direct-mapped query cache entries (power of two)
// held back per map for the outputs after an out-of-memory (under ulimit -v
// the S-curve's data files need more than 16 MB of it after the stop)
const size_t kReserveBytes = 32u << 20;

struct CacheEntry {
  uint64_t key;
  uint64_t epoch;
  int occupied;
};

double norm3(const double *a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

// angle between two orientations, rad
double rot_angle(const bw_pose &a, const bw_pose &b) {
  double qa[4], qb[4];
  bw_mat_to_quat(a.rot, qa);
  bw_mat_to_quat(b.rot, qb);
  double d = std::fabs(qa[0] * qb[0] + qa[1] * qb[1] + qa[2] * qb[2] + qa[3] * qb[3]);
  return 2.0 * std::acos(std::min(1.0, d));
}

// pose at fraction t between a and b: linear position, slerp rotation
bw_pose interp(const bw_pose &a, const bw_pose &b, double t) {
  bw_pose p;
  for (int i = 0; i < 3; ++i) p.pos_m[i] = a.pos_m[i] + t * (b.pos_m[i] - a.pos_m[i]);
  double qa[4], qb[4], q[4];
  bw_mat_to_quat(a.rot, qa);
  bw_mat_to_quat(b.rot, qb);
  double d = qa[0] * qb[0] + qa[1] * qb[1] + qa[2] * qb[2] + qa[3] * qb[3];
  if (d < 0) {
    for (double &x : qb) x = -x;
    d = -d;
  }
  double wa, wb;
  if (d > 0.9995) { // nearly equal: normalised lerp
    wa = 1 - t;
    wb = t;
  } else {
    double th = std::acos(d), s = std::sin(th);
    wa = std::sin((1 - t) * th) / s;
    wb = std::sin(t * th) / s;
  }
  double n = 0;
  for (int i = 0; i < 4; ++i) {
    q[i] = wa * qa[i] + wb * qb[i];
    n += q[i] * q[i];
  }
  n = std::sqrt(n);
  for (double &x : q) x /= n;
  bw_quat_to_mat(q, p.rot);
  return p;
}

// largest distance of a body point from the body origin, m
double body_reach(const bw_disturbed_body &b) {
  if (!b.mesh) return std::sqrt(b.length_m * b.length_m + b.radius_m * b.radius_m);
  double r = 0;
  for (int i = 0; i < b.mesh->nvert; ++i) r = std::max(r, norm3(b.mesh->vert + 3 * i));
  return r;
}

// is the world point q inside the body at pose p
bool inside(const bw_disturbed_body &b, const bw_pose &p, const double q[3]) {
  double d[3] = {q[0] - p.pos_m[0], q[1] - p.pos_m[1], q[2] - p.pos_m[2]};
  const double *R = p.rot;
  double x = R[0] * d[0] + R[3] * d[1] + R[6] * d[2]; // R^T d: body frame
  double y = R[1] * d[0] + R[4] * d[1] + R[7] * d[2];
  double z = R[2] * d[0] + R[5] * d[1] + R[8] * d[2];
  if (!b.mesh) return x >= 0 && x <= b.length_m && y * y + z * z <= b.radius_m * b.radius_m;
  const bw_mesh *m = b.mesh;
  for (int i = 0; i < m->nfacet; ++i)
    if (m->nx[i] * (x - m->cx[i]) + m->ny[i] * (y - m->cy[i]) + m->nz[i] * (z - m->cz[i]) > 0)
      return false;
  return true;
}

// world axis-aligned box around the body at pose p
void body_aabb(const bw_disturbed_body &b, const bw_pose &p, double lo[3], double hi[3]) {
  const double *R = p.rot;
  if (!b.mesh) {
    double e[3] = {R[0], R[3], R[6]};
    for (int i = 0; i < 3; ++i) {
      double a = p.pos_m[i], c = p.pos_m[i] + b.length_m * e[i];
      double r = b.radius_m * std::sqrt(std::max(0.0, 1 - e[i] * e[i]));
      lo[i] = std::min(a, c) - r;
      hi[i] = std::max(a, c) + r;
    }
    return;
  }
  for (int i = 0; i < 3; ++i) {
    lo[i] = HUGE_VAL;
    hi[i] = -HUGE_VAL;
  }
  for (int k = 0; k < b.mesh->nvert; ++k) {
    const double *v = b.mesh->vert + 3 * k;
    for (int i = 0; i < 3; ++i) {
      double w = R[3 * i] * v[0] + R[3 * i + 1] * v[1] + R[3 * i + 2] * v[2] + p.pos_m[i];
      lo[i] = std::min(lo[i], w);
      hi[i] = std::max(hi[i], w);
    }
  }
}

// The interval of t in which the body-frame line x0 + t u lies inside the
// body, widened by margin on either side; false if the line misses the body
// by more than the margin. The margin covers the rounding of this closed
// form: callers check the keys near the ends with inside().
bool line_interval(const bw_disturbed_body &b, const double x0[3], const double u[3],
                   double margin, double *t0, double *t1) {
  double lo = -HUGE_VAL, hi = HUGE_VAL;
  // the half-space n·(x - c) <= 0 along the line: (n·u) t <= n·(c - x0)
  auto clip = [&](double nu, double rhs) {
    if (nu > 1e-300) hi = std::min(hi, rhs / nu);
    else if (nu < -1e-300) lo = std::max(lo, rhs / nu);
    else if (rhs < 0) lo = HUGE_VAL;
  };
  if (!b.mesh) {
    clip(u[0], b.length_m - x0[0]); // x <= L
    clip(-u[0], x0[0]);             // x >= 0
    // y² + z² <= R²: A t² + B t + C <= 0
    const double A = u[1] * u[1] + u[2] * u[2], B = 2 * (x0[1] * u[1] + x0[2] * u[2]),
                 C = x0[1] * x0[1] + x0[2] * x0[2] - b.radius_m * b.radius_m;
    if (A > 1e-24) {
      double disc = B * B - 4 * A * C;
      if (disc < 0) {
        // the line passes beside the cylinder: by more than the margin?
        double dmin = std::sqrt(std::max(0.0, C - B * B / (4 * A) + b.radius_m * b.radius_m));
        if (dmin - b.radius_m > margin) return false;
        disc = 0;
      }
      const double s = std::sqrt(disc), i2a = 0.5 / A;
      lo = std::max(lo, (-B - s) * i2a);
      hi = std::min(hi, (-B + s) * i2a);
    } else if (std::sqrt(x0[1] * x0[1] + x0[2] * x0[2]) > b.radius_m + margin) {
      return false; // parallel to the axis, outside
    }
  } else {
    const bw_mesh *m = b.mesh;
    for (int i = 0; i < m->nfacet; ++i)
      clip(m->nx[i] * u[0] + m->ny[i] * u[1] + m->nz[i] * u[2],
           m->nx[i] * (m->cx[i] - x0[0]) + m->ny[i] * (m->cy[i] - x0[1]) +
               m->nz[i] * (m->cz[i] - x0[2]));
  }
  if (!(lo <= hi + 2 * margin)) return false;
  *t0 = lo - margin;
  *t1 = hi + margin;
  return true;
}

// an output stream buffer over a C stream (no buffer of its own: stdio's)
class FileBuf : public std::streambuf {
public:
  explicit FileBuf(FILE *fp) : fp_(fp) {}

protected:
  int_type overflow(int_type c) override {
    if (traits_type::eq_int_type(c, traits_type::eof())) return traits_type::not_eof(c);
    return std::fputc(c, fp_) == EOF ? traits_type::eof() : c;
  }
  std::streamsize xsputn(const char *s, std::streamsize n) override {
    return (std::streamsize)std::fwrite(s, 1, (size_t)n, fp_);
  }
  int sync() override { return std::fflush(fp_) == 0 ? 0 : -1; }

private:
  FILE *fp_;
};

bool pose_finite(const bw_pose *p) {
  for (double x : p->pos_m)
    if (!std::isfinite(x)) return false;
  for (double x : p->rot)
    if (!std::isfinite(x)) return false;
  return true;
}

} // namespace

// The columns of one sub-pose: lines along world axis ax through the voxel
// centres of the body's key box (klo..khi), and the body frame's view of them
struct Columns {
  bool ok = false;           // inside the map's key range
  int ax = 0, bx = 1, cx = 2; // along ax; the columns are indexed by (bx, cx)
  octomap::OcTreeKey klo{0, 0, 0}, khi{0, 0, 0};
  double o[3], eb[3], ec[3], u[3]; // body frame: world origin, e_bx, e_cx, e_ax
  // the cylinder's constants along a column (line_interval's, per sub-pose)
  double iux = 0;  // 1 / u_x (0 when the columns are perpendicular to the axis)
  double A = 0, i2a = 0; // u_y² + u_z², 1 / (2A)
  bool cyl = false; // a cylinder with these constants usable (line_interval otherwise)
};

// Marks voxels by key, remembering the root-to-leaf path of the last key:
// consecutive keys of a column, or of neighbouring columns, share all but the
// lowest levels, so a mark descends only from the deepest node they share
// (OcTree::search and updateNode both start at the root). The tree it builds
// is the one OcTree::updateNode(key, true, lazy = true) builds: the same
// nodes (createNodeChild), the same log-odds update on the leaf; a pruned
// free leaf on the way (only in a map read from a file) goes to updateNode.
class Marker {
public:
  explicit Marker(octomap::OcTree &t) : t_(t), depth_(t.getTreeDepth()) {}
  // marks key unless it is occupied already; true if it was not
  bool mark(const octomap::OcTreeKey &key) {
    if (!t_.getRoot()) return fallback(key);
    unsigned d = 0;
    if (valid_ >= 0) {
      unsigned x = (unsigned)((key[0] ^ last_[0]) | (key[1] ^ last_[1]) | (key[2] ^ last_[2]));
      unsigned common = depth_;
      if (x) common = depth_ - 1 - (31u - (unsigned)__builtin_clz(x)); // highest differing bit
      d = std::min(common, (unsigned)valid_);
    } else {
      path_[0] = t_.getRoot();
    }
    last_ = key;
    bool fresh = false; // path_[d] was created by this call
    for (; d < depth_; ++d) {
      octomap::OcTreeNode *n = path_[d];
      const unsigned pos = octomap::computeChildIdx(key, (int)(depth_ - 1 - d));
      if (t_.nodeChildExists(n, pos)) {
        path_[d + 1] = t_.getNodeChild(n, pos);
      } else if (!fresh && !t_.nodeHasChildren(n)) {
        // a pruned leaf covering the key: occupied means the voxel is
        valid_ = (int)d;
        if (t_.isNodeOccupied(n)) return false;
        return fallback(key);
      } else {
        path_[d + 1] = t_.createNodeChild(n, pos);
        fresh = true;
      }
    }
    valid_ = (int)depth_;
    octomap::OcTreeNode *leaf = path_[depth_];
    if (!fresh && t_.isNodeOccupied(leaf)) return false;
    t_.updateNodeLogOdds(leaf, t_.getProbHitLog());
    return true;
  }

private:
  bool fallback(const octomap::OcTreeKey &key) {
    octomap::OcTreeNode *n = t_.search(key);
    if (n && t_.isNodeOccupied(n)) return false;
    t_.updateNode(key, true, true);
    valid_ = -1; // the tree may have been expanded: rebuild the path
    return true;
  }
  octomap::OcTree &t_;
  unsigned depth_;
  octomap::OcTreeNode *path_[32];
  octomap::OcTreeKey last_;
  int valid_ = -1; // path_[0 .. valid_] holds the last key's nodes
};

struct bw_disturbed {
  explicit bw_disturbed(double res) : tree(res), res(res) {}
  octomap::OcTree tree;
  double res;
  bool dirty = false;   // inner nodes not yet updated after lazy marking
  // memory held back for the run's outputs: freed when a marking runs out of
  // memory (under an address-space limit every later allocation would fail
  // too, and the files written after the stop need some)
  void *reserve = nullptr;
  bool tracking = false;
  bw_disturbed_method method = BW_DISTURBED_COLUMNS;
  std::vector<long> runs, prev_runs; // sweep_columns' runs per column, reused
  std::vector<double> ends;          // cylinder_ends' output for one row, reused
  // prev_runs after a sweep: the runs of its last sub-pose (pose, columns,
  // body), so that the next sweep from that pose need not find them again
  bool runs_kept = false;
  bw_pose runs_pose{};
  bw_disturbed_body runs_body{};
  Columns runs_cols;
  bw_pose last{};       // last marked pose (tracking)
  bw_disturbed_body reach_body{}; // the body whose reach is cached
  double reach = 0;     // body_reach(reach_body)
  uint64_t epoch = 1;   // bumps on every change: invalidates the cache
  CacheEntry cache[kCacheSize] = {};
};

// Every extern "C" function below catches C++ exceptions (OctoMap and the
// standard library throw std::bad_alloc, std::length_error, ...): none crosses
// into C. The status: BW_ENOMEM for an allocation, BW_EINTERNAL otherwise. A
// marking an exception cut short is repaired (settle_unset): the map holds
// the voxels marked before it, and can still be measured and written (both
// without allocating) or marked again.
static bw_status caught(const bw_disturbed *map, const char *what, char *err, size_t errlen);

// A marking cut short by an exception leaves the nodes it created on the way
// to its voxel with their initial log-odds, 0, which reads as occupied (a
// node of depth d stands for 8^(16-d) voxels). Every completed marking sets
// its leaf to a positive log-odds and a map read from a file holds clamped,
// non-zero values, so a leaf at exactly 0 is such a node: it is set free,
// just below the occupancy threshold (-FLT_MIN: a later marking's hit makes
// it occupied with the same log-odds as a new leaf's; the clamped free value
// would need three hits).
// A recursion (16 levels at most) rather than OctoMap's iterators, which
// allocate: it runs when the memory has just run out. Returns the leaves set.
static long settle_unset(octomap::OcTree &t, octomap::OcTreeNode *n) {
  long k = 0;
  if (t.nodeHasChildren(n)) {
    for (unsigned i = 0; i < 8; ++i)
      if (t.nodeChildExists(n, i)) k += settle_unset(t, t.getNodeChild(n, i));
  } else if (n->getLogOdds() == 0.0f) {
    n->setLogOdds(-FLT_MIN);
    ++k;
  }
  return k;
}
static void settle(const bw_disturbed *m) {
  // lazy updates leave inner nodes stale; they matter for writing only
  bw_disturbed *w = const_cast<bw_disturbed *>(m);
  if (w->dirty) {
    w->tree.updateInnerOccupancy();
    w->dirty = false;
  }
}

static bw_status caught(const bw_disturbed *map, const char *what, char *err, size_t errlen) {
  if (map) {
    bw_disturbed *w = const_cast<bw_disturbed *>(map);
    // a marking cut short leaves nodes created but not set: set them free;
    // the reserve goes to what the caller writes next
    if (std::strcmp(what, "sweep") == 0 || std::strcmp(what, "track") == 0) {
      if (w->tree.getRoot()) settle_unset(w->tree, w->tree.getRoot());
      std::free(w->reserve);
      w->reserve = nullptr;
    }
    w->runs_kept = false; // the runs of a sweep that did not finish
    w->dirty = true;
    ++w->epoch;
  }
  try {
    throw;
  } catch (const std::bad_alloc &) {
    return bw_errorf(BW_ENOMEM, err, errlen, "disturbed map: out of memory in %s", what);
  } catch (const std::exception &e) {
    return bw_errorf(BW_EINTERNAL, err, errlen, "disturbed map: %s failed: %s", what, e.what());
  } catch (...) {
    return bw_errorf(BW_EINTERNAL, err, errlen, "disturbed map: %s failed (unknown exception)",
                     what);
  }
}

extern "C" {

bw_status bw_disturbed_create(double res, bw_disturbed **out, char *err, size_t errlen) try {
  *out = nullptr;
  if (!(std::isfinite(res) && res > 0))
    return bw_errorf(BW_EINPUT, err, errlen, "disturbed map: resolution %g m must be > 0", res);
  bw_disturbed *m = new (std::nothrow) bw_disturbed(res);
  if (!m) return bw_errorf(BW_ENOMEM, err, errlen, "disturbed map: out of memory");
  m->reserve = std::malloc(kReserveBytes); // untouched: address space, not memory
  *out = m;
  return BW_OK;
} catch (...) {
  return caught(nullptr, "create", err, errlen);
}

void bw_disturbed_free(bw_disturbed *map) { // destructors do not throw
  if (map) std::free(map->reserve);
  delete map;
}

double bw_disturbed_resolution(const bw_disturbed *map) { return map->res; }

// sub-poses of the sweep a -> b: no body point moves more than half a voxel
// between two (position plus rotation angle times the body's reach)
static int sub_poses(const bw_disturbed *map, const bw_disturbed_body &body, const bw_pose &a,
                     const bw_pose &b) {
  double disp = 0;
  for (int i = 0; i < 3; ++i) disp += (b.pos_m[i] - a.pos_m[i]) * (b.pos_m[i] - a.pos_m[i]);
  disp = std::sqrt(disp) + rot_angle(a, b) * body_reach(body);
  return std::max(1, (int)std::ceil(disp / (0.5 * map->res)));
}

// sub-pose k of n of the sweep a -> b; the last is b itself (not b up to the
// rounding of the interpolation), so that the next sweep, which starts at b,
// can take over the last sub-pose's runs (sweep_columns)
static bw_pose sub_pose(const bw_pose &a, const bw_pose &b, int k, int n) {
  return k == 0 ? a : k == n ? b : interp(a, b, (double)k / n);
}

static bool same_pose(const bw_pose &a, const bw_pose &b) {
  return std::memcmp(a.pos_m, b.pos_m, sizeof a.pos_m) == 0 &&
         std::memcmp(a.rot, b.rot, sizeof a.rot) == 0;
}

// mark the voxels covered at sub-poses k0..n of the sweep a -> b that were not
// covered at the previous sub-pose (those are marked already): every voxel of
// the body's box at every sub-pose is tested (the reference method)
static long sweep_scan(bw_disturbed *map, const bw_disturbed_body &body, const bw_pose &a,
                       const bw_pose &b, bool mark_first) {
  const int nsub = sub_poses(map, body, a, b);
  octomap::OcTree &t = map->tree;
  long nnew = 0;
  bw_pose prev = a;
  for (int k = mark_first ? 0 : 1; k <= nsub; ++k) {
    bw_pose cur = sub_pose(a, b, k, nsub);
    double lo[3], hi[3];
    body_aabb(body, cur, lo, hi);
    octomap::OcTreeKey klo, khi;
    if (!t.coordToKeyChecked(octomap::point3d((float)lo[0], (float)lo[1], (float)lo[2]), klo) ||
        !t.coordToKeyChecked(octomap::point3d((float)hi[0], (float)hi[1], (float)hi[2]), khi))
      continue; // outside the map's ±32768 voxel range
    octomap::OcTreeKey key;
    for (unsigned ix = klo[0]; ix <= khi[0]; ++ix)
      for (unsigned iy = klo[1]; iy <= khi[1]; ++iy)
        for (unsigned iz = klo[2]; iz <= khi[2]; ++iz) {
          key[0] = (octomap::key_type)ix;
          key[1] = (octomap::key_type)iy;
          key[2] = (octomap::key_type)iz;
          double q[3] = {t.keyToCoord(key[0]), t.keyToCoord(key[1]), t.keyToCoord(key[2])};
          if (!inside(body, cur, q)) continue;
          if (k > 0 && inside(body, prev, q)) continue;
          octomap::OcTreeNode *n = t.search(key);
          if (n && t.isNodeOccupied(n)) continue;
          t.updateNode(key, true, true);
          ++nnew;
        }
    prev = cur;
  }
  if (nnew) {
    map->dirty = true;
    ++map->epoch;
  }
  return nnew;
}

// ax < 0: along the box's longest side; else along world axis ax. The body
// frame's view is filled also when the box is outside the map's key range
// (ok false): a previous sub-pose's runs are still found through it
static Columns columns_of(const octomap::OcTree &t, const bw_disturbed_body &body,
                          const bw_pose &p, int ax = -1) {
  Columns c;
  double lo[3], hi[3];
  body_aabb(body, p, lo, hi);
  c.ok = t.coordToKeyChecked(octomap::point3d((float)lo[0], (float)lo[1], (float)lo[2]), c.klo) &&
         t.coordToKeyChecked(octomap::point3d((float)hi[0], (float)hi[1], (float)hi[2]), c.khi);
  // along the box's longest side: the fewest columns
  if (ax >= 0) c.ax = ax;
  else if (c.ok)
    for (int i = 1; i < 3; ++i)
      if (c.khi[i] - c.klo[i] > c.khi[c.ax] - c.klo[c.ax]) c.ax = i;
  c.bx = (c.ax + 1) % 3;
  c.cx = (c.ax + 2) % 3;
  const double *R = p.rot;
  for (int j = 0; j < 3; ++j) {
    // Rᵀ x: column j of R dotted with x
    c.o[j] = -(R[j] * p.pos_m[0] + R[3 + j] * p.pos_m[1] + R[6 + j] * p.pos_m[2]);
    c.eb[j] = R[3 * c.bx + j];
    c.ec[j] = R[3 * c.cx + j];
    c.u[j] = R[3 * c.ax + j];
  }
  c.iux = std::fabs(c.u[0]) > 1e-300 ? 1.0 / c.u[0] : 0.0;
  c.A = c.u[1] * c.u[1] + c.u[2] * c.u[2];
  c.i2a = c.A > 1e-24 ? 0.5 / c.A : 0.0;
  c.cyl = !body.mesh && c.i2a != 0.0 && c.iux != 0.0;
  return c;
}

// The widened ends in key units (as sweep_columns' run: line_interval's
// cylinder with the sub-pose's constants, widened by margin, held within a
// key of the box) on the n columns of one row, whose body-frame points are
// rb + q_i e_c with q_i = q0 + i res: e0[i], e1[i], or (khi_d, klo_d) for an
// empty run. One pass without branches, which the compiler vectorises (two
// columns per SSE2 register); the keys near the ends are checked exactly
// after, so the rounding here (~1e-16 of the body's size) does not matter.
static void cylinder_ends(const Columns &c, const bw_disturbed_body &body, const double rb[3],
                          double q0, double res, double margin, double ires, double off,
                          double klo_d, double khi_d, int n, double *__restrict e0,
                          double *__restrict e1) {
  const double R = body.radius_m, R2 = R * R, L = body.length_m, iux = c.iux, i2a = c.i2a;
  const double A4 = 4 * c.A, uy = c.u[1], uz = c.u[2];
  const double ex = c.ec[0], ey = c.ec[1], ez = c.ec[2], rx = rb[0], ry = rb[1], rz = rb[2];
  for (int i = 0; i < n; ++i) {
    const double qc = q0 + (double)i * res;
    const double x0 = rx + qc * ex, y0 = ry + qc * ey, z0 = rz + qc * ez;
    const double ta = -x0 * iux, tb = (L - x0) * iux;
    const double B = 2 * (y0 * uy + z0 * uz), C = y0 * y0 + z0 * z0 - R2;
    const double disc = B * B - A4 * C;
    // disc < 0: the line passes beside the cylinder, at dmin from its axis
    const double d2 = C - B * B * (0.5 * i2a) + R2;
    const double dmin = std::sqrt(d2 > 0 ? d2 : 0.0);
    const double sq = std::sqrt(disc > 0 ? disc : 0.0);
    const double smin = ta < tb ? ta : tb, smax = ta < tb ? tb : ta;
    const double qlo = (-B - sq) * i2a, qhi = (-B + sq) * i2a;
    const double lo = smin > qlo ? smin : qlo, hi = smax < qhi ? smax : qhi;
    double a = (lo - margin) * ires + off, b = (hi + margin) * ires + off;
    a = a > klo_d ? a : klo_d;
    a = a < khi_d ? a : khi_d;
    b = b > klo_d ? b : klo_d;
    b = b < khi_d ? b : khi_d;
    // & and |, not && and ||: no branches
    const bool hit = ((disc >= 0) | (dmin - R <= margin)) & (lo <= hi + 2 * margin);
    e0[i] = hit ? a : khi_d;
    e1[i] = hit ? b : klo_d;
  }
}

// The same voxels as sweep_scan, found column by column: along the longest
// axis of the body's key box, the voxel centres inside the (convex) body at
// a sub-pose form one run of keys; the run is found in closed form
// (line_interval), the keys near its ends checked with the same predicate
// (inside), and only its part outside the previous sub-pose's run (kept from
// the previous sub-pose) is new. The work per sub-pose is the box's
// cross-section in columns plus the voxels added, not the body's volume.
static long sweep_columns(bw_disturbed *map, const bw_disturbed_body &body, const bw_pose &a,
                          const bw_pose &b, bool mark_first) {
  const int nsub = sub_poses(map, body, a, b);
  octomap::OcTree &t = map->tree;
  const double res = map->res, ires = 1.0 / res;
  // far above the closed form's rounding (~1e-16 of the body's size), far
  // below a voxel
  const double margin = 0.01 * res;
  // key k's centre is (k - max + 0.5) res
  const double off = (double)(1 << (t.getTreeDepth() - 1)) - 0.5;
  long nnew = 0;
  Marker marker(t);
  std::vector<long> &runs = map->runs, &prev_runs = map->prev_runs;
  std::vector<double> &ends = map->ends;
  bw_pose prev = a;
  Columns pc;             // the previous sub-pose's columns
  bool have_prev_runs = false; // and prev_runs holds its runs
  if (!mark_first && map->runs_kept && same_pose(map->runs_pose, a) &&
      std::memcmp(&map->runs_body, &body, sizeof body) == 0) {
    pc = map->runs_cols; // the last sweep ended at a
    have_prev_runs = true;
  } else {
    pc = columns_of(t, body, a);
  }
  map->runs_kept = false; // until this sweep completes
  double q[3];
  // keys: the run from the widened ends in key units, x0k and x1k (within a
  // key of [k0, k1]): the first key at or after x0k, the last at or before
  // x1k, those within 2 margins of an end decided by inside()
  auto keys = [&](const Columns &c, const bw_pose &p, long k0, long k1, double x0k, double x1k,
                  long *r0, long *r1) __attribute__((always_inline)) {
    const long i0 = (long)x0k, i1 = (long)x1k; // truncation toward zero
    long a0 = i0 + (x0k > (double)i0), a1 = i1 - (x1k < (double)i1);
    // a key within 2 margins (0.02 keys) of a widened end is checked exactly;
    // the next key in is a key farther, so only a0 and a1 can be
    const double tol = 2 * margin * ires;
    const bool near = ((double)a0 - x0k <= tol) | (x1k - (double)a1 <= tol);
    a0 = std::max(a0, k0);
    a1 = std::min(a1, k1);
    if (near) {
      auto in = [&](long kk, double xend) {
        if (std::fabs((double)kk - xend) > tol) return true;
        q[c.ax] = t.keyToCoord((octomap::key_type)kk);
        return inside(body, p, q);
      };
      while (a0 <= a1 && !in(a0, x0k)) ++a0;
      while (a1 >= a0 && !in(a1, x1k)) --a1;
    }
    *r0 = a0;
    *r1 = a1;
  };
  // run_at: the run of keys along c.ax (within [k0, k1]) whose centres the
  // body at pose p covers on the column whose body-frame point at t = 0 is
  // x0; empty if r0 > r1. Keys whose centres lie in the widened interval are
  // inside except within 2 margins of its ends, where inside() decides (the
  // body is convex)
  auto run_at = [&](const Columns &c, const bw_pose &p, const double x0[3], long k0, long k1,
                    long *r0, long *r1) __attribute__((always_inline)) {
    *r0 = 1;
    *r1 = 0;
    double t0, t1;
    if (!c.cyl) {
      if (!line_interval(body, x0, c.u, margin, &t0, &t1)) return;
    } else {
      // line_interval's cylinder with the per-sub-pose constants: the slab
      // 0 <= x <= L and the quadratic y² + z² <= R²
      const double ta = -x0[0] * c.iux, tb = (body.length_m - x0[0]) * c.iux;
      const double B = 2 * (x0[1] * c.u[1] + x0[2] * c.u[2]),
                   C = x0[1] * x0[1] + x0[2] * x0[2] - body.radius_m * body.radius_m;
      double disc = B * B - 4 * c.A * C;
      if (disc < 0) {
        double dmin = std::sqrt(std::max(0.0, C - B * B * (0.5 * c.i2a) + body.radius_m * body.radius_m));
        if (dmin - body.radius_m > margin) return;
        disc = 0;
      }
      const double sq = std::sqrt(disc);
      const double lo = std::max(std::min(ta, tb), (-B - sq) * c.i2a),
                   hi = std::min(std::max(ta, tb), (-B + sq) * c.i2a);
      if (!(lo <= hi + 2 * margin)) return;
      t0 = lo - margin;
      t1 = hi + margin;
    }
    // the ends in key units, held within a key of [k0, k1] (so that the
    // conversions to long are defined)
    const double klo_d = (double)k0 - 1.0, khi_d = (double)k1 + 1.0;
    keys(c, p, k0, k1, std::min(std::max(t0 * ires + off, klo_d), khi_d),
         std::min(std::max(t1 * ires + off, klo_d), khi_d), r0, r1);
  };
  // run: the same on the column through q (q[c.ax] ignored)
  auto run = [&](const Columns &c, const bw_pose &p, long k0, long k1, long *r0, long *r1) {
    const double qb = q[c.bx], qc = q[c.cx];
    const double x0[3] = {c.o[0] + qb * c.eb[0] + qc * c.ec[0], c.o[1] + qb * c.eb[1] + qc * c.ec[1],
                          c.o[2] + qb * c.eb[2] + qc * c.ec[2]};
    run_at(c, p, x0, k0, k1, r0, r1);
  };
  for (int k = mark_first ? 0 : 1; k <= nsub; ++k) {
    const bw_pose cur = sub_pose(a, b, k, nsub);
    const Columns c = columns_of(t, body, cur);
    if (!c.ok) continue; // as sweep_scan: outside the map's range, and prev stays
    const bool check_prev = k > 0, cached = check_prev && have_prev_runs && pc.ax == c.ax;
    const long nb = (long)c.khi[c.bx] - c.klo[c.bx] + 1, nc = (long)c.khi[c.cx] - c.klo[c.cx] + 1;
    const long pnb = (long)pc.khi[pc.bx] - pc.klo[pc.bx] + 1,
               pnc = (long)pc.khi[pc.cx] - pc.klo[pc.cx] + 1;
    // the previous sub-pose's columns along this sub-pose's axis, for runs
    // its kept runs do not hold (computed per column)
    Columns pa;
    if (check_prev) pa = pc.ax == c.ax ? pc : columns_of(t, body, prev, c.ax);
    runs.resize((size_t)(2 * nb * nc));
    ends.resize((size_t)(2 * nc));
    octomap::OcTreeKey key;
    const long ka0 = c.klo[c.ax], ka1 = c.khi[c.ax];
    auto mark = [&](long k0, long k1) {
      for (long kk = k0; kk <= k1; ++kk) {
        key[c.ax] = (octomap::key_type)kk;
        nnew += marker.mark(key);
      }
    };
    for (long ib = 0; ib < nb; ++ib) {
      key[c.bx] = (octomap::key_type)(c.klo[c.bx] + ib);
      const double qb = t.keyToCoord(key[c.bx]);
      q[c.bx] = qb;
      // the row's part of the column points (run's x0, in the same order)
      const double rb[3] = {c.o[0] + qb * c.eb[0], c.o[1] + qb * c.eb[1], c.o[2] + qb * c.eb[2]};
      const long jb = (long)key[c.bx] - pc.klo[c.bx];
      const bool row_kept = cached && jb >= 0 && jb < pnb;
      long *out = runs.data() + 2 * ib * nc;
      if (c.cyl)
        cylinder_ends(c, body, rb, t.keyToCoord(c.klo[c.cx]), res, margin, ires, off,
                      (double)ka0 - 1.0, (double)ka1 + 1.0, (int)nc, ends.data(), ends.data() + nc);
      for (long ic = 0; ic < nc; ++ic, out += 2) {
        key[c.cx] = (octomap::key_type)(c.klo[c.cx] + ic);
        const double qc = t.keyToCoord(key[c.cx]);
        q[c.cx] = qc;
        long c0, c1, p0 = 1, p1 = 0;
        if (c.cyl) {
          keys(c, cur, ka0, ka1, ends[(size_t)ic], ends[(size_t)(nc + ic)], &c0, &c1);
        } else {
          const double x0[3] = {rb[0] + qc * c.ec[0], rb[1] + qc * c.ec[1], rb[2] + qc * c.ec[2]};
          run_at(c, cur, x0, ka0, ka1, &c0, &c1);
        }
        out[0] = c0;
        out[1] = c1;
        if (c0 > c1) continue;
        if (check_prev) {
          // the previous sub-pose's run on this column: kept if the column
          // was in its box, else computed (exactly as sweep_scan's inside())
          const long jc = (long)key[c.cx] - pc.klo[c.cx];
          if (row_kept && jc >= 0 && jc < pnc) {
            const long *pr = prev_runs.data() + 2 * (jb * pnc + jc);
            p0 = std::max(pr[0], c0);
            p1 = std::min(pr[1], c1);
          } else {
            run(pa, prev, c0, c1, &p0, &p1);
          }
        }
        // the keys of [c0, c1] outside [p0, p1]: before it and after it
        if (p0 > p1) {
          mark(c0, c1);
        } else {
          mark(c0, p0 - 1);
          mark(p1 + 1, c1);
        }
      }
    }
    prev = cur;
    pc = c;
    std::swap(runs, prev_runs);
    have_prev_runs = true;
  }
  if (have_prev_runs) {
    map->runs_kept = true;
    map->runs_pose = prev;
    map->runs_body = body;
    map->runs_cols = pc;
  }
  if (nnew) {
    map->dirty = true;
    ++map->epoch;
  }
  return nnew;
}

static long sweep(bw_disturbed *map, const bw_disturbed_body &body, const bw_pose &a,
                  const bw_pose &b, bool mark_first) {
  return map->method == BW_DISTURBED_SCAN ? sweep_scan(map, body, a, b, mark_first)
                                          : sweep_columns(map, body, a, b, mark_first);
}

bw_status bw_disturbed_sweep(bw_disturbed *map, const bw_disturbed_body *body,
                             const bw_pose *a, const bw_pose *b, long *nmarked, char *err,
                             size_t errlen) try {
  if (nmarked) *nmarked = 0;
  if (!map || !body || !a || !b)
    return bw_errorf(BW_EINPUT, err, errlen, "disturbed map: a required argument is NULL");
  if (!body->mesh && !(body->radius_m > 0 && body->length_m > 0))
    return bw_errorf(BW_EINPUT, err, errlen,
                     "disturbed map: cylinder radius %g m and length %g m must be > 0",
                     body->radius_m, body->length_m);
  if (!pose_finite(a) || !pose_finite(b))
    return bw_errorf(BW_EINPUT, err, errlen, "disturbed map: pose is not finite");
  long n = sweep(map, *body, *a, *b, true);
  if (nmarked) *nmarked = n;
  return BW_OK;
} catch (...) {
  return caught(map, "sweep", err, errlen);
}

bw_status bw_disturbed_track(bw_disturbed *map, const bw_disturbed_body *body,
                             const bw_pose *pose, long *nmarked, char *err, size_t errlen) try {
  if (nmarked) *nmarked = 0;
  if (!map || !body || !pose)
    return bw_errorf(BW_EINPUT, err, errlen, "disturbed map: a required argument is NULL");
  if (!body->mesh && !(body->radius_m > 0 && body->length_m > 0))
    return bw_errorf(BW_EINPUT, err, errlen,
                     "disturbed map: cylinder radius %g m and length %g m must be > 0",
                     body->radius_m, body->length_m);
  double disp = 0;
  if (map->tracking) {
    if (map->reach_body.radius_m != body->radius_m || map->reach_body.length_m != body->length_m ||
        map->reach_body.mesh != body->mesh) {
      map->reach_body = *body;
      map->reach = body_reach(*body);
    }
    double f2 = 0;
    for (int i = 0; i < 3; ++i)
      disp += (pose->pos_m[i] - map->last.pos_m[i]) * (pose->pos_m[i] - map->last.pos_m[i]);
    for (int i = 0; i < 9; ++i) f2 += (pose->rot[i] - map->last.rot[i]) * (pose->rot[i] - map->last.rot[i]);
    disp = std::sqrt(disp);
    // most steps move far less than a voxel: decided without the angle
    // (two quaternions and an acos) by a bound on it. For rotations a
    // turn by θ has |ΔR|_F = 2√2 sin(θ/2), and θ <= π sin(θ/2) on [0, π], so
    // θ <= (π / 2√2) |ΔR|_F = 1.111 |ΔR|_F; 1.2 and 1e-6 rad cover rounding
    // and matrices orthonormal only to rounding (their angle is off by
    // ~1e-8 rad). Only when the bound reaches a voxel is the angle computed.
    // A pose with a NaN or an infinity never passes (comparisons false): it
    // goes on to the check below.
    if (disp + (1.2 * std::sqrt(f2) + 1e-6) * map->reach < map->res) return BW_OK;
  }
  if (!pose_finite(pose))
    return bw_errorf(BW_EINPUT, err, errlen, "disturbed map: pose is not finite");
  long n;
  if (!map->tracking) {
    n = sweep(map, *body, *pose, *pose, true);
    map->tracking = true;
    map->last = *pose;
  } else {
    disp += rot_angle(map->last, *pose) * map->reach;
    if (disp < map->res) return BW_OK; // not yet moved by a voxel
    n = sweep(map, *body, map->last, *pose, false);
    map->last = *pose;
  }
  if (nmarked) *nmarked = n;
  return BW_OK;
} catch (...) {
  return caught(map, "track", err, errlen);
}

void bw_disturbed_set_method(bw_disturbed *map, bw_disturbed_method method) {
  if (map) map->method = method;
}

// the voxels of map a's occupied leaves (a pruned leaf stands for all its
// voxels) that b does not hold occupied
static long count_missing(const bw_disturbed *a, const bw_disturbed *b) {
  const octomap::OcTree &ta = a->tree, &tb = b->tree;
  const unsigned maxd = ta.getTreeDepth();
  long n = 0;
  for (auto it = ta.begin_leafs(), end = ta.end_leafs(); it != end; ++it) {
    if (!ta.isNodeOccupied(*it)) continue;
    const octomap::OcTreeKey k0 = it.getKey();
    const unsigned side = 1u << (maxd - it.getDepth());
    // the leaf's key is its centre's key; its voxels start side/2 below
    const unsigned base[3] = {k0[0] - side / 2, k0[1] - side / 2, k0[2] - side / 2};
    for (unsigned i = 0; i < side; ++i)
      for (unsigned j = 0; j < side; ++j)
        for (unsigned l = 0; l < side; ++l) {
          octomap::OcTreeKey k((octomap::key_type)(base[0] + i), (octomap::key_type)(base[1] + j),
                               (octomap::key_type)(base[2] + l));
          const octomap::OcTreeNode *nb = tb.search(k);
          if (!(nb && tb.isNodeOccupied(nb))) ++n;
        }
  }
  return n;
}

bw_status bw_disturbed_compare(const bw_disturbed *a, const bw_disturbed *b, long *only_a,
                               long *only_b, char *err, size_t errlen) try {
  if (!a || !b || !only_a || !only_b)
    return bw_errorf(BW_EINPUT, err, errlen, "disturbed map: a required argument is NULL");
  if (a->tree.getResolution() != b->tree.getResolution())
    return bw_errorf(BW_EINPUT, err, errlen,
                     "disturbed map: resolutions %g m and %g m differ: voxels not comparable",
                     a->tree.getResolution(), b->tree.getResolution());
  try { // OctoMap's leaf iterators allocate
    *only_a = count_missing(a, b);
    *only_b = count_missing(b, a);
  } catch (const std::bad_alloc &) {
    return bw_errorf(BW_ENOMEM, err, errlen, "disturbed map: out of memory comparing maps");
  }
  return BW_OK;
} catch (...) {
  return caught(nullptr, "compare", err, errlen);
}

int bw_disturbed_query(bw_disturbed *map, const double p[3]) try {
  octomap::OcTree &t = map->tree;
  octomap::OcTreeKey key;
  for (int i = 0; i < 3; ++i)
    if (!t.coordToKeyChecked(p[i], key[i])) return 0;
  uint64_t k = (uint64_t)key[0] | ((uint64_t)key[1] << 16) | ((uint64_t)key[2] << 32);
  unsigned h = (unsigned)((key[0] * 73856093u) ^ (key[1] * 19349663u) ^ (key[2] * 83492791u)) &
               (kCacheSize - 1);
  CacheEntry &c = map->cache[h];
  if (c.epoch == map->epoch && c.key == k) return c.occupied;
  octomap::OcTreeNode *n = t.search(key);
  c.key = k;
  c.epoch = map->epoch;
  c.occupied = n && t.isNodeOccupied(n) ? 1 : 0;
  return c.occupied;
} catch (...) {
  caught(map, "query", nullptr, 0);
  return 0;
}

double bw_disturbed_nodes(const bw_disturbed *map) try {
  return map ? (double)map->tree.size() : 0.0;
} catch (...) {
  return 0.0;
}

// the volume of the occupied leaves under n (depth d), added to *v in the
// order of OcTree's leaf iterator (depth first, children 0 to 7): the same
// sum, without the iterator's allocations
static void occupied_volume(const octomap::OcTree &t, const octomap::OcTreeNode *n, unsigned d,
                            double *v) {
  if (d < t.getTreeDepth() && t.nodeHasChildren(n)) {
    for (unsigned i = 0; i < 8; ++i)
      if (t.nodeChildExists(n, i)) occupied_volume(t, t.getNodeChild(n, i), d + 1, v);
  } else if (t.isNodeOccupied(n)) {
    const double s = t.getNodeSize(d);
    *v += s * s * s;
  }
}

double bw_disturbed_volume(const bw_disturbed *map) try {
  const octomap::OcTree &t = map->tree;
  double v = 0;
  if (t.getRoot()) occupied_volume(t, t.getRoot(), 0, &v);
  return v;
} catch (...) {
  caught(map, "volume", nullptr, 0);
  return NAN;
}

bw_status bw_disturbed_write(const bw_disturbed *map, const char *path, char *err,
                             size_t errlen) try {
  if (!map || !path) return bw_errorf(BW_EINPUT, err, errlen, "disturbed map: no map or path");
  settle(map);
  // straight into the output file: a string stream of the whole map would
  // allocate its size, and this is how a run that ran out of memory keeps
  // its map
  bw_outfile f;
  bw_status st = bw_outfile_open(&f, path, err, errlen);
  if (st != BW_OK) return st;
  bool ok;
  try {
    FileBuf buf(f.fp);
    std::ostream os(&buf);
    // the header of AbstractOccupancyOcTree::writeBinaryConst, then the data:
    // the library's own writer also announces itself on stderr. Const:
    // writeBinary would prune and so change the live map.
    char head[256];
    std::snprintf(head, sizeof head,
                  "# Octomap OcTree binary file\n# (feel free to add / change comments, but "
                  "leave the first line as it is!)\n#\nid %s\nsize %zu\nres %g\ndata\n",
                  map->tree.getTreeType().c_str(), map->tree.size(), map->tree.getResolution());
    os.write(head, (std::streamsize)std::strlen(head));
    ok = os.good() && static_cast<bool>(map->tree.writeBinaryData(os)) && os.flush().good();
  } catch (...) {
    bw_outfile_abort(&f);
    throw;
  }
  if (!ok) {
    bw_outfile_abort(&f);
    return bw_errorf(BW_EIO, err, errlen, "%s: OctoMap could not encode the map", path);
  }
  return bw_outfile_commit(&f, err, errlen);
} catch (...) {
  return caught(map, "write", err, errlen);
}

bw_status bw_disturbed_read(const char *path, bw_disturbed **out, char *err, size_t errlen) try {
  *out = nullptr;
  if (!path) return bw_errorf(BW_EINPUT, err, errlen, "disturbed map: no path");
  FILE *fp = std::fopen(path, "rb");
  if (!fp) return bw_errorf(BW_EIO, err, errlen, "%s: cannot open", path);
  std::fclose(fp);
  std::unique_ptr<bw_disturbed> m(new (std::nothrow) bw_disturbed(0.1));
  if (!m) return bw_errorf(BW_ENOMEM, err, errlen, "disturbed map: out of memory");
  bool ok;
  {
    // the library announces what it reads on std::cerr; burrow's own messages
    // go through C stdio, so muting the C++ stream hides only OctoMap's chatter
    // (restored by the guard also when OctoMap throws)
    std::lock_guard<std::mutex> lock(cerr_mutex);
    struct Mute {
      std::streambuf *old = std::cerr.rdbuf(nullptr);
      ~Mute() {
        std::cerr.rdbuf(old);
        std::cerr.clear();
      }
    } mute;
    ok = m->tree.readBinary(std::string(path));
  }
  if (!ok) return bw_errorf(BW_EIO, err, errlen, "%s: not an OctoMap binary (.bt) file", path);
  m->res = m->tree.getResolution();
  *out = m.release();
  return BW_OK;
} catch (...) {
  return caught(nullptr, "read", err, errlen);
}

} // extern "C"
