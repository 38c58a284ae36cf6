find_package(GIF REQUIRED)  # the GIF test reads files back with giflib
decant_add_test(render_tests camera_test.cpp image_test.cpp visible_particles_test.cpp renderer_test.cpp)
target_link_libraries(render_tests PRIVATE decant_render GIF::GIF)
