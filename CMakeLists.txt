cmake_minimum_required(VERSION 3.25)
project(visbuf LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
add_compile_options(-Wall -Wextra -Wno-missing-field-initializers)
# Sanitizers for a whole build tree: scripts/test.sh builds one for the CPU tests, scripts/fuzz.sh for the fuzzer.
option(VB_SANITIZE "build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VB_FUZZ "build the libFuzzer target of the glTF loader (clang)" OFF)
if(VB_SANITIZE OR VB_FUZZ)
    add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
    add_link_options(-fsanitize=address,undefined)
endif()
if(VB_SANITIZE OR VB_FUZZ)
    # -O1 with line tables: ASan's and libFuzzer's usual flags, half the compile
    # time of -O2 -g, stacks still symbolized.
    set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O1 -g1 -DNDEBUG")
endif()
if(VB_FUZZ)
    add_compile_options(-fsanitize=fuzzer-no-link)  # coverage for the loader the fuzzer drives
endif()

find_package(Vulkan REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
find_package(TinyGLTF REQUIRED)
find_package(meshoptimizer REQUIRED)
pkg_check_modules(WEBP REQUIRED IMPORTED_TARGET libwebp)
find_package(draco REQUIRED)

include(cmake/shaders.cmake)
include(src/shaders/shaders.cmake)
include(tests/gpu/shaders/shaders.cmake)
vb_write_shader_names()
# A tree may run another tree's SPIR-V instead of compiling its own: the
# sanitizer tree of scripts/test.sh checks host code, and the shaders are the same.
set(VB_PREBUILT_SHADERS "" CACHE PATH "the shaders/ folder of another build tree of this source, used instead of compiling")
if(VB_PREBUILT_SHADERS)
    set(VB_SHADER_OUT ${VB_PREBUILT_SHADERS})
    add_custom_target(visbuf_shaders)
else()
    add_custom_target(visbuf_shaders ALL DEPENDS ${VB_SHADER_OUTPUTS})
endif()

# Core + scene model: no Vulkan.
file(GLOB VB_CORE_SOURCES CONFIGURE_DEPENDS src/core/*.cpp src/scene/*.cpp)
add_library(visbuf_scene STATIC ${VB_CORE_SOURCES})
target_include_directories(visbuf_scene PUBLIC src src/shaders)
target_compile_definitions(visbuf_scene PUBLIC GLM_FORCE_DEPTH_ZERO_TO_ONE GLM_FORCE_RADIANS)
target_link_libraries(visbuf_scene PUBLIC fmt::fmt nlohmann_json::nlohmann_json PkgConfig::STB TinyGLTF::TinyGLTF meshoptimizer::meshoptimizer PkgConfig::WEBP draco::draco)

# GPU layer and pipelines.
file(GLOB_RECURSE VB_GPU_SOURCES CONFIGURE_DEPENDS src/gpu/*.cpp src/render/*.cpp)
add_library(visbuf_gpu STATIC ${VB_GPU_SOURCES})
target_link_libraries(visbuf_gpu PUBLIC visbuf_scene Vulkan::Vulkan)
target_compile_definitions(visbuf_gpu PUBLIC VB_SHADER_DIR="${VB_SHADER_OUT}")
target_include_directories(visbuf_gpu PUBLIC ${CMAKE_BINARY_DIR}/generated)
# SPIR-V reflection: every pipeline's shaders are checked against its layout.
pkg_check_modules(SPIRV_CROSS REQUIRED IMPORTED_TARGET spirv-cross-c-shared)
target_link_libraries(visbuf_gpu PUBLIC PkgConfig::SPIRV_CROSS)
add_dependencies(visbuf_gpu visbuf_shaders)

# Interactive viewer (`visbuf view`): GLFW window, Vulkan swapchain, Dear ImGui
# overlay. Debian's libimgui-dev ships its backends as sources: built here, as
# third-party code without our warnings.
pkg_check_modules(GLFW3 REQUIRED IMPORTED_TARGET glfw3)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
pkg_check_modules(X11 REQUIRED IMPORTED_TARGET x11)  # minimising under a bare X server (src/view/x11_iconify.h)
find_path(VB_IMGUI_BACKENDS imgui_impl_vulkan.cpp PATHS /usr/share/doc/libimgui-dev/examples/backends NO_DEFAULT_PATH REQUIRED)
find_path(VB_IMGUI_BACKEND_HEADERS imgui_impl_vulkan.h PATH_SUFFIXES imgui/backends REQUIRED)
add_library(visbuf_imgui_backends STATIC ${VB_IMGUI_BACKENDS}/imgui_impl_glfw.cpp ${VB_IMGUI_BACKENDS}/imgui_impl_vulkan.cpp)
target_include_directories(visbuf_imgui_backends SYSTEM PUBLIC ${IMGUI_INCLUDE_DIRS} ${VB_IMGUI_BACKEND_HEADERS})
target_link_libraries(visbuf_imgui_backends PUBLIC PkgConfig::IMGUI PkgConfig::GLFW3 Vulkan::Vulkan)
target_compile_options(visbuf_imgui_backends PRIVATE -w)
# The script parser and camera controller need no window (unit tests link them alone).
add_library(visbuf_view_core STATIC src/view/script.cpp src/view/camera_controller.cpp)
target_link_libraries(visbuf_view_core PUBLIC visbuf_scene)
target_include_directories(visbuf_view_core PRIVATE ${GLFW3_INCLUDE_DIRS})
file(GLOB VB_VIEW_SOURCES CONFIGURE_DEPENDS src/view/*.cpp)
list(REMOVE_ITEM VB_VIEW_SOURCES ${CMAKE_SOURCE_DIR}/src/view/script.cpp ${CMAKE_SOURCE_DIR}/src/view/camera_controller.cpp)
add_library(visbuf_view STATIC ${VB_VIEW_SOURCES})
target_link_libraries(visbuf_view PUBLIC visbuf_view_core visbuf_gpu visbuf_imgui_backends PkgConfig::X11)
target_compile_definitions(visbuf_view PRIVATE VB_BINARY_DIR="${CMAKE_BINARY_DIR}")

file(GLOB VB_APP_SOURCES CONFIGURE_DEPENDS src/app/*.cpp)
add_executable(visbuf ${VB_APP_SOURCES})
target_link_libraries(visbuf PRIVATE visbuf_gpu visbuf_view CLI11::CLI11)
target_compile_definitions(visbuf PRIVATE VB_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

include(CTest)
if(BUILD_TESTING)
    add_subdirectory(tests)
endif()

# scripts/fuzz.sh: the glTF loader under libFuzzer, ASan and UBSan (clang).
if(VB_FUZZ)
    add_executable(visbuf_fuzz_gltf tests/fuzz/fuzz_gltf.cpp)
    set_target_properties(visbuf_fuzz_gltf PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests/fuzz)
    target_link_libraries(visbuf_fuzz_gltf PRIVATE visbuf_scene)
    target_link_options(visbuf_fuzz_gltf PRIVATE -fsanitize=fuzzer)
    target_compile_options(visbuf_fuzz_gltf PRIVATE -fsanitize=fuzzer)
endif()
