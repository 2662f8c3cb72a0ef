#include "app/cli/cli.h"

int main(int argc, char** argv) { return gpm::RunCli(argc, argv); }
