find_package(benchmark REQUIRED)

add_subdirectory(engine)
add_subdirectory(models)
add_subdirectory(plugins)
add_subdirectory(render)
add_subdirectory(scenes)
