// Bindings of the test passes' shaders (tests/gpu/test_frame_graph.cpp), for C++ and GLSL.
#ifndef VB_TEST_BINDINGS_H
#define VB_TEST_BINDINGS_H
#include "shared/prelude.h"
VB_NAMESPACE_BEGIN
VB_CONST uint kBindTestIds = 0u;     // count_ids: the visibility buffer
VB_CONST uint kBindTestInput = 0u;   // sum_tile_lights: the tile light lists
VB_CONST uint kBindTestOutput = 1u;  // both: one uint
VB_NAMESPACE_END
#endif
