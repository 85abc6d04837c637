#pragma once
// The fiberdem command line (CLI11): `fiberdem run SCENE [options]`.

namespace fiberdem::app {

/// Parses argv and runs the chosen command; returns the process exit status.
int main_cli(int argc, char** argv);

}  // namespace fiberdem::app
