add_executable(fluid_benchmarks fluid_benchmarks.cpp naive_pbf.cpp)
target_link_libraries(fluid_benchmarks PRIVATE decant_engine benchmark::benchmark)

add_executable(step_calls step_calls.cpp)
target_link_libraries(step_calls PRIVATE decant_engine decant_options)

# The physics validation cases beside the tests' resolution (README, engine section).
add_executable(water_validation water_validation.cpp naive_pbf.cpp)
target_link_libraries(water_validation PRIVATE decant_engine decant_options)
