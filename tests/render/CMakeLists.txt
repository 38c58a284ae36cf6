find_package(GIF REQUIRED)  # the GIF tests read files back with giflib
decant_add_test(render_tests camera_test.cpp fluid_surface_test.cpp glass_test.cpp image_test.cpp visible_particles_test.cpp
                water_sprites_test.cpp renderer_test.cpp)
target_link_libraries(render_tests PRIVATE decant_render GIF::GIF)

decant_add_test(render_cli_tests render_cli_test.cpp)
target_link_libraries(render_cli_tests PRIVATE decant_render GIF::GIF)
add_dependencies(render_cli_tests decant)

decant_add_test(surface_mesh_tests surface_mesh_test.cpp)
target_link_libraries(surface_mesh_tests PRIVATE decant_render)
