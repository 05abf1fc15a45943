/* app/paper/include/paper.h — what the paper states, one table.
 *
 * Every statement of the paper that burrow's reports and docs cite is one row
 * here: where it is (section, table, figure) and what it says, in its own
 * words where they are quoted. validation.md's "paper" column is made from
 * this table and docs/reduced-models.md carries its markdown form
 * (`burrow help paper --markdown`), so the two cannot drift apart. */
#ifndef BW_APP_PAPER_H
#define BW_APP_PAPER_H

#include <stdio.h>

typedef struct {
  const char *id;     /* short name used by the reports */
  const char *where;  /* section, table, equation or figure */
  const char *says;   /* the statement; "..." marks the paper's own words */
} bw_paper_fact;

/* the table; *n receives its length */
const bw_paper_fact *bw_paper_facts(int *n);

/* the row with this id (never NULL: an unknown id is a programming error and
 * aborts) */
const bw_paper_fact *bw_paper_fact_get(const char *id);

/* "says (where)", for a report cell; buf of len bytes */
const char *bw_paper_cell(const char *id, char *buf, size_t len);

/* print the table: markdown (docs) or plain text */
void bw_paper_print(FILE *fp, int markdown);

#endif
