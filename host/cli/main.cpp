#include "cli/cli.hpp"

int main(int argc, char** argv) { return clshade::run_cli(argc, argv); }
