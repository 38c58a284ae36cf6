decant_add_plugin(decant_pour register.cpp)
