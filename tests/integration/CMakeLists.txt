# The CI ablation sweep: the real `vti bench` code path on the smoke profile, all five sequences and
# every configuration that exists. It runs alone (RUN_SERIAL) because it uses both cores itself.
vti_add_gtest(test_bench_sweep SOURCES test_bench_sweep.cpp DEPS vti_config TIMEOUT 900 RUN_SERIAL)
add_dependencies(test_bench_sweep vti)

# Fault injection: `vti perturb` + `vti run` per fault kind on a 3 s smoke sequence (seconds each).
vti_add_gtest(test_faults SOURCES test_faults.cpp DEPS vti_sequences vti_io vti_config LABELS faults)
add_dependencies(test_faults vti)
