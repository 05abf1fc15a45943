/* tests/test_plot_legend.c — where a plot's legend goes (bw_plot_legend_place):
 * the corner no series crosses, a steep line sparsely sampled counted where it
 * crosses a corner between its points, markers avoided before lines, and a
 * window grown above the data when every corner is crossed, after which the
 * legend hides nothing */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>

#include "output.h"

static const double WIN[4] = {0, 10, 0, 10};
static const double W = 0.3, H = 0.3; /* the box, as fractions of the window */

/* a line only along the bottom: the top right is free */
static void test_free_corner_top_right(void **state) {
  (void)state;
  const double x[2] = {0, 10}, y[2] = {1, 1};
  const bw_series s = {x, y, 2, "a", 1, 0};
  double yhi;
  assert_int_equal(bw_plot_legend_place(&s, 1, WIN, W, H, 1, &yhi), 0);
  assert_true(yhi == WIN[3]);
}

/* a line from the bottom left to the top right, sampled at its ends only:
 * both its corners are crossed by the segment though only the ends are inside
 * them, so the legend goes to the top left (the first free corner) */
static void test_segment_counts_between_points(void **state) {
  (void)state;
  const double x[2] = {0, 10}, y[2] = {0, 10};
  const bw_series s = {x, y, 2, "a", 1, 0};
  double yhi;
  assert_int_equal(bw_plot_legend_place(&s, 1, WIN, W, H, 1, &yhi), 1);
  /* a line from the bottom edge's middle to the right edge's middle crosses
   * the bottom right corner with no point inside it; with a line across the
   * top, the bottom left is the only free corner */
  const double x2[2] = {5, 10}, y2[2] = {0, 5};
  const double x3[2] = {0, 10}, y3[2] = {10, 10};
  const bw_series s2[2] = {{x2, y2, 2, "b", 3, 0}, {x3, y3, 2, "c", 9, 0}};
  assert_int_equal(bw_plot_legend_place(s2, 2, WIN, W, H, 1, &yhi), 3);
  assert_true(yhi == WIN[3]);
}

/* markers in every corner but the bottom right, a line through it: in a
 * window that may not grow the line is hidden rather than a marker; one that
 * may grows instead */
static void test_markers_before_lines(void **state) {
  (void)state;
  const double mx[3] = {9.5, 0.5, 0.5}, my[3] = {9.5, 9.5, 0.5};
  const double lx[2] = {5, 10}, ly[2] = {0, 1};
  const bw_series s[2] = {{mx, my, 3, "m", 1, 3}, {lx, ly, 2, "l", 3, 0}};
  double yhi;
  assert_int_equal(bw_plot_legend_place(s, 2, WIN, W, H, 0, &yhi), 2);
  assert_true(yhi == WIN[3]);
  assert_int_equal(bw_plot_legend_place(s, 2, WIN, W, H, 1, &yhi), 0);
  assert_true(yhi > WIN[3]);
}

/* a curve through all four corners (a force rising steeply from the bottom
 * left, as a drag from rest, beside flat lines across the top): no corner is
 * free; grown, the window leaves the box above the data free, and placing
 * again in the grown window finds the top right free */
static void test_grow_when_every_corner_is_crossed(void **state) {
  (void)state;
  const double x[4] = {0.2, 1.5, 5, 10}, y[4] = {9.8, 2, 0.5, 0.2};
  const double fx[2] = {0, 10}, fy[2] = {9.9, 9.9};
  const bw_series s[2] = {{x, y, 4, "DEM", 15, 0}, {fx, fy, 2, "law", 3, 2}};
  double yhi;
  assert_int_equal(bw_plot_legend_place(s, 2, WIN, W, H, 1, &yhi), 0);
  assert_true(yhi > WIN[3]);
  const double grown[4] = {WIN[0], WIN[1], WIN[2], yhi};
  double yhi2;
  assert_int_equal(bw_plot_legend_place(s, 2, grown, W, H, 1, &yhi2), 0);
  assert_true(yhi2 == yhi);
  /* the data's top sits below the box's bottom edge in the grown window */
  assert_true((9.9 - WIN[2]) / (yhi - WIN[2]) < 0.98 - H);
  /* without growing (equal-aspect pages) the least crossed corner is kept:
   * the flat line crosses the top right once, the curve the bottom right once
   * and each left corner twice; tied, the top right */
  assert_int_equal(bw_plot_legend_place(s, 2, WIN, W, H, 0, &yhi2), 0);
  assert_true(yhi2 == WIN[3]);
  /* a box half the window high or more does not grow it */
  assert_int_equal(bw_plot_legend_place(s, 2, WIN, W, 0.5, 1, &yhi2), 0);
  assert_true(yhi2 == WIN[3]);
}

/* a degenerate window or box places at the top right and grows nothing */
static void test_degenerate_input(void **state) {
  (void)state;
  const double x[2] = {0, 10}, y[2] = {0, 10};
  const bw_series s = {x, y, 2, "a", 1, 0};
  const double flat[4] = {0, 10, 5, 5}, bad[4] = {0, 10, 0, NAN};
  double yhi;
  assert_int_equal(bw_plot_legend_place(&s, 1, flat, W, H, 1, &yhi), 0);
  assert_true(yhi == 5);
  assert_int_equal(bw_plot_legend_place(&s, 1, bad, W, H, 1, &yhi), 0);
  assert_true(isnan(yhi));
  assert_int_equal(bw_plot_legend_place(&s, 1, WIN, W, -0.1, 1, &yhi), 0);
  assert_true(yhi == WIN[3]);
  assert_int_equal(bw_plot_legend_place(&s, 1, WIN, 0, H, 1, &yhi), 0);
  assert_true(yhi == WIN[3]);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_free_corner_top_right),
      cmocka_unit_test(test_segment_counts_between_points),
      cmocka_unit_test(test_markers_before_lines),
      cmocka_unit_test(test_grow_when_every_corner_is_crossed),
      cmocka_unit_test(test_degenerate_input),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
