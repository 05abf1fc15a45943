// media/disturbed.cpp — the disturbed-soil map: a thin extern "C" shim over an
// OctoMap OcTree. The only file in burrow that includes OctoMap; compiled
// without -fopenmp (OctoMap's headers carry OpenMP pragmas): one map per thread.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iostream>
#include <memory>
#include <mutex>
#include <new>
#include <sstream>
#include <string>

// OctoMap's header templates print progress on stderr unless this is set
#define OCTOMAP_NODEBUGOUT
#include <octomap/OcTree.h>

#include "media.h"

namespace {

// std::cerr is process-wide: one lock for every muted OctoMap call
std::mutex cerr_mutex;

const int kCacheSize = 4096; // direct-mapped query cache entries (power of two)

struct CacheEntry {
  uint64_t key;
  uint64_t epoch;
  int occupied;
};

double norm3(const double *a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

// rotation matrix (row-major) to unit quaternion (w, x, y, z), Shepperd's method
void mat_to_quat(const double *R, double q[4]) {
  double tr = R[0] + R[4] + R[8];
  if (tr > 0) {
    double s = std::sqrt(tr + 1.0) * 2;
    q[0] = 0.25 * s;
    q[1] = (R[7] - R[5]) / s;
    q[2] = (R[2] - R[6]) / s;
    q[3] = (R[3] - R[1]) / s;
  } else if (R[0] > R[4] && R[0] > R[8]) {
    double s = std::sqrt(1.0 + R[0] - R[4] - R[8]) * 2;
    q[0] = (R[7] - R[5]) / s;
    q[1] = 0.25 * s;
    q[2] = (R[1] + R[3]) / s;
    q[3] = (R[2] + R[6]) / s;
  } else if (R[4] > R[8]) {
    double s = std::sqrt(1.0 + R[4] - R[0] - R[8]) * 2;
    q[0] = (R[2] - R[6]) / s;
    q[1] = (R[1] + R[3]) / s;
    q[2] = 0.25 * s;
    q[3] = (R[5] + R[7]) / s;
  } else {
    double s = std::sqrt(1.0 + R[8] - R[0] - R[4]) * 2;
    q[0] = (R[3] - R[1]) / s;
    q[1] = (R[2] + R[6]) / s;
    q[2] = (R[5] + R[7]) / s;
    q[3] = 0.25 * s;
  }
}

void quat_to_mat(const double q[4], double *R) {
  double w = q[0], x = q[1], y = q[2], z = q[3];
  R[0] = 1 - 2 * (y * y + z * z);
  R[1] = 2 * (x * y - w * z);
  R[2] = 2 * (x * z + w * y);
  R[3] = 2 * (x * y + w * z);
  R[4] = 1 - 2 * (x * x + z * z);
  R[5] = 2 * (y * z - w * x);
  R[6] = 2 * (x * z - w * y);
  R[7] = 2 * (y * z + w * x);
  R[8] = 1 - 2 * (x * x + y * y);
}

// angle between two orientations, rad
double rot_angle(const bw_pose &a, const bw_pose &b) {
  double qa[4], qb[4];
  mat_to_quat(a.rot, qa);
  mat_to_quat(b.rot, qb);
  double d = std::fabs(qa[0] * qb[0] + qa[1] * qb[1] + qa[2] * qb[2] + qa[3] * qb[3]);
  return 2.0 * std::acos(std::min(1.0, d));
}

// pose at fraction t between a and b: linear position, slerp rotation
bw_pose interp(const bw_pose &a, const bw_pose &b, double t) {
  bw_pose p;
  for (int i = 0; i < 3; ++i) p.pos_m[i] = a.pos_m[i] + t * (b.pos_m[i] - a.pos_m[i]);
  double qa[4], qb[4], q[4];
  mat_to_quat(a.rot, qa);
  mat_to_quat(b.rot, qb);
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
  quat_to_mat(q, p.rot);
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

bool pose_finite(const bw_pose *p) {
  for (double x : p->pos_m)
    if (!std::isfinite(x)) return false;
  for (double x : p->rot)
    if (!std::isfinite(x)) return false;
  return true;
}

} // namespace

struct bw_disturbed {
  explicit bw_disturbed(double res) : tree(res), res(res) {}
  octomap::OcTree tree;
  double res;
  bool dirty = false;   // inner nodes not yet updated after lazy marking
  bool tracking = false;
  bw_pose last{};       // last marked pose (tracking)
  uint64_t epoch = 1;   // bumps on every change: invalidates the cache
  CacheEntry cache[kCacheSize] = {};
};

// Every extern "C" function below catches C++ exceptions (OctoMap and the
// standard library throw std::bad_alloc, std::length_error, ...): none crosses
// into C. The status: BW_ENOMEM for an allocation, BW_EINTERNAL otherwise. A
// map that an exception interrupted while marking may hold part of the
// marks: its inner nodes and query cache are invalidated.
static bw_status caught(const bw_disturbed *map, const char *what, char *err, size_t errlen);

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
  *out = m;
  return BW_OK;
} catch (...) {
  return caught(nullptr, "create", err, errlen);
}

void bw_disturbed_free(bw_disturbed *map) { delete map; } // destructors do not throw

double bw_disturbed_resolution(const bw_disturbed *map) { return map->res; }

// mark the voxels covered at sub-poses k0..n of the sweep a -> b that were not
// covered at the previous sub-pose (those are marked already)
static long sweep(bw_disturbed *map, const bw_disturbed_body &body, const bw_pose &a,
                  const bw_pose &b, bool mark_first) {
  double disp = 0;
  for (int i = 0; i < 3; ++i) disp += (b.pos_m[i] - a.pos_m[i]) * (b.pos_m[i] - a.pos_m[i]);
  disp = std::sqrt(disp) + rot_angle(a, b) * body_reach(body);
  int nsub = std::max(1, (int)std::ceil(disp / (0.5 * map->res)));
  octomap::OcTree &t = map->tree;
  long nnew = 0;
  bw_pose prev = a;
  for (int k = mark_first ? 0 : 1; k <= nsub; ++k) {
    bw_pose cur = k == 0 ? a : interp(a, b, (double)k / nsub);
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
  if (!pose_finite(pose))
    return bw_errorf(BW_EINPUT, err, errlen, "disturbed map: pose is not finite");
  long n;
  if (!map->tracking) {
    n = sweep(map, *body, *pose, *pose, true);
    map->tracking = true;
    map->last = *pose;
  } else {
    double disp = 0;
    for (int i = 0; i < 3; ++i)
      disp += (pose->pos_m[i] - map->last.pos_m[i]) * (pose->pos_m[i] - map->last.pos_m[i]);
    disp = std::sqrt(disp) + rot_angle(map->last, *pose) * body_reach(*body);
    if (disp < map->res) return BW_OK; // not yet moved by a voxel
    n = sweep(map, *body, map->last, *pose, false);
    map->last = *pose;
  }
  if (nmarked) *nmarked = n;
  return BW_OK;
} catch (...) {
  return caught(map, "track", err, errlen);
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

double bw_disturbed_volume(const bw_disturbed *map) try {
  const octomap::OcTree &t = map->tree;
  double v = 0;
  for (auto it = t.begin_leafs(), end = t.end_leafs(); it != end; ++it)
    if (t.isNodeOccupied(*it)) {
      double s = it.getSize();
      v += s * s * s;
    }
  return v;
} catch (...) {
  caught(map, "volume", nullptr, 0);
  return NAN;
}

bw_status bw_disturbed_write(const bw_disturbed *map, const char *path, char *err,
                             size_t errlen) try {
  if (!map || !path) return bw_errorf(BW_EINPUT, err, errlen, "disturbed map: no map or path");
  settle(map);
  std::ostringstream os;
  // the header of AbstractOccupancyOcTree::writeBinaryConst, then the data: the
  // library's own writer also announces itself on stderr. Const: writeBinary
  // would prune and so change the live map.
  os << "# Octomap OcTree binary file\n# (feel free to add / change comments, but leave the "
        "first line as it is!)\n#\n";
  os << "id " << map->tree.getTreeType() << "\n";
  os << "size " << map->tree.size() << "\n";
  os << "res " << map->tree.getResolution() << "\n";
  os << "data\n";
  bool ok = static_cast<bool>(map->tree.writeBinaryData(os));
  if (!ok) return bw_errorf(BW_EIO, err, errlen, "%s: OctoMap could not encode the map", path);
  const std::string s = os.str();
  return bw_write_file(path, s.data(), s.size(), err, errlen);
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
