/* tests/test_vtk.c — the VTK files read back by an independent reader of the
 * XML header and the appended arrays: surface values against the meshes,
 * poses and forces; the snapshot writer's files byte for byte against the
 * one-shot writer's; the path polyline; write errors reported */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "test_media_shapes.h"
#include "vtk.h"

static char *slurp(const char *path, size_t *len) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *b = malloc((size_t)n + 1);
  assert_non_null(b);
  assert_int_equal(fread(b, 1, (size_t)n, f), (size_t)n);
  b[n] = 0;
  fclose(f);
  *len = (size_t)n;
  return b;
}

/* a file as a reader sees it: the header's attributes, the arrays by name */
typedef struct {
  char *buf;
  size_t len;
  const char *data; /* the first byte after `_` */
} vfile;

static long attr_long(const char *from, const char *name) {
  const char *p = strstr(from, name);
  assert_non_null(p);
  return strtol(p + strlen(name), NULL, 10);
}

/* the values of the DataArray called name (or, for name "Points", the
 * points' array): checks its type and its byte count, returns its values */
static const void *array(const vfile *f, const char *name, const char *type, size_t nbytes) {
  const char *tag;
  if (strcmp(name, "Points") == 0) {
    tag = strstr(f->buf, "<Points><DataArray");
    assert_non_null(tag);
    tag += strlen("<Points>");
  } else {
    char key[96];
    snprintf(key, sizeof key, "Name=\"%s\"", name);
    const char *p = strstr(f->buf, key);
    assert_non_null(p);
    tag = p;
    while (tag > f->buf && strncmp(tag, "<DataArray", 10) != 0) --tag;
  }
  assert_non_null(tag);
  const char *end = strchr(tag, '>');
  char t[64];
  snprintf(t, sizeof t, "type=\"%s\"", type);
  const char *tp = strstr(tag, t);
  assert_true(tp && tp < end);
  const char *fp = strstr(tag, "format=\"appended\"");
  assert_true(fp && fp < end);
  long off = attr_long(tag, "offset=\"");
  assert_true(off >= 0 && f->data + off + 8 <= f->buf + f->len);
  uint64_t nb;
  memcpy(&nb, f->data + off, sizeof nb);
  assert_int_equal(nb, nbytes);
  assert_true(f->data + off + 8 + nb <= f->buf + f->len);
  return f->data + off + 8;
}

static vfile vopen(const char *path) {
  vfile f;
  f.buf = slurp(path, &f.len);
  assert_non_null(f.buf);
  assert_non_null(strstr(f.buf, "<VTKFile type=\"PolyData\""));
  assert_non_null(strstr(f.buf, "header_type=\"UInt64\""));
  assert_non_null(strstr(f.buf, "byte_order=\"LittleEndian\""));
  const char *ad = strstr(f.buf, "<AppendedData encoding=\"raw\">");
  assert_non_null(ad);
  f.data = strchr(ad, '_');
  assert_non_null(f.data);
  ++f.data;
  /* the file ends with the closing tags after the last array */
  assert_true(f.len > 30 && strcmp(f.buf + f.len - 28, "\n</AppendedData>\n</VTKFile>\n") == 0);
  return f;
}

/* every value of the surface file against the pieces it was written from */
static void check_surface(const char *path, const bw_vtp_piece *pc, int n) {
  vfile f = vopen(path);
  int nv = 0, nt = 0;
  for (int i = 0; i < n; ++i) nv += pc[i].mesh->nvert, nt += pc[i].mesh->nfacet;
  assert_int_equal(attr_long(f.buf, "NumberOfPoints=\""), nv);
  assert_int_equal(attr_long(f.buf, "NumberOfPolys=\""), nt);
  double pts[3 * 256], tr[3 * 256], sn[256];
  int32_t part[256], conn[3 * 256], offs[256];
  assert_true(nv <= 256 && nt <= 256);
  memcpy(pts, array(&f, "Points", "Float64", 24 * (size_t)nv), 24 * (size_t)nv);
  memcpy(tr, array(&f, "traction_pa", "Float64", 24 * (size_t)nt), 24 * (size_t)nt);
  memcpy(sn, array(&f, "normal_stress_pa", "Float64", 8 * (size_t)nt), 8 * (size_t)nt);
  memcpy(part, array(&f, "part", "Int32", 4 * (size_t)nt), 4 * (size_t)nt);
  memcpy(conn, array(&f, "connectivity", "Int32", 12 * (size_t)nt), 12 * (size_t)nt);
  memcpy(offs, array(&f, "offsets", "Int32", 4 * (size_t)nt), 4 * (size_t)nt);
  int v0 = 0, t = 0;
  for (int i = 0; i < n; ++i) {
    const bw_mesh *m = pc[i].mesh;
    for (int k = 0; k < m->nvert; ++k) {
      double w[3];
      pose_apply(&pc[i].pose, m->vert + 3 * k, w);
      for (int r = 0; r < 3; ++r) assert_true(fabs(pts[3 * (v0 + k) + r] - w[r]) < 1e-15);
    }
    for (int j = 0; j < m->nfacet; ++j, ++t) {
      assert_int_equal(part[t], i);
      assert_int_equal(offs[t], 3 * (t + 1));
      /* the triangle's points in the file are the facet's vertices */
      for (int k = 0; k < 3; ++k) assert_int_equal(conn[3 * t + k], v0 + m->tri[3 * j + k]);
      const double *F = pc[i].facet_force_n ? pc[i].facet_force_n + 3 * j : NULL;
      double nb[3] = {m->nx[j], m->ny[j], m->nz[j]}, nw[3], zero[3] = {0, 0, 0};
      bw_pose rot = pc[i].pose;
      memcpy(rot.pos_m, zero, sizeof zero);
      pose_apply(&rot, nb, nw);
      double fn = F ? F[0] * nw[0] + F[1] * nw[1] + F[2] * nw[2] : 0.0;
      for (int r = 0; r < 3; ++r)
        assert_true(fabs(tr[3 * t + r] - (F ? F[r] / m->area[j] : 0.0)) <= 1e-12 * (1 + fabs(tr[3 * t + r])));
      assert_true(fabs(sn[t] + fn / m->area[j]) <= 1e-12 * (1 + fabs(sn[t])));
    }
    v0 += m->nvert;
  }
  free(f.buf);
}

static void test_surface_and_snapshots(void **state) {
  (void)state;
  char err[1024], p1[128], p2[128], p3[128];
  shape a = shape_box(0.01, 0.02, 0.03), b = shape_cylinder(0.01, 0.04, 8, 0.5);
  bw_mesh ma = shape_mesh(&a), mb = shape_mesh(&b);
  shape_free(&a);
  shape_free(&b);
  double fa[3 * 12], fb[3 * 64];
  for (int i = 0; i < 3 * ma.nfacet; ++i) fa[i] = sin(1.0 + i);
  for (int i = 0; i < 3 * mb.nfacet; ++i) fb[i] = cos(0.3 * i);
  bw_vtp_piece pc[2];
  memset(pc, 0, sizeof pc);
  pc[0].mesh = &ma, pc[0].facet_force_n = fa;
  pc[1].mesh = &mb;
  double pa[3] = {0.1, -0.2, -0.05}, pb[3] = {0.3, 0.0, -0.04};
  bw_pose_from_rpy(&pc[0].pose, pa, 0.3, -0.2, 1.1);
  bw_pose_from_rpy(&pc[1].pose, pb, -0.5, 0.1, 0.2);
  long pid = (long)getpid();
  snprintf(p1, sizeof p1, "test_vtk_one_%ld.vtp", pid);
  snprintf(p2, sizeof p2, "test_vtk_snap_%ld_a.vtp", pid);
  snprintf(p3, sizeof p3, "test_vtk_snap_%ld_b.vtp", pid);
  assert_int_equal(bw_vtp_write(p1, pc, 2, err, sizeof err), BW_OK);
  check_surface(p1, pc, 2);
  /* the snapshot writer: three files through two buffers, the middle one at
   * another pose with forces on both parts; each equals bw_vtp_write's */
  const bw_mesh *ms[2] = {&ma, &mb};
  bw_vtp_writer *w;
  assert_int_equal(bw_vtp_writer_open(&w, ms, 2, err, sizeof err), BW_OK);
  bw_vtp_piece q[2] = {pc[0], pc[1]};
  q[0].pose.pos_m[2] -= 0.01;
  q[1].facet_force_n = fb;
  assert_int_equal(bw_vtp_writer_put(w, p2, pc, err, sizeof err), BW_OK);
  assert_int_equal(bw_vtp_writer_put(w, p3, q, err, sizeof err), BW_OK);
  char p4[128];
  snprintf(p4, sizeof p4, "test_vtk_snap_%ld_c.vtp", pid);
  assert_int_equal(bw_vtp_writer_put(w, p4, pc, err, sizeof err), BW_OK);
  /* more snapshots than the writer's 2 first images and its cap of 32: it
   * makes more, then waits for a free one */
  char pk[40][128];
  for (int k = 0; k < 40; ++k) {
    snprintf(pk[k], sizeof pk[k], "test_vtk_snap_%ld_r%d.vtp", pid, k);
    assert_int_equal(bw_vtp_writer_put(w, pk[k], k % 2 ? q : pc, err, sizeof err), BW_OK);
  }
  /* a piece that is not the writer's mesh is refused */
  bw_vtp_piece wrong[2] = {pc[1], pc[0]};
  assert_int_equal(bw_vtp_writer_put(w, p4, wrong, err, sizeof err), BW_EINPUT);
  assert_int_equal(bw_vtp_writer_close(w, err, sizeof err), BW_OK);
  size_t l1, l2, l3, l4;
  char *b1 = slurp(p1, &l1), *b2 = slurp(p2, &l2), *b3 = slurp(p3, &l3), *b4 = slurp(p4, &l4);
  assert_true(b1 && b2 && b3 && b4);
  assert_true(l1 == l2 && memcmp(b1, b2, l1) == 0);
  assert_true(l1 == l4 && memcmp(b1, b4, l1) == 0);
  assert_true(l3 == l1 && memcmp(b1, b3, l1) != 0);
  check_surface(p3, q, 2);
  for (int k = 0; k < 40; ++k) {
    size_t lk;
    char *bk = slurp(pk[k], &lk);
    assert_non_null(bk);
    assert_true(lk == l1 && memcmp(bk, k % 2 ? b3 : b1, lk) == 0);
    free(bk);
    unlink(pk[k]);
  }
  free(b1), free(b2), free(b3), free(b4);
  unlink(p1), unlink(p2), unlink(p3), unlink(p4);
  /* a write that fails is reported by a later put or by close */
  assert_int_equal(bw_vtp_writer_open(&w, ms, 2, err, sizeof err), BW_OK);
  assert_int_equal(bw_vtp_writer_put(w, "no_such_dir_test_vtk/x.vtp", pc, err, sizeof err), BW_OK);
  bw_status st = bw_vtp_writer_close(w, err, sizeof err);
  assert_int_equal(st, BW_EIO);
  assert_non_null(strstr(err, "no_such_dir_test_vtk/x.vtp"));
  bw_mesh_free(&ma);
  bw_mesh_free(&mb);
}

static void test_path(void **state) {
  (void)state;
  char err[512], p[128];
  double pos[3 * 5], t[5];
  for (int i = 0; i < 5; ++i) {
    t[i] = 0.02 * i;
    pos[3 * i] = 0.01 * i, pos[3 * i + 1] = 0.001 * i * i, pos[3 * i + 2] = -0.045;
  }
  snprintf(p, sizeof p, "test_vtk_path_%ld.vtp", (long)getpid());
  assert_int_equal(bw_vtp_write_path(p, pos, t, 5, err, sizeof err), BW_OK);
  vfile f = vopen(p);
  assert_int_equal(attr_long(f.buf, "NumberOfPoints=\""), 5);
  assert_int_equal(attr_long(f.buf, "NumberOfLines=\""), 1);
  assert_true(memcmp(array(&f, "Points", "Float64", sizeof pos), pos, sizeof pos) == 0);
  assert_true(memcmp(array(&f, "t_s", "Float64", sizeof t), t, sizeof t) == 0);
  int32_t conn[5], off;
  memcpy(conn, array(&f, "connectivity", "Int32", sizeof conn), sizeof conn);
  memcpy(&off, array(&f, "offsets", "Int32", sizeof off), sizeof off);
  for (int i = 0; i < 5; ++i) assert_int_equal(conn[i], i);
  assert_int_equal(off, 5);
  free(f.buf);
  unlink(p);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_surface_and_snapshots),
      cmocka_unit_test(test_path),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
