/* app/paper/paper.c — the paper's statements that burrow cites (paper.h).
 * Rows in the paper's order; a statement in quotation marks is the paper's
 * own words, the rest states its content without adding to it (what the paper
 * leaves out or gets wrong belongs in the docs, not here). */
#include "paper.h"

#include <stdlib.h>
#include <string.h>

static const bw_paper_fact facts[] = {
    {"stop", "Sec. III-B",
     "\"The hybrid spring condition is s2 - s1 < 0, denoted J(s2 - s1), a Heaviside step "
     "function\""},
    {"masses_text", "Sec. III-B", "m1 is the outer body (the shell with the steering tip), m2 the "
     "inner thrusting mass"},
    {"eq7", "eq. (7)", "F = eta (F_max - alpha (s1 - s2)), eta a square wave"},
    {"table1", "Table I", "the transitions between Stick-Stick, Slip-Stick, Stick-Slip and "
     "Slip-Slip, Stick-Stick -> Slip-Slip among them; the text: two transitions cannot happen "
     "at the same instant"},
    {"f1", "Sec. III-C, D", "f1 = mu2 times the integral of sigma over the body surface, "
     "sigma(d) = gamma rho g abs(d)"},
    {"f2", "Sec. III-D", "\"since the inner mass slides on a bearing with low friction, the "
     "friction f2 can be neglected relative to the drag forces of the whole body\""},
    {"m1", "Table II", "m1 = 0.164 kg, \"inner body mass\""},
    {"m2", "Table II", "m2 = 0.3 kg, \"outer body mass\""},
    {"L", "Table II", "L = 0.2 m, length between the two no-slip constraints"},
    {"phi0", "Table II", "phi0 = 22 deg, steering angle"},
    {"mu1", "Table II", "mu1 = 0.05, friction of the inner vs the outer body"},
    {"mu2", "Table II", "mu2 = 0.2, equivalent friction of the outer body on the medium"},
    {"rho", "Table II", "rho = 1510 kg/m^3"},
    {"k1", "Table II", "k1 = 244 N/m"},
    {"k2", "Table II", "k2 = 2500 N/m"},
    {"gamma", "Table II", "gamma = 0.5 in sigma(d) = gamma rho g abs(d)"},
    {"alpha", "Table II", "alpha = 200 N/m, the solenoid coefficient of eq. (7)"},
    {"fig5", "Fig. 5", "f = 10 Hz, F_max = 2 N: the bodies oscillate with net forward motion"},
    {"fig67", "Figs. 6/7", "a map of mean velocity over frequency and amplitude with forward "
     "and reversed regions; the motion reverses by changing the amplitude at a fixed frequency"},
    {"beads", "Sec. IV", "glass beads of 1-1.5 mm in a container of 0.5 x 0.3 x 0.8 m"},
    {"phi0_from_R", "Sec. IV", "\"After measuring the radius of curvature, the steering angle "
     "was calculated using (2)\""},
    {"r30", "Fig. 8", "radius of curvature 327 mm at 30 mm depth"},
    {"r45", "Fig. 8", "radius of curvature 252 mm at 45 mm depth"},
    {"r65", "Fig. 8", "radius of curvature 254 mm at 65 mm depth"},
    {"rtrend", "Fig. 8", "shallow runs turn wider (a boundary layer near the surface); below "
     "45 mm the radius is constant"},
    {"v85", "Fig. 10", "5.56 Hz, 8.5 V: reversed motion"},
    {"v10", "Fig. 10", "5.56 Hz, 10 V: reciprocating with no net displacement"},
    {"v115", "Fig. 10", "5.56 Hz, 11.5 V: forward motion"},
    {"fig11", "Fig. 11", "an S-shaped path: open loop, 11.5 V, 5 Hz, the bevel turned once "
     "from 0 to 180 deg midway"},
    {"tracking", "Sec. IV", "motion capture tracking accuracy 2 mm"},
};

const bw_paper_fact *bw_paper_facts(int *n) {
  *n = (int)(sizeof facts / sizeof facts[0]);
  return facts;
}

const bw_paper_fact *bw_paper_fact_get(const char *id) {
  for (size_t i = 0; i < sizeof facts / sizeof facts[0]; ++i)
    if (strcmp(facts[i].id, id) == 0) return &facts[i];
  abort();
}

const char *bw_paper_cell(const char *id, char *buf, size_t len) {
  const bw_paper_fact *f = bw_paper_fact_get(id);
  snprintf(buf, len, "%s (%s)", f->says, f->where);
  return buf;
}

void bw_paper_print(FILE *fp, int markdown) {
  int n;
  const bw_paper_fact *f = bw_paper_facts(&n);
  if (markdown) fprintf(fp, "| id | where | the paper |\n|---|---|---|\n");
  for (int i = 0; i < n; ++i) {
    if (markdown)
      fprintf(fp, "| `%s` | %s | %s |\n", f[i].id, f[i].where, f[i].says);
    else
      fprintf(fp, "%-12s %-14s %s\n", f[i].id, f[i].where, f[i].says);
  }
}
