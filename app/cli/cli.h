#pragma once
// The `gpm` command line: gui (default), snapshot, tour, eval, runs, tokenize, stats.
// Exit codes (app/cli/exit_codes.h): 0 success, 1 a failure at run time (e.g. no
// OpenGL), 2 bad input (a one-line message naming the option, file or field), 130
// a sweep stopped by Ctrl+C.
namespace gpm {

int RunCli(int argc, char** argv);

}  // namespace gpm
