# Shaders of the passes tests/gpu/test_frame_graph.cpp assembles pipelines from.
vb_shader(count_ids.comp.glsl DIR tests/gpu/shaders VARIANT ms0 MS=0 VARIANT ms1 MS=1)
vb_shader(sum_tile_lights.comp.glsl DIR tests/gpu/shaders)
