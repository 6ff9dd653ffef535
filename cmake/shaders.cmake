# Compiles GLSL to SPIR-V with glslc at build time. Shader files are named
# <pass>.<stage>.glsl; each (file, variant) pair becomes
# <build>/shaders/<pass>.<stage>[.<variant>].spv. glslc writes a depfile so an
# edit to a shared header rebuilds every shader that includes it.
find_program(GLSLC glslc REQUIRED)
set(VB_SHADER_OUT ${CMAKE_BINARY_DIR}/shaders)
file(MAKE_DIRECTORY ${VB_SHADER_OUT})
set(VB_SHADER_OUTPUTS "")

# vb_shader(<file> [VARIANT <name> <DEFINE=value>...]...)
function(vb_shader file)
    get_filename_component(base ${file} NAME_WLE)   # <pass>.<stage>
    string(REGEX MATCH "[^.]+$" stage ${base})
    set(src ${CMAKE_SOURCE_DIR}/src/shaders/${file})
    set(variants "")
    set(current "")
    set(defs_current "")
    foreach(arg ${ARGN})
        if(arg STREQUAL "VARIANT")
            set(expect_name TRUE)
        elseif(expect_name)
            list(APPEND variants ${arg})
            set(expect_name FALSE)
            set(current ${arg})
        else()
            list(APPEND defs_${current} -D${arg})
        endif()
    endforeach()
    if(NOT variants)
        set(variants "_")
    endif()
    foreach(v ${variants})
        if(v STREQUAL "_")
            set(out ${VB_SHADER_OUT}/${base}.spv)
        else()
            set(out ${VB_SHADER_OUT}/${base}.${v}.spv)
        endif()
        add_custom_command(
            OUTPUT ${out}
            COMMAND ${GLSLC} --target-env=vulkan1.3 -fshader-stage=${stage} -O -g
                    -I ${CMAKE_SOURCE_DIR}/src/shaders ${defs_${v}}
                    -MD -MF ${out}.d -o ${out} ${src}
            DEPENDS ${src}
            DEPFILE ${out}.d
            COMMENT "glslc ${file} ${v}"
            VERBATIM)
        list(APPEND VB_SHADER_OUTPUTS ${out})
    endforeach()
    set(VB_SHADER_OUTPUTS ${VB_SHADER_OUTPUTS} PARENT_SCOPE)
endfunction()
