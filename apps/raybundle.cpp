// raybundle: global illumination by stochastic iteration [Szirmay-Kalos 1998].
// This file only hands the command line over; the parse and the dispatch to
// the subcommands are in command_line.cpp, and all rendering lives in the library.

#include "commands.h"

int main(int argc, char** argv) { return rb::cli::runCommandLine(argc, argv); }
