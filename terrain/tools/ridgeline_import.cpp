// ridgeline-import: the import helper of the ridgeline library. A threaded process runs assimp and
// PCL's PLY reader in this fresh process rather than in a fork of itself (see run_in_child in
// terrain/src/ChildProcess.hpp); it is not a command to run by hand.
#include "ChildProcess.hpp"

int main(int argc, char** argv) { return ridgeline::terrain::detail::import_helper_main(argc, argv); }
