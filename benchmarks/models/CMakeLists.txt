# Speed of the learned models; run_ml_benchmarks.sh runs it beside scikit-learn.
add_executable(decant_models_benchmark models_benchmark.cpp)
target_link_libraries(decant_models_benchmark PRIVATE decant_models decant_engine benchmark::benchmark)
