#include "ridgeline/terrain/SyntheticTerrain.hpp"
