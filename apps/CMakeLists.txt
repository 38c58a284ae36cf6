add_library(decant_cli STATIC cli.cpp)
target_link_libraries(decant_cli PUBLIC decant_options)

add_executable(decant
  main.cpp
  simulate_command.cpp
  pending_commands.cpp
)
target_compile_definitions(decant PRIVATE DECANT_VERSION="${PROJECT_VERSION}")
target_link_libraries(decant PRIVATE decant_cli decant_engine)
install(TARGETS decant RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
