/* media/mesh_import.c — STL / OBJ import through Assimp's C API */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <assimp/cimport.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "media_internal.h"

typedef struct {
  double *v; /* nv x 3 */
  int nv, capv;
  int *t; /* nt x 3 */
  int nt, capt;
  int bad_face; /* a face that is not a triangle (points, lines) */
  int nan_vert; /* first vertex with a non-finite coordinate, or -1 */
} gather;

static int grow(void **p, int *cap, int need, size_t elem) {
  if (need <= *cap) return 1;
  int c = *cap ? *cap : 64;
  while (c < need) c *= 2;
  void *q = realloc(*p, (size_t)c * elem);
  if (!q) return 0;
  *p = q;
  *cap = c;
  return 1;
}

/* append every mesh below node, vertices placed by the accumulated transform */
static int gather_node(const struct aiScene *sc, const struct aiNode *node,
                       struct aiMatrix4x4 parent, double scale, gather *g) {
  struct aiMatrix4x4 T = parent;
  aiMultiplyMatrix4(&T, &node->mTransformation);
  for (unsigned mi = 0; mi < node->mNumMeshes; ++mi) {
    const struct aiMesh *mesh = sc->mMeshes[node->mMeshes[mi]];
    int base = g->nv;
    if (!grow((void **)&g->v, &g->capv, g->nv + (int)mesh->mNumVertices, 3 * sizeof(double)))
      return 0;
    for (unsigned k = 0; k < mesh->mNumVertices; ++k) {
      struct aiVector3D p = mesh->mVertices[k];
      aiTransformVecByMatrix4(&p, &T);
      g->v[3 * g->nv] = scale * p.x;
      g->v[3 * g->nv + 1] = scale * p.y;
      g->v[3 * g->nv + 2] = scale * p.z;
      if (g->nan_vert < 0 && !(isfinite(p.x) && isfinite(p.y) && isfinite(p.z)))
        g->nan_vert = g->nv;
      ++g->nv;
    }
    if (!grow((void **)&g->t, &g->capt, g->nt + (int)mesh->mNumFaces, 3 * sizeof(int)))
      return 0;
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const struct aiFace *fc = &mesh->mFaces[f];
      if (fc->mNumIndices != 3) {
        g->bad_face = 1;
        continue;
      }
      for (int j = 0; j < 3; ++j) g->t[3 * g->nt + j] = base + (int)fc->mIndices[j];
      ++g->nt;
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c)
    if (!gather_node(sc, node->mChildren[c], T, scale, g)) return 0;
  return 1;
}

typedef struct {
  double p[3];
  int idx;
} weld_item;

static int weld_cmp(const void *a, const void *b) {
  const weld_item *x = a, *y = b;
  for (int j = 0; j < 3; ++j)
    if (x->p[j] != y->p[j]) return x->p[j] < y->p[j] ? -1 : 1;
  return (x->idx > y->idx) - (x->idx < y->idx);
}

/* merge vertices at identical positions across Assimp's meshes (groups) */
static int weld(gather *g) {
  weld_item *it = malloc(sizeof *it * (size_t)g->nv);
  int *map = malloc(sizeof(int) * (size_t)g->nv);
  double *nv = malloc(sizeof(double) * 3 * (size_t)g->nv);
  if (!it || !map || !nv) {
    free(it);
    free(map);
    free(nv);
    return 0;
  }
  for (int i = 0; i < g->nv; ++i) {
    memcpy(it[i].p, g->v + 3 * i, sizeof it[i].p);
    it[i].idx = i;
  }
  qsort(it, (size_t)g->nv, sizeof *it, weld_cmp);
  int n = 0;
  for (int i = 0; i < g->nv; ++i) {
    if (n == 0 || memcmp(it[i].p, nv + 3 * (n - 1), 3 * sizeof(double)) != 0) {
      memcpy(nv + 3 * n, it[i].p, 3 * sizeof(double));
      ++n;
    }
    map[it[i].idx] = n - 1;
  }
  for (int i = 0; i < 3 * g->nt; ++i) g->t[i] = map[g->t[i]];
  free(g->v);
  g->v = nv;
  g->nv = n;
  free(it);
  free(map);
  return 1;
}

bw_status bw_mesh_load(const char *path, double scale, bw_mesh *out, char *err,
                       size_t errlen) {
  memset(out, 0, sizeof *out);
  if (!path) return bw_errorf(BW_EINPUT, err, errlen, "mesh: no file name given");
  if (!(isfinite(scale) && scale > 0))
    return bw_errorf(BW_EINPUT, err, errlen, "mesh %s: scale %g must be > 0", path, scale);
  FILE *fp = fopen(path, "rb");
  if (!fp) return bw_errorf(BW_EIO, err, errlen, "mesh %s: cannot open file", path);
  fclose(fp);
  /* vertices are welded here by exact position (weld): Assimp's
   * JoinIdenticalVertices would do it too but silently merges a NaN vertex into
   * a neighbour, hiding a broken file; DropNormals because STL facets carry
   * their own normals, which the check recomputes from the winding */
  const struct aiScene *sc = aiImportFile(path, aiProcess_Triangulate | aiProcess_DropNormals);
  if (!sc || !sc->mRootNode)
    return bw_errorf(BW_EMESH, err, errlen, "mesh %s: cannot be read as STL/OBJ: %s", path,
                     aiGetErrorString());
  gather g;
  memset(&g, 0, sizeof g);
  g.nan_vert = -1;
  struct aiMatrix4x4 I;
  aiIdentityMatrix4(&I);
  bw_status st = BW_OK;
  if (!gather_node(sc, sc->mRootNode, I, scale, &g))
    st = bw_errorf(BW_ENOMEM, err, errlen, "mesh %s: out of memory", path);
  else if (g.nan_vert >= 0) /* before welding: NaN positions do not compare */
    st = bw_errorf(BW_EMESH, err, errlen, "%s: mesh: vertex %d has a non-finite coordinate",
                   path, g.nan_vert);
  else if (g.nv > 0 && !weld(&g))
    st = bw_errorf(BW_ENOMEM, err, errlen, "mesh %s: out of memory", path);
  aiReleaseImport(sc);
  if (!st && g.bad_face)
    st = bw_errorf(BW_EMESH, err, errlen, "mesh %s: has faces that are not triangles (points or lines)",
                   path);
  if (!st && g.nt == 0) st = bw_errorf(BW_EMESH, err, errlen, "mesh %s: has no triangles", path);
  if (!st) {
    char sub[384];
    st = bw_mesh_from_triangles(g.v, g.nv, g.t, g.nt, out, sub, sizeof sub);
    /* Assimp hands over the vertices in its ai_real (float unless built
     * with double precision): their rounding sets the leading tolerance */
    if (!st) bw_mesh_set_precision(out, sizeof(ai_real) == sizeof(float) ? 0x1p-24 : 0x1p-53);
    if (!st) st = bw_mesh_check_closed(out, sub, sizeof sub);
    if (st) {
      bw_mesh_free(out);
      bw_errorf(st, err, errlen, "%s: %s", path, sub);
    }
  }
  free(g.v);
  free(g.t);
  return st;
}
