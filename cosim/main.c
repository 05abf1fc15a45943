/* cosim/main.c — the burrow executable */
#include "cli.h"

int main(int argc, char **argv) { return bw_cli_main(argc, argv); }
