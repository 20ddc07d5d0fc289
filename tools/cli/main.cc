#include "tools/cli/cli.h"

int main(int argc, char** argv) { return gtforge::RunCli(argc, argv); }
