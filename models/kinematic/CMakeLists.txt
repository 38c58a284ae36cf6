# Analytic effect models, one plugin library: the kinematic MovePourer model and the
# round-one Pour prior.
decant_add_plugin(decant_kinematic register.cpp)
