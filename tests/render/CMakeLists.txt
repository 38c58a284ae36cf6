find_package(GIF REQUIRED)  # the GIF tests read files back with giflib
find_package(PkgConfig REQUIRED)  # and the video tests with FFmpeg's demuxers and decoders
pkg_check_modules(FFMPEG_READER REQUIRED IMPORTED_TARGET libavformat libavcodec libavutil libswscale)
decant_add_test(render_tests camera_test.cpp fluid_surface_test.cpp glass_test.cpp image_test.cpp visible_particles_test.cpp
                water_sprites_test.cpp renderer_test.cpp rollout_framing_test.cpp)
target_link_libraries(render_tests PRIVATE decant_render GIF::GIF)

decant_add_test(video_writer_tests video_writer_test.cpp)
target_link_libraries(video_writer_tests PRIVATE decant_render PkgConfig::FFMPEG_READER)

decant_add_test(render_cli_tests render_cli_test.cpp)
target_link_libraries(render_cli_tests PRIVATE decant_render GIF::GIF PkgConfig::FFMPEG_READER)
add_dependencies(render_cli_tests decant)

decant_add_test(surface_mesh_tests surface_mesh_test.cpp)
target_link_libraries(surface_mesh_tests PRIVATE decant_render)
