#include "app/cli.hpp"

int main(int argc, char** argv) { return fiberdem::app::main_cli(argc, argv); }
