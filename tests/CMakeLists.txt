find_package(GTest REQUIRED)
find_package(embree 3 REQUIRED)
include(GoogleTest)

# CPU ray-casting oracle (Embree) and test helpers.
file(GLOB VB_TEST_SUPPORT CONFIGURE_DEPENDS support/*.cpp)
add_library(visbuf_test_support STATIC ${VB_TEST_SUPPORT})
target_include_directories(visbuf_test_support PUBLIC support)
target_link_libraries(visbuf_test_support PUBLIC visbuf_scene embree GTest::gtest)

# Test bodies build at -O1 with line tables, half the compile time of -O2 -g;
# the code they test and the oracles in support/ keep the build's flags.
set(VB_TEST_BODY_FLAGS "$<$<CONFIG:RelWithDebInfo>:-O1;-g1>")

# Unit tests: no GPU.
file(GLOB VB_UNIT_TESTS CONFIGURE_DEPENDS unit/*.cpp)
add_executable(visbuf_unit_tests ${VB_UNIT_TESTS})
target_link_libraries(visbuf_unit_tests PRIVATE visbuf_gpu visbuf_view_core visbuf_test_support GTest::gtest_main)
target_compile_options(visbuf_unit_tests PRIVATE ${VB_TEST_BODY_FLAGS})
target_compile_definitions(visbuf_unit_tests PRIVATE VB_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(visbuf_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# GPU tests: lavapipe or a GPU, always under the Khronos validation layer.
file(GLOB VB_GPU_TESTS CONFIGURE_DEPENDS gpu/*.cpp)
if(VB_SANITIZE)
    # The sanitizer tree runs a GPU subset (scripts/test.sh): the frame graph with a
    # frame of every pipeline, scene upload and readback, a glTF file. It builds only those.
    set(VB_GPU_TESTS gpu/test_frame_graph.cpp gpu/test_worklist.cpp gpu/test_gltf_render.cpp)
endif()
if(VB_GPU_TESTS)
    add_executable(visbuf_gpu_tests ${VB_GPU_TESTS})
    target_link_libraries(visbuf_gpu_tests PRIVATE visbuf_gpu visbuf_test_support GTest::gtest_main)
    target_compile_options(visbuf_gpu_tests PRIVATE ${VB_TEST_BODY_FLAGS})
    target_compile_definitions(visbuf_gpu_tests PRIVATE VB_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
        VB_VISBUF_EXE="$<TARGET_FILE:visbuf>")
    # The CLI tests run the program; the sanitizer tree runs a GPU subset without them.
    if(NOT VB_SANITIZE)
        add_dependencies(visbuf_gpu_tests visbuf)
    endif()
    gtest_discover_tests(visbuf_gpu_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS gpu TIMEOUT 600)
    # The same passes again under synchronization validation (hazards are errors).
    add_test(NAME gpu_sync_validation
             COMMAND visbuf_gpu_tests --gtest_filter=*WorklistTest*spheres*:*WideIds*:*SamePictures*spheres*:*Grazing*:*ShadingStrategy*spheres*:*Transparen*:*OitOverflow*:*OitOrders*:*StochasticTransparencyCovers*:*NeverRemoves*spheres*:*DepthPyramid*:*ComputeRasterTest*spheres*)
    set_tests_properties(gpu_sync_validation PROPERTIES ENVIRONMENT VISBUF_SYNC_VALIDATION=1 LABELS gpu TIMEOUT 600 COST 1000)
endif()

# The benchmark's quick sweep, its JSON schema and its report.
add_test(NAME bench_quick COMMAND bash ${CMAKE_SOURCE_DIR}/tests/bench_quick.sh $<TARGET_FILE:visbuf> ${CMAKE_SOURCE_DIR})
# The two longest tests start first, so neither is left running alone at the end.
set_tests_properties(bench_quick PROPERTIES LABELS gpu TIMEOUT 600 COST 1000)

# The frame graph makes every barrier: no pass records one itself.
add_test(NAME passes_record_no_barriers
         COMMAND sh -c "! grep -rnE 'imageBarrier|memoryBarrier|vkCmdPipelineBarrier' render/visibility render/gbuffer render/forward render/common"
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}/src)
set_tests_properties(passes_record_no_barriers PROPERTIES LABELS unit)
