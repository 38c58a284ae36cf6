decant_add_plugin(decant_tasks register.cpp)
target_link_libraries(decant_tasks PRIVATE nlohmann_json::nlohmann_json)
